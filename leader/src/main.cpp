// flock-leader: the swarm's leader. It follows the preset's reference path (core's leader guidance)
// and publishes its state (role LEADER) and its velocity command, with the same failsafes as an
// agent except that it has no leader to lose (see agent/vehicle_node.hpp).
#include "flock/agent/vehicle_main.hpp"

int main(int argc, char** argv) { return flock::agent::vehicle_main(argc, argv, flock::core::Role::kLeader); }
