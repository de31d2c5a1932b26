#pragma once
// Process exit codes, one table for every flock executable:
//   0 ok; 1 a failure while running (a socket, a DDS entity, an unconfirmed command);
//   2 bad input (a flag, a config or preset value, a profile name: the message names it);
//   3 the vehicle id is already in use by another process.
// A stop by SIGINT/SIGTERM is a normal end (0), unless a tool documents otherwise.

namespace flock {

enum class ExitCode : int { kOk = 0, kFailure = 1, kBadInput = 2, kDuplicateId = 3 };

constexpr int to_int(ExitCode c) { return static_cast<int>(c); }

}  // namespace flock
