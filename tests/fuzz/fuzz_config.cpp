// libFuzzer target: config text through flock::config::parse_config_text (common/, owned by the
// lead) and, when it parses, through preset_from_table. Any crash or sanitizer report is a bug.

#include "flock/common/config.hpp"

#include <cstddef>
#include <cstdint>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto table = flock::config::parse_config_text(text, "<fuzz>");
  if (table) (void)flock::config::preset_from_table(*table, "fuzz", "<fuzz>");
  return 0;
}
