#pragma once
// flock-ctl: mission commands to all vehicles or one (--id): takeoff, start, hold, land, estop;
// `jog --id N --vx .. --vy ..` (HOLD with a velocity override for --duration s); `echo TOPIC`
// prints samples of any swarm topic; `status` lists every vehicle's latest state; `inject`
// publishes deliberately bad samples (NaN, out of range, bad or duplicate id; velocity commands of
// an unknown mode, or in mode EMERGENCY) for tests.
// Mission commands are written once the set of matched readers has settled; the tool waits for
// every reliable reader's acknowledgment, then (all but takeoff) until every targeted vehicle's
// state shows the result (estop: EMERGENCY, land: LANDING/LANDED, hold/jog: HOLD, start: FLOCKING
// or a failsafe HOLD), and exits 1 naming each vehicle that does not within --result-wait-s.
// --stamp-offset-s (tests) stamps the mission as a host whose clock is off would.

namespace flock::ctl {
int run_ctl(int argc, char** argv);
}
