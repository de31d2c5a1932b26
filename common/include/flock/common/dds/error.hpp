#pragma once
// Recoverable DDS-layer failures: which entity could not be created, and a message fit for a user.

#include <string>

namespace flock::dds {

enum class DdsErrc {
  kProfileFile,   ///< the XML profiles file could not be loaded
  kProfile,       ///< a named profile is missing from the loaded files
  kParticipant,
  kType,
  kTopic,
  kPublisher,
  kSubscriber,
  kWriter,
  kReader,
  kDuplicateId,   ///< another process already publishes this vehicle id
};

struct DdsError {
  DdsErrc code;
  std::string message;
};

}  // namespace flock::dds
