// flock-agent --id N: one follower of the swarm (see vehicle_node.hpp).
#include "flock/agent/vehicle_main.hpp"

int main(int argc, char** argv) { return flock::agent::vehicle_main(argc, argv, flock::core::Role::kFollower); }
