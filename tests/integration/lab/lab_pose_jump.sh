#!/usr/bin/env bash
# A 1 m pose jump (issue 9 item 4, a marker swap): 20 s after every vehicle flies, Motive reports
# vehicle 3 one metre east of where it is, for good. flock-mocap-bridge's jump gate must refuse
# those poses (the body is reported untracked), so vehicle 3's agent never flies on a false pose or
# a spiked velocity: it goes HOLD (pose-lost) within pose_timeout_s and LANDING land_after_s later
# (architecture.md, Failsafes), drifting no more than the frozen-stream bound. The other four keep
# flocking, and no two vehicles come closer than d_min = 0.2 m, vehicle 3 included. 1 mm noise.
LAB_POSE_NOISE_M=0.001  # 1 mm of Motive-like noise per axis (issue 9 item 12)
source "$(dirname "$0")/lib.sh" "$@"
one_vehicle_fault 3 --lab-jump-pose "pose jumped" "jumped 1 m" 0 --lab-jump-pose-m 1.0  # gated at once
