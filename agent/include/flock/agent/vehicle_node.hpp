#pragma once
// The DDS node around one vehicle's guidance (core/guidance.hpp), shared by flock-agent (a
// follower: core's controller on k-NN + leader) and flock-leader (its reference path). The node owns
// I/O, timing and the failsafe mode machine; what the vehicle flies, and its role, come from the
// guidance it is given. It keeps the latest own pose
// (pose topic; other ids' poses are dropped), the latest state of every other vehicle (state topic) and the
// mission commands (MissionGate: EMERGENCY_STOP always obeyed; others ordered per writer). It steps on the arrival of its own pose, at most once per 0.8·Δt, and on a
// 1.5·Δt timer when poses stop: mode machine, neighbours fresher than
// failsafe.neighbour_timeout_s (and alive by liveliness), guidance, then it publishes its UavState
// (stamped with the pose it was computed from) and its VelocityCommand. A vehicle whose state is
// lost stays in the clique as a stationary obstacle at its latest pose (other ids' poses are kept
// for this), else at its last state's position, while it is within the desired distance d_t and
// until it is known to be on the ground (core/lost_vehicles.hpp); so is a vehicle with a pose
// whose state was never heard. A leader reporting HOLD (pose lost), LANDING, LANDED or EMERGENCY
// counts as lost. Failsafe policy (architecture.md) lives here and in ModeMachine, never
// in core. It refuses to start when another process already publishes its id, and stops writing
// velocity commands while one is heard during its run (resuming 1 s after the other went quiet). A
// jog is clamped to v_max and never closes on a neighbour nearer than d_t (core::jog_velocity). DDS listeners and
// the main loop share one mutex; EMERGENCY_STOP is answered from the listener so that it does not
// wait for the next step. Neighbour states are predicted (p + v·t + u·t²/2, v + u·t) to the
// stamp of the own pose (the agents' phases differ by up to one period). Own velocity: from the
// pose sample if it carries one, else a filtered finite difference of positions; zero once the
// own pose is older than failsafe.pose_timeout_s.
// Spatial partitions (dds/spatial.hpp, docs/swarm.md): the state and pose readers are on a
// subscriber of their own that reads the 3 × 3 block of cells around this vehicle's cell plus the
// leader's partition (the swarm's until the first own pose), and the state writer publishes in the
// cell too (the leader's also in "<swarm>.leader"); both move when the vehicle changes cell (the
// hysteresis rule), from the run loop's thread. A vehicle whose writer unmatches while it is
// farther than the guaranteed radius left the block: it is forgotten, not lost.

#include <flock/common/flight_setup.hpp>
#include <flock/core/guidance.hpp>
#include "flock/common/app/logging.hpp"
#include "flock/common/app/latency_histogram.hpp"
#include "flock/common/dds/mission_gate.hpp"
#include "flock/common/failsafe/mode_machine.hpp"
#include "flock/common/dds/participant.hpp"
#include "flock/common/dds/spatial.hpp"
#include "flock/common/app/run_shell.hpp"
#include "flock/common/app/status_file.hpp"
#include "flock/common/dds/validation.hpp"

#include <flock/common/config.hpp>
#include <flock/core/lost_vehicles.hpp>
#include <flock/core/velocity_estimator.hpp>

#include <atomic>
#include <expected>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace flock::agent {

struct VehicleOptions {
  int id = 2;
  bool autostart = false;    ///< act as if START had been received
  double id_check_s = 1.0;   ///< listen this long for another writer of our id before starting
  std::string status_file;
};

/// "agent" for a follower, "leader" for the leader: the node's name in logs and status files.
constexpr std::string_view node_name(core::Role role) { return role == core::Role::kLeader ? "leader" : "agent"; }

class VehicleNode {
 public:
  /// A follower or the leader, as `guidance` (config::make_follower_guidance / make_leader_guidance)
  /// decides: its role() is the vehicle's role.
  static std::expected<std::unique_ptr<VehicleNode>, dds::DdsError> create(const dds::ParticipantOptions& dds,
                                                                           const config::Preset& preset,
                                                                           const VehicleOptions& options,
                                                                           std::unique_ptr<core::Guidance> guidance);
  ~VehicleNode();
  /// Runs until `stop`; returns the process exit code.
  int run(app::StopSignal& stop);

 private:
  struct Other {
    msg::UavState state;
    double rx_s = 0.0;
    eprosima::fastrtps::rtps::InstanceHandle_t writer;
    bool alive = true;
    bool dropped = false;    ///< state lost: an obstacle until on the ground
    bool on_ground = false;  ///< lost and known to be on the ground: out of the clique
  };

  VehicleNode(const config::Preset& preset, VehicleOptions options, std::unique_ptr<core::Guidance> guidance);
  std::expected<void, dds::DdsError> connect(const dds::ParticipantOptions& dds);
  std::expected<void, dds::DdsError> check_duplicate_id();
  /// Positions of the other airframes that cannot get out of the way: state lost or never heard,
  /// or reporting HOLD without a pose, LANDING, EMERGENCY or WAITING; none known to be on the ground.
  std::vector<core::Vec3> passive_airframes_locked(double now_s, bool planar) const;
  /// The vehicles with a pose but no state ever heard, as lost vehicles at their pose.
  std::vector<std::pair<std::uint32_t, core::OtherVehicle>> unseen_airframes_locked() const;
  /// A pose from the own pose reader (`own_reader`: this vehicle's pose partition, or every pose
  /// without spatial partitions) or from the airframe reader of the block (the decimated copies,
  /// whose own-id sample is not the own pose).
  void on_pose(const msg::MocapPose& p, const eprosima::fastdds::dds::SampleInfo& info, bool own_reader);
  void on_pose_deadline_missed(const eprosima::fastdds::dds::RequestedDeadlineMissedStatus& s);
  void on_state(const msg::UavState& s, const eprosima::fastdds::dds::SampleInfo& info);
  void on_state_liveliness(const eprosima::fastdds::dds::LivelinessChangedStatus& s);
  /// A state or pose writer unmatched: with spatial partitions, the vehicles it wrote for that are
  /// beyond the guaranteed radius left the block and are forgotten.
  void on_writer_unmatched(bool state, const eprosima::fastrtps::rtps::InstanceHandle_t& writer);
  /// Run loop: moves the subscriber and the state writer to the cell on_pose decided.
  void apply_cell_change();
  void on_mission(const msg::MissionCommand& m, const eprosima::fastdds::dds::SampleInfo& info);
  void on_deadline_missed(const char* topic, std::uint32_t count);
  /// Samples built under the lock and written after it is released: a write may deliver to this
  /// process's own readers synchronously, on this thread.
  struct Outgoing {
    msg::VelocityCommand command;
    msg::UavState state;
  };
  std::optional<Outgoing> step_locked(double now_s, bool pose_triggered);
  /// step_locked plus the cycle's bookkeeping (hop times, the last step's time and pose).
  std::optional<Outgoing> cycle_locked(double now_s, bool pose_triggered);
  Outgoing outgoing_locked(const core::Vec3& velocity_cmd, const core::Vec3& input,
                           const std::vector<int>& neighbours, bool pose_triggered);
  void publish(std::optional<Outgoing> out);
  void log_transition(const failsafe::Transition& t, double now_s);
  failsafe::Freshness freshness(double now_s) const;
  /// False while another writer of our id was heard within the last second (during run()).
  bool commanding_locked(double now_s) const;
  void write_status();

  config::Preset preset_;
  VehicleOptions options_;
  std::unique_ptr<core::Guidance> guidance_;
  const core::Role role_;
  std::shared_ptr<spdlog::logger> log_;
  dds::RejectLog rejects_;
  dds::ValidationLimits limits_;
  app::RateLimiter warn_limit_{std::chrono::milliseconds(2000)};
  app::StatusFile status_;
  failsafe::ModeMachine machine_;
  failsafe::SampleLossWindow state_loss_;  ///< the other vehicles' state samples lost (link health)
  double state_loss_max_ = 0.0;        ///< the highest loss fraction seen, for the status file
  const double dt_s_;
  const double obstacle_range_m_;  ///< a lost vehicle enters the clique within d_t of us

  mutable std::mutex mutex_;
  std::size_t unseen_airframes_max_ = 0;
  int recoveries_at_pose_ = 0;  ///< the participant's re-creations when the latest own pose arrived  ///< the most airframes without a state at a status write
  // own pose
  std::optional<msg::MocapPose> pose_;
  double pose_rx_s_ = 0.0;
  std::uint64_t pose_seq_ = 0;
  std::uint64_t stepped_pose_seq_ = 0;
  double last_step_s_ = 0.0;  ///< monotonic time of the latest step (pose callback or loop)
  double pose_interval_s_ = 1.0;  ///< own poses' mean inter-arrival time (moving average)
  core::Vec3 velocity_est_mps_ = core::Vec3::Zero();
  /// Velocity from poses that carry none (velocity_valid false); the mocap bridge fills it itself.
  core::VelocityEstimator velocity_filter_{core::VelocityEstimatorParams{}};
  // others
  std::map<std::uint32_t, Other> others_;
  std::optional<double> leader_rx_s_;
  std::map<std::uint32_t, core::Vec3> other_pose_m_;  ///< latest valid pose position of every other id
  std::map<std::uint32_t, eprosima::fastrtps::rtps::InstanceHandle_t> other_pose_writer_;  ///< who wrote it
  /// The state instances of the vehicles in others_: state deadline misses of another (forgotten)
  /// vehicle's instance are not counted.
  std::map<eprosima::fastrtps::rtps::InstanceHandle_t, std::uint32_t> state_instance_id_;
  // spatial partitions
  bool spatial_ = false;
  double sensing_radius_m_;                   ///< the guidance's (capped with spatial partitions)
  std::optional<core::Cell> cell_;            ///< this vehicle's cell (hysteresis rule), decided in on_pose
  std::optional<core::Cell> applied_cell_;    ///< the cell the subscriber and state writer are in
  bool cell_move_failed_ = false;             ///< the latest move failed: retried by the loop, not spun on
  /// Whether the writer of this vehicle's own pose publishes in the vehicles' pose partitions (from
  /// discovery; unknown until a pose of a discovered writer arrives). Until it is
  /// known to, both subscribers also read the swarm partition, where every pose source publishes:
  /// a source that does not publish in them (another vendor's mocap node) keeps it so.
  std::optional<bool> own_pose_in_partition_;
  bool foreign_pose_source_ = false;          ///< warned: the own pose's writer stays outside the pose partitions
  std::optional<double> first_own_pose_s_;    ///< monotonic s
  bool read_whole_swarm_ = true;              ///< the swarm partition is wanted as well as the block
  bool applied_whole_swarm_ = true;           ///< the subscriber reads the swarm partition now
  std::uint64_t cell_changes_ = 0;
  std::uint64_t neighbours_forgotten_ = 0;    ///< left the block beyond the guaranteed radius
  std::uint64_t lost_within_sensing_ = 0;     ///< a vehicle within the sensing radius was lost
  // received samples (all ids, before any filter), per status interval and in all
  std::uint64_t state_rx_ = 0, pose_rx_ = 0, state_rx_bytes_ = 0, pose_rx_bytes_ = 0;
  std::uint64_t state_rx_at_status_ = 0, pose_rx_at_status_ = 0, state_bytes_at_status_ = 0, pose_bytes_at_status_ = 0;
  std::uint64_t own_pose_rx_ = 0, own_pose_rx_at_status_ = 0;  ///< own-id poses on the own pose reader
  double status_rx_s_ = 0.0;
  // own output memory
  core::Vec3 last_input_mps2_ = core::Vec3::Zero();
  std::uint32_t control_seq_ = 0;
  dds::MissionGate mission_gate_;
  std::optional<std::pair<double, core::Vec3>> jog_;  ///< (until s, velocity)
  bool guided_ = false;  ///< last step flew under guidance (for on_resume)
  // counters
  std::uint64_t deadline_misses_ = 0;
  /// The pose topic's instance of this vehicle's id, once a pose of it arrived: pose deadline
  /// misses of other ids' instances are not this vehicle's.
  std::optional<eprosima::fastrtps::rtps::InstanceHandle_t> own_pose_instance_;
  std::uint64_t steps_ = 0;
  /// One control cycle hop by hop, over the whole run (status: `<hop>_us_p50/_p99/_p999`): pose
  /// stamp to its arrival here, arrival to the step's start, the step, the command's write.
  app::LatencyHistogram rx_delay_us_, wake_delay_us_, step_us_, command_write_us_;
  double estop_latency_ms_ = -1.0;
  /// Another writer of our own id's state: before run(), create() refuses to start; during run(),
  /// this node stops writing velocity commands (two commanders of one vehicle: neither is trusted).
  std::optional<std::uint32_t> duplicate_seen_;
  std::optional<double> duplicate_rx_s_;  ///< mono time of the latest such state
  bool running_ = false;
  double t0_wall_s_ = 0.0;
  double pose_rx_wall_s_ = 0.0;
  std::atomic<app::StopSignal*> wake_{nullptr};

  std::unique_ptr<dds::Participant> participant_;
  std::optional<dds::CellWriter<msg::UavState>> state_writer_;
  dds::PartitionedSubscriber* neighbour_subscriber_ = nullptr;  ///< state and airframe readers (spatial only)
  dds::PartitionedSubscriber* own_pose_subscriber_ = nullptr;   ///< the own pose reader (spatial only)
  dds::Writer<msg::VelocityCommand> command_writer_;
};

}  // namespace flock::agent
