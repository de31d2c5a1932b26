#pragma once
// The command line of flock-agent and flock-leader: one vehicle process, its flags, its preset and
// its VehicleNode (vehicle_node.hpp) with the guidance of its role. Returns the exit code
// (common/exit_code.hpp).

#include <flock/core/types.hpp>

namespace flock::agent {

int vehicle_main(int argc, char** argv, core::Role role);

}  // namespace flock::agent
