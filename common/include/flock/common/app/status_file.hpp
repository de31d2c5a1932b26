#pragma once
// A small per-process status report (JSON) that nodes rewrite now and then and at exit, so that
// supervisors and tests can read counters and mode transitions without parsing logs. Keys are
// flat numbers, strings or structured values plus one "events" array of {t_s, text}. Writes go to a temporary file
// renamed into place, so a reader never sees half a file.

#include "flock/common/json.hpp"

#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace flock::app {

class StatusFile {
 public:
  explicit StatusFile(std::string path) : path_(std::move(path)) {}
  void set(const std::string& key, double value);
  void set(const std::string& key, const std::string& value);
  /// A structured value (an array of records, say), written as it is.
  void set_json(const std::string& key, common::Json value);
  void event(double t_s, const std::string& text);
  /// No-op with an empty path. Returns false if the file could not be written.
  bool write() const;

 private:
  std::string path_;
  mutable std::mutex mutex_;
  std::map<std::string, double> numbers_;
  std::map<std::string, std::string> strings_;
  std::map<std::string, common::Json> values_;
  std::vector<std::pair<double, std::string>> events_;
};


}  // namespace flock::app
