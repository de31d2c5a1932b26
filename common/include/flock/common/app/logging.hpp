#pragma once
// Named spdlog loggers for the nodes, one per component ("agent.3", "sim", "dds", …), and a rate
// limiter so that a repeating fault is logged once per period, not once per sample.

#include <spdlog/spdlog.h>

#include <chrono>
#include <expected>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>

namespace flock::app {

/// Sets the global level ("trace", "debug", "info", "warn", "error", "off"); refuses unknown names.
std::expected<void, std::string> set_log_level(std::string_view level);

/// A colour-free stderr logger with millisecond stamps; the same name returns the same logger.
std::shared_ptr<spdlog::logger> make_logger(const std::string& name);

/// allow(key) is true at most once per `period` for each key. Thread-safe.
class RateLimiter {
 public:
  explicit RateLimiter(std::chrono::milliseconds period) : period_(period) {}
  bool allow(const std::string& key);

 private:
  std::chrono::milliseconds period_;
  std::mutex mutex_;
  std::map<std::string, std::chrono::steady_clock::time_point> last_;
};

}  // namespace flock::app
