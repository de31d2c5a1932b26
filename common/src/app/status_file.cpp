#include "flock/common/app/status_file.hpp"

#include "flock/common/json.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>

namespace flock::app {

void StatusFile::set(const std::string& key, double value) {
  std::lock_guard lock(mutex_);
  numbers_[key] = value;
}

void StatusFile::set(const std::string& key, const std::string& value) {
  std::lock_guard lock(mutex_);
  strings_[key] = value;
}

void StatusFile::set_json(const std::string& key, common::Json value) {
  std::lock_guard lock(mutex_);
  values_[key] = std::move(value);
}

void StatusFile::event(double t_s, const std::string& text) {
  std::lock_guard lock(mutex_);
  events_.emplace_back(t_s, text);
}

bool StatusFile::write() const {
  if (path_.empty()) return true;
  common::Json doc = common::Json::object();
  {
    std::lock_guard lock(mutex_);
    for (const auto& [k, v] : strings_) doc[k] = v;
    // Nine significant digits as before: large values (wall-clock stamps) keep 4 decimals.
    for (const auto& [k, v] : numbers_) doc[k] = common::json_number(v, std::abs(v) >= 1e6 ? 4 : 9);
    for (const auto& [k, v] : values_) doc[k] = v;
    common::Json events = common::Json::array();
    for (const auto& [t_s, text] : events_) events.push_back({{"t_s", common::json_number(t_s, 4)}, {"text", text}});
    doc["events"] = std::move(events);
  }
  const std::string json = common::json_text(doc);
  const std::string tmp = path_ + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    if (!out) return false;
    out << json;
    if (!out) return false;
  }
  return std::rename(tmp.c_str(), path_.c_str()) == 0;
}

}  // namespace flock::app
