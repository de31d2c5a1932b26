#include "flock/common/data_dir.hpp"

#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace flock::common {

std::string data_dir() {
  if (const char* env = std::getenv("FLOCK_DATA_DIR"); env && *env) return env;
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return "share/flock";  // no /proc: relative to the working directory
  return (exe.parent_path().parent_path() / "share" / "flock").lexically_normal().string();
}

std::string data_path(std::string_view relative, const char* env_var) {
  if (env_var != nullptr) {
    if (const char* env = std::getenv(env_var); env && *env) return env;
  }
  return (std::filesystem::path(data_dir()) / relative).string();
}

}  // namespace flock::common
