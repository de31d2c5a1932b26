#include "flock/common/app/logging.hpp"

#include <spdlog/sinks/stdout_sinks.h>

namespace flock::app {

std::expected<void, std::string> set_log_level(std::string_view level) {
  const auto parsed = spdlog::level::from_str(std::string(level));
  if (parsed == spdlog::level::off && level != "off") {
    return std::unexpected("unknown log level '" + std::string(level) +
                           "' (trace, debug, info, warn, error, off)");
  }
  spdlog::set_level(parsed);
  return {};
}

std::shared_ptr<spdlog::logger> make_logger(const std::string& name) {
  static std::mutex mutex;
  std::lock_guard lock(mutex);
  if (auto existing = spdlog::get(name)) return existing;
  auto logger = spdlog::stderr_logger_mt(name);
  logger->set_pattern("[%Y-%m-%d %H:%M:%S.%e] [%n] [%l] %v");
  logger->set_level(spdlog::get_level());
  logger->flush_on(spdlog::level::info);
  return logger;
}

bool RateLimiter::allow(const std::string& key) {
  const auto now = std::chrono::steady_clock::now();
  std::lock_guard lock(mutex_);
  auto it = last_.find(key);
  if (it != last_.end() && now - it->second < period_) return false;
  last_[key] = now;
  return true;
}

}  // namespace flock::app
