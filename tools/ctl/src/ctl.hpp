#pragma once
// flock-ctl: mission commands to all vehicles or one (--id): takeoff, start, hold, land, estop;
// `jog --id N --vx .. --vy ..` (HOLD with a velocity override for --duration s); `echo TOPIC`
// prints samples of any swarm topic; `status` lists every vehicle's latest state; `inject`
// publishes deliberately bad samples (NaN, out of range, bad or duplicate id) for tests.
// Mission commands are written once the set of matched readers has settled, then the tool waits
// for every reliable reader's acknowledgment before it exits, so no stop is lost.

namespace flock::ctl {
int run_ctl(int argc, char** argv);
}
