#pragma once
// The swarm monitor: a DDS reader like any other. It keeps the latest UavState of every vehicle
// and the pose→command latency of every VelocityCommand computed from a fresh pose
// (command.stamp_ns − command.pose_stamp_ns: pose transport + control + write, one host's clock),
// records one frame per control period into common::RunRecorder (the same files as
// flock-experiment), publishes SwarmMetrics, and sends the swarm's mission commands. Deadline
// misses and rejected samples are the sums of the counters every vehicle reports in its state,
// plus the monitor's own; it validates every state like an agent does (bad samples are not recorded).
// It reads the pose topic too: an airframe whose state stopped (or never came) but whose pose is
// current and above core::kLandedAltitude_m is recorded from its pose, with mode LOST, so that
// d_min and the unsafe count cover every vehicle still flying.

#include "flock/common/app/latency_histogram.hpp"
#include "flock/common/app/logging.hpp"
#include "flock/common/dds/participant.hpp"
#include "flock/common/dds/validation.hpp"

#include <flock/common/config.hpp>
#include <flock/common/failsafe/mode_machine.hpp>
#include <flock/common/run_recorder.hpp>

#include <expected>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace flock::swarm {

struct Progress {
  std::map<std::string, int> modes;
  int vehicles = 0;
  double order = 0.0;
  double d_min_m = 0.0;
  bool have_metrics = false;
};

class Monitor {
 public:
  static std::expected<std::unique_ptr<Monitor>, dds::DdsError> create(const dds::ParticipantOptions& dds,
                                                                       const config::Preset& preset,
                                                                       common::RunInfo info);
  ~Monitor();

  bool send_mission(failsafe::Mission mission, std::uint32_t target_id = 0);
  /// Vehicles whose state arrived within the last second.
  int vehicles_alive(double now_s) const;
  /// Why vehicle `id`, whose participant announces `participant_name`, is not alive here: not
  /// discovered; discovered but not authenticated with the monitor (pending N s, or refused); no
  /// pose of it heard; or its state not heard. Empty when it is alive.
  std::string why_missing(std::uint32_t id, const std::string& participant_name, double now_s) const;
  /// The monitor's participant (its peers, its recoveries).
  const dds::Participant& participant() const { return *participant_; }
  /// Records one frame at scenario time t_s: vehicles whose state is at most two deadlines (6·Δt)
  /// old, and every other vehicle whose pose is that fresh and airborne (mode LOST).
  void sample(double t_s, double now_s);
  Progress progress(double now_s) const;
  std::map<std::string, double> extras() const;
  /// Leaves the DDS domain (no more samples; what was recorded stays). flock-swarm calls it
  /// before it stops the vehicles: Fast DDS 2.9 (Debian's build keeps its assertions) once
  /// aborted flock-swarm in its lease check of a participant that was leaving
  /// (PDP::check_remote_participant_liveliness), before the run folder was written.
  void leave_domain();
  const common::RunRecorder& recorder() const { return recorder_; }
  common::RunRecorder& recorder() { return recorder_; }

 private:
  struct Seen {
    msg::UavState state;
    double rx_s = 0.0;
    eprosima::fastrtps::rtps::InstanceHandle_t writer;
  };
  Monitor(const config::Preset& preset, common::RunInfo info);

  config::Preset preset_;
  common::RunRecorder recorder_;
  std::shared_ptr<spdlog::logger> log_;
  mutable std::mutex mutex_;
  std::map<std::uint32_t, Seen> seen_;
  struct Posed {
    core::Vec3 position_m;
    core::Vec3 velocity_mps;
    double rx_s = 0.0;
  };
  std::map<std::uint32_t, Posed> posed_;  ///< latest valid pose of every id
  app::LatencyHistogram latency_us_;  ///< pose stamp to command stamp (the agent's part of a cycle)
  std::uint64_t own_deadline_misses_ = 0;
  dds::ValidationLimits limits_;
  std::unique_ptr<dds::RejectLog> rejects_;
  std::uint32_t mission_seq_ = 0;
  std::unique_ptr<dds::Participant> participant_;
  dds::Writer<msg::MissionCommand> mission_writer_;
  dds::Writer<msg::SwarmMetrics> metrics_writer_;
};

}  // namespace flock::swarm
