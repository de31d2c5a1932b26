#include "flock/common/app/cli.hpp"

#include "flock/common/exit_code.hpp"
#include "flock/common/number_parse.hpp"

namespace flock::app {

std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    (void)app.exit(e);
    return to_int(ExitCode::kBadInput);
  }
  return std::nullopt;
}

CLI::Validator finite_in(double min, double max) {
  return CLI::Validator(
      [min, max](std::string& text) -> std::string {
        auto v = parse::double_in(text, "", min, max);
        return v ? std::string{} : v.error();
      },
      "FINITE in [" + std::to_string(min) + ", " + std::to_string(max) + "]");
}

}  // namespace flock::app
