#pragma once
// The command line of every process: one parser (help gives 0, a bad flag gives 2 with CLI11's
// message naming it) and the check for real-valued flags. The DDS processes' shared flags are in
// dds/cli.hpp.

#include <CLI/CLI.hpp>

#include <optional>

namespace flock::app {

/// Parses the command line. --help (and --help-all) prints and gives 0; a bad flag prints CLI11's
/// message naming it and gives 2 (ExitCode::kBadInput, common/exit_code.hpp), not CLI11's own
/// codes. nullopt: parsed, go on.
std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv);

/// A CLI11 check for a real-valued flag: its text must be a finite number in [min, max]
/// (flock::parse::double_in; CLI11's own Range lets "nan" through).
CLI::Validator finite_in(double min, double max);

}  // namespace flock::app
