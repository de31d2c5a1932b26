#!/usr/bin/env bash
# A frozen body (issue 9 item 4): 20 s after every vehicle flies, vehicle 3's pose in the NatNet
# stream stops changing (bit-identical position and orientation) while the frames and the other
# bodies advance, as a body whose solve Motive holds does. flock-mocap-bridge must report it
# untracked (frozen_body_s, 0.25 s), so vehicle 3's agent hovers and lands instead of flying on a
# pose that no longer moves with it; the others fly on, and nobody comes within 0.2 m of anyone,
# vehicle 3 included (lib.sh one_vehicle_fault). 1 mm noise, so live bodies never repeat.
LAB_POSE_NOISE_M=0.001  # 1 mm of Motive-like noise per axis (issue 9 item 12)
source "$(dirname "$0")/lib.sh" "$@"
one_vehicle_fault 3 --lab-freeze-pose "frozen pose" "froze" 0.25  # the bridge's --frozen-body-s
