#pragma once
// Recoverable DDS-layer failures: which entity could not be created, and a message fit for a user.

#include <string>

namespace flock::dds {

enum class DdsErrc {
  kBadOption,     ///< a flag or preset value the node cannot run with (the message names it)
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
  kSecurity,      ///< no enclave where one is required, or an enclave file that is missing or does not verify
};

struct DdsError {
  DdsErrc code;
  std::string message;
};

/// The process exit code for a start-up failure of this kind (common/exit_code.hpp).
int exit_code(DdsErrc code);

}  // namespace flock::dds
