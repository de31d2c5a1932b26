#include "flock/common/dds/status_file.hpp"

#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <fstream>

namespace flock::dds {

std::string json_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) out += fmt::format("\\u{:04x}", c);
        else out += c;
    }
  }
  return out;
}

void StatusFile::set(const std::string& key, double value) {
  std::lock_guard lock(mutex_);
  numbers_[key] = value;
}

void StatusFile::set(const std::string& key, const std::string& value) {
  std::lock_guard lock(mutex_);
  strings_[key] = value;
}

void StatusFile::event(double t_s, const std::string& text) {
  std::lock_guard lock(mutex_);
  events_.emplace_back(t_s, text);
}

bool StatusFile::write() const {
  if (path_.empty()) return true;
  std::string json = "{\n";
  {
    std::lock_guard lock(mutex_);
    for (const auto& [k, v] : strings_) json += fmt::format("  \"{}\": \"{}\",\n", json_escape(k), json_escape(v));
    for (const auto& [k, v] : numbers_) {
      json += fmt::format("  \"{}\": {},\n", json_escape(k), !std::isfinite(v) ? std::string("null") : std::abs(v) >= 1e6 ? fmt::format("{:.4f}", v) : fmt::format("{:.9g}", v));
    }
    json += "  \"events\": [";
    for (std::size_t i = 0; i < events_.size(); ++i) {
      json += fmt::format("{}\n    {{\"t_s\": {:.4f}, \"text\": \"{}\"}}", i ? "," : "", events_[i].first,
                          json_escape(events_[i].second));
    }
    json += "\n  ]\n}\n";
  }
  const std::string tmp = path_ + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    if (!out) return false;
    out << json;
    if (!out) return false;
  }
  return std::rename(tmp.c_str(), path_.c_str()) == 0;
}

}  // namespace flock::dds
