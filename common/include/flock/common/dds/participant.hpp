#pragma once
// One DDS participant per process, built from an XML profile (config/dds/flock_profiles.xml):
// the profile chooses the transport and discovery (loopback/SHM, LAN multicast, LAN unicast with
// initial peers, Discovery Server client, UDP-only); the domain id and the swarm name (a DDS
// partition on the one publisher and subscriber, or with ROS 2 names the topics' namespace) come
// from flags; make_publisher / make_subscriber add publishers and subscribers of their own whose
// partitions change at run time (spatial partitions, spatial.hpp). Types are registered without
// type information (docs/interop.md). Every create_* is checked, and
// teardown is delete_contained_entities() then delete_participant(). Writers and readers returned
// here are handles owned by the participant: they are valid until the Participant is destroyed,
// and reader callbacks stop before the destructor returns. Callbacks run on Fast DDS threads.
// With a security enclave (security.hpp, docs/security.md) the participant is authenticated,
// access-controlled and encrypted, and its readers of `state` and `velocity_command` drop a sample
// for vehicle N unless its writer publishes in vehicle N's partition (ReaderCallbacks::on_rejected).
// Every participant tracks the remote participants it discovers (peer_health.hpp); a secure one
// whose handshake with a peer stalls re-creates its DomainParticipant and every entity in it, in
// place: Writer, Reader and the partitioned publishers and subscribers stay valid across it, and a
// write during it is refused (docs/security.md, "Handshakes that stall").

#include "flock/common/app/status_file.hpp"
#include "flock/common/dds/error.hpp"
#include "flock/common/dds/names.hpp"
#include "flock/common/dds/peer_health.hpp"
#include "flock/common/dds/security.hpp"
#include "flock/common/dds/topics.hpp"
#include "flock/common/dds/validation.hpp"

#include <fastdds/dds/core/status/DeadlineMissedStatus.hpp>
#include <fastdds/dds/core/status/IncompatibleQosStatus.hpp>
#include <fastdds/dds/core/status/LivelinessChangedStatus.hpp>
#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <expected>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <shared_mutex>
#include <string>
#include <thread>
#include <vector>

namespace flock::dds {

namespace fdds = eprosima::fastdds::dds;

struct ParticipantOptions {
  int domain_id = 0;
  std::string swarm = "flock";       ///< DDS partition (ROS 2 names: namespace); separates swarms on one domain
  std::string profile = "loopback";  ///< participant profile name in the XML file
  std::string profiles_file;         ///< empty: default_profiles_file()
  std::string node_name = "flock";   ///< participant name, shown by discovery tools
  /// ROS 2 topic and type names (rt/<swarm>/state, flock_msgs::msg::dds_::UavState_) and no
  /// partition, instead of the plain ones (names.hpp, docs/interop.md).
  bool ros2_names = false;
  /// Fault injection for tests: the sending UDP transport drops this share of RTPS DATA messages
  /// (Fast DDS's test_UDPv4Transport, dropDataMessagesPercentage). Needs a UDP-only profile.
  int drop_data_percent = 0;
  /// Fault injection for tests: every sample read on the 'state' topic reaches its callback this late.
  double state_delay_s = 0.0;
  /// DDS-Security enclave folder (DIR/enclaves/NAME, scripts/keystore.sh); empty: no security.
  std::string security_enclave;
  /// The vehicle this process's writers publish for (agents, the leader); 0: none. With security
  /// it must be the enclave's vehicle, and the writers also publish in its partition "@v<N>".
  std::uint32_t vehicle_id = 0;
  /// Who re-creates first when a secure handshake stalls (peer_health.hpp).
  RecoveryRank recovery_rank = RecoveryRank::kVehicle;
  /// A peer not authorised this long after its discovery is reported, and healed (peer_health.hpp).
  double handshake_stall_s = 10.0;
  /// Fault injection for tests: the sending UDP transport drops every DDS-Security handshake
  /// message to the participant of this name, so that the pair never authenticates; with
  /// stall_handshake_once only the first participant does (a re-created one heals it). Needs a
  /// UDP-only profile.
  std::string stall_handshake_with;
  bool stall_handshake_once = false;

  Naming naming() const { return Naming{ros2_names, swarm}; }
};

/// $FLOCK_DDS_PROFILES if set, else the source tree's config/dds/flock_profiles.xml.
std::string default_profiles_file();

template <class Msg>
struct ReaderCallbacks {
  std::function<void(const Msg&, const fdds::SampleInfo&)> on_sample;
  std::function<void(const fdds::RequestedDeadlineMissedStatus&)> on_deadline_missed;
  std::function<void(const fdds::LivelinessChangedStatus&)> on_liveliness_changed;
  std::function<void(const fdds::SubscriptionMatchedStatus&)> on_matched;
  /// A sample dropped before on_sample: with security, a state or velocity_command for vehicle N
  /// from a writer not in vehicle N's partition (RejectReason::kNotOwner).
  std::function<void(std::uint32_t id, const Rejection&)> on_rejected;
};

namespace detail {
/// Where a Writer finds its DataWriter: the participant re-creates it in place on recovery. The
/// guard is the participant's, held exclusively while it re-creates its entities.
struct WriterSlot {
  std::shared_mutex* guard = nullptr;
  fdds::DataWriter* writer = nullptr;  ///< under guard
  fdds::InstanceHandle_t handle;       ///< the latest writer's, under handle_mutex
  mutable std::mutex handle_mutex;
  std::atomic<std::uint64_t> refused{0};  ///< writes refused while the participant was re-created
};
struct ReaderSlot {
  fdds::DataReader* reader = nullptr;  ///< under the participant's guard
};
}  // namespace detail

template <class Msg>
class Writer {
 public:
  Writer() = default;
  explicit Writer(detail::WriterSlot* slot) : slot_(slot) {}
  /// False if the write failed, or while the participant is re-created (never blocks on that).
  bool write(Msg& sample) {
    if (slot_ == nullptr) return false;
    std::shared_lock lock(*slot_->guard, std::try_to_lock);
    if (!lock.owns_lock() || slot_->writer == nullptr) {
      ++slot_->refused;
      return false;
    }
    return slot_->writer->write(&sample);
  }
  /// For a caller on a thread of its own (never a listener's): a write refused because the
  /// participant is being re-created (about 20 ms) is tried again until timeout_s has passed. For
  /// a sample that must not be lost, such as a mission command.
  bool write_waiting(Msg& sample, double timeout_s = 2.0) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (!write(sample)) {
      if (slot_ == nullptr || std::chrono::steady_clock::now() >= end) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return true;
  }
  /// The current DataWriter's handle (a recovery gives the writer a new one).
  fdds::InstanceHandle_t handle() const {
    std::lock_guard lock(slot_->handle_mutex);
    return slot_->handle;
  }
  /// The current DataWriter's matches (all zero while the participant is re-created).
  fdds::PublicationMatchedStatus matched_status() const {
    fdds::PublicationMatchedStatus st;
    std::shared_lock lock(*slot_->guard);
    if (slot_->writer != nullptr) slot_->writer->get_publication_matched_status(st);
    return st;
  }
  int matched_readers() const { return matched_status().current_count; }
  /// Waits up to timeout_s until every matched reliable reader acknowledged every sample.
  bool wait_for_acknowledgments(double timeout_s) const {
    std::shared_lock lock(*slot_->guard);
    return slot_->writer != nullptr &&
           slot_->writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(timeout_s)) ==
               ReturnCode_t::RETCODE_OK;
  }
  explicit operator bool() const { return slot_ != nullptr; }

 private:
  detail::WriterSlot* slot_ = nullptr;
};

template <class Msg>
class Reader {
 public:
  Reader() = default;
  explicit Reader(detail::ReaderSlot* slot) : slot_(slot) {}
  explicit operator bool() const { return slot_ != nullptr; }

 private:
  detail::ReaderSlot* slot_ = nullptr;
};

/// A publisher of its own (Participant::make_publisher). Its writers publish in the participant's
/// partitions (the swarm's; with security also the vehicle's "@v<N>") plus `extra` ones, which
/// set_partitions changes at run time: PARTITION is a changeable QoS, and discovery tells every
/// remote reader, which matches or unmatches the writers as the new partitions say. Not with ROS 2
/// names (no partitions). Owned by the participant; set_partitions is not thread-safe, and it is not
/// for a listener callback (it waits while the participant is re-created).
class PartitionedPublisher {
 public:
  std::expected<void, DdsError> set_partitions(const std::vector<std::string>& extra);
  const std::vector<std::string>& extra_partitions() const { return extra_; }

 private:
  friend class Participant;
  PartitionedPublisher(fdds::Publisher* p, std::vector<std::string> base, std::shared_mutex* guard)
      : publisher_(p), guard_(guard), base_(std::move(base)) {}
  fdds::Publisher* publisher_;  ///< under guard_
  std::shared_mutex* guard_;
  std::vector<std::string> base_;
  std::vector<std::string> extra_;
};

/// A subscriber of its own (Participant::make_subscriber) whose readers read exactly the given
/// partitions (not the swarm's), changeable at run time like PartitionedPublisher's.
class PartitionedSubscriber {
 public:
  std::expected<void, DdsError> set_partitions(const std::vector<std::string>& partitions);
  const std::vector<std::string>& partitions() const { return partitions_; }

 private:
  friend class Participant;
  PartitionedSubscriber(fdds::Subscriber* s, std::shared_mutex* guard) : subscriber_(s), guard_(guard) {}
  fdds::Subscriber* subscriber_;  ///< under guard_
  std::shared_mutex* guard_;
  std::vector<std::string> partitions_;
};

namespace detail {
/// Logs an incompatible-QoS match (a node with another preset or profile) as an error naming the
/// topic, the side ("reader"/"writer") and the policy, and counts it in `counter`.
void report_incompatible_qos(const std::string& topic, const char* side, const fdds::IncompatibleQosStatus& status,
                             std::atomic<int>& counter);

class WriterListener final : public fdds::DataWriterListener {
 public:
  WriterListener(std::string topic, std::atomic<int>& counter) : topic_(std::move(topic)), counter_(counter) {}
  void on_offered_incompatible_qos(fdds::DataWriter*, const fdds::OfferedIncompatibleQosStatus& s) override {
    report_incompatible_qos(topic_, "writer", s, counter_);
  }

 private:
  std::string topic_;
  std::atomic<int>& counter_;
};

/// With security: whether the writer of a sample may publish for vehicle `id` (Participant::owns).
using OwnerCheck = std::function<bool(const fdds::SampleInfo&, std::uint32_t id)>;

template <class Msg>
class CallbackListener final : public fdds::DataReaderListener {
 public:
  /// delay_s > 0: samples reach on_sample that much later, in order, from a thread of this listener.
  /// owner: set, samples whose writer does not own their id are dropped (cb.on_rejected).
  CallbackListener(ReaderCallbacks<Msg> cb, std::atomic<int>& incompatible_qos, double delay_s = 0.0,
                   OwnerCheck owner = {})
      : cb_(std::move(cb)), incompatible_qos_(incompatible_qos), delay_(delay_s), owner_(std::move(owner)) {
    if (delay_s > 0.0) delayer_ = std::thread([this] { deliver_delayed(); });
  }
  ~CallbackListener() override {
    if (!delayer_.joinable()) return;
    {
      std::lock_guard lock(mutex_);
      stopping_ = true;
    }
    wake_.notify_all();
    delayer_.join();
  }
  void on_data_available(fdds::DataReader* reader) override {
    Msg sample;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data || !cb_.on_sample) continue;
      if constexpr (requires { sample.id(); }) {
        if (owner_ && !owner_(info, sample.id())) {
          if (cb_.on_rejected)
            cb_.on_rejected(sample.id(), {RejectReason::kNotOwner, "its writer's identity does not own vehicle " +
                                                                       std::to_string(sample.id()) + " (not in partition " +
                                                                       vehicle_partition(sample.id()) + ")"});
          continue;
        }
      }
      if (!delayer_.joinable()) {
        cb_.on_sample(sample, info);
        continue;
      }
      {
        std::lock_guard lock(mutex_);
        queue_.push_back({Clock::now() + std::chrono::duration_cast<Clock::duration>(delay_), sample, info});
      }
      wake_.notify_all();
    }
  }
  void on_requested_deadline_missed(fdds::DataReader*,
                                    const fdds::RequestedDeadlineMissedStatus& s) override {
    if (cb_.on_deadline_missed) cb_.on_deadline_missed(s);
  }
  void on_liveliness_changed(fdds::DataReader*, const fdds::LivelinessChangedStatus& s) override {
    if (cb_.on_liveliness_changed) cb_.on_liveliness_changed(s);
  }
  void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& s) override {
    if (cb_.on_matched) cb_.on_matched(s);
  }
  void on_requested_incompatible_qos(fdds::DataReader*, const fdds::RequestedIncompatibleQosStatus& s) override {
    report_incompatible_qos(TopicTraits<Msg>::kName, "reader", s, incompatible_qos_);
  }

 private:
  using Clock = std::chrono::steady_clock;
  struct Delayed {
    Clock::time_point due;
    Msg sample;
    fdds::SampleInfo info;
  };
  void deliver_delayed() {
    std::unique_lock lock(mutex_);
    while (!stopping_) {
      if (queue_.empty()) {
        wake_.wait(lock);
        continue;
      }
      if (wake_.wait_until(lock, queue_.front().due) != std::cv_status::timeout && Clock::now() < queue_.front().due)
        continue;
      Delayed d = std::move(queue_.front());
      queue_.pop_front();
      lock.unlock();
      cb_.on_sample(d.sample, d.info);
      lock.lock();
    }
  }

  ReaderCallbacks<Msg> cb_;
  std::atomic<int>& incompatible_qos_;
  std::chrono::duration<double> delay_;
  OwnerCheck owner_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<Delayed> queue_;
  bool stopping_ = false;
  std::thread delayer_;
};
}  // namespace detail

class Participant {
 public:
  static std::expected<std::unique_ptr<Participant>, DdsError> create(const ParticipantOptions& options);
  /// close(), then the members go.
  ~Participant();
  /// Deletes every DDS entity and the participant: once it returns, no listener callback runs.
  /// Idempotent. An owner whose callbacks use this object calls it before it lets go of its
  /// pointer: unique_ptr::reset() nulls the pointer first and then runs the destructor, so a
  /// callback during that destructor read a null pointer (agents and the leader segfaulted on
  /// stop, in pthread_mutex_lock at address 0x1c8).
  void close();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  /// A writer on the participant's publisher, or on `on` (make_publisher).
  template <class Msg>
  std::expected<Writer<Msg>, DdsError> make_writer(const EndpointOptions& options = {},
                                                   PartitionedPublisher* on = nullptr) {
    auto slot = add_writer(TopicTraits<Msg>::kName, [] { return new typename TopicTraits<Msg>::PubSubType(); },
                           options, on);
    if (!slot) return std::unexpected(slot.error());
    return Writer<Msg>(*slot);
  }

  /// A reader on the participant's subscriber (the swarm's partition), or on `on` (make_subscriber).
  template <class Msg>
  std::expected<Reader<Msg>, DdsError> make_reader(ReaderCallbacks<Msg> callbacks,
                                                   const EndpointOptions& options = {},
                                                   PartitionedSubscriber* on = nullptr) {
    const double delay_s = std::string(TopicTraits<Msg>::kName) == "state" ? options_.state_delay_s : 0.0;
    auto listener = std::make_unique<detail::CallbackListener<Msg>>(std::move(callbacks), incompatible_qos_, delay_s,
                                                                    owner_check(TopicTraits<Msg>::kName));
    auto slot = add_reader(TopicTraits<Msg>::kName, [] { return new typename TopicTraits<Msg>::PubSubType(); },
                           options, std::move(listener), on);
    if (!slot) return std::unexpected(slot.error());
    return Reader<Msg>(*slot);
  }

  /// A publisher of its own, in the participant's partitions plus `extra` (PartitionedPublisher);
  /// with `only_extra`, in the `extra` ones alone (not empty: no publisher in the default partition).
  std::expected<PartitionedPublisher*, DdsError> make_publisher(const std::vector<std::string>& extra,
                                                                bool only_extra = false);
  /// A subscriber of its own, reading exactly `partitions` (PartitionedSubscriber).
  std::expected<PartitionedSubscriber*, DdsError> make_subscriber(const std::vector<std::string>& partitions);

  /// Remote endpoints refused so far for an incompatible QoS (each is also logged as an error).
  int incompatible_qos_count() const { return incompatible_qos_.load(); }
  const ParticipantOptions& options() const { return options_; }
  bool secure() const { return !options_.security_enclave.empty(); }
  /// Whether a remote writer publishes in a vehicle pose partition of this swarm ("<swarm>.p.*"),
  /// from discovery; nullopt for a writer not discovered (yet). A sample's writer is its
  /// SampleInfo::publication_handle. (A pose writer in the cells alone, as flock-sim's and
  /// flock-mocap-bridge's were before the pose partitions, is not: its agent keeps reading the
  /// swarm's partition, where that writer publishes too.)
  std::optional<bool> writer_in_pose_partitions(const fdds::InstanceHandle_t& writer) const;

  /// The remote participants discovered, with their authentication state.
  std::vector<PeerView> peers() const;
  /// Times this participant was re-created to heal a stalled handshake (lock-free).
  int recoveries() const { return recoveries_.load(); }
  /// Writes refused so far because they came while the participant was re-created.
  std::uint64_t writes_refused() const;
  /// Re-creates the DomainParticipant and every entity in it now (what a stalled handshake
  /// triggers; public for tests). Not from a listener callback.
  std::expected<void, DdsError> recreate(const std::string& reason);

 private:
  explicit Participant(ParticipantOptions options);

  class DiscoveryListener;
  struct TopicRecord {
    std::function<fdds::TopicDataType*()> make_type;
    fdds::Topic* topic = nullptr;
  };
  struct WriterRecord {
    std::string topic;
    fdds::DataWriterQos qos;
    PartitionedPublisher* on = nullptr;  ///< nullptr: the participant's publisher
    std::unique_ptr<fdds::DataWriterListener> listener;
    std::unique_ptr<detail::WriterSlot> slot;
  };
  struct ReaderRecord {
    std::string topic;
    fdds::DataReaderQos qos;
    std::optional<std::string> content_filter;
    PartitionedSubscriber* on = nullptr;  ///< nullptr: the participant's subscriber
    std::unique_ptr<fdds::DataReaderListener> listener;
    std::unique_ptr<detail::ReaderSlot> slot;
  };

  /// With security, for the topics whose samples carry a vehicle id (state, velocity_command):
  /// the writer of a sample must own its id. Otherwise empty (no check).
  detail::OwnerCheck owner_check(const std::string& topic);
  std::expected<detail::WriterSlot*, DdsError> add_writer(const std::string& topic,
                                                          std::function<fdds::TopicDataType*()> make_type,
                                                          const EndpointOptions& options, PartitionedPublisher* on);
  std::expected<detail::ReaderSlot*, DdsError> add_reader(const std::string& topic,
                                                          std::function<fdds::TopicDataType*()> make_type,
                                                          const EndpointOptions& options,
                                                          std::unique_ptr<fdds::DataReaderListener> listener,
                                                          PartitionedSubscriber* on);
  // Under guard_ held exclusively, or before the participant is shared (create): the entities.
  std::expected<void, DdsError> create_domain_participant();
  std::expected<void, DdsError> create_pub_sub();
  std::expected<fdds::Topic*, DdsError> topic_locked(const std::string& name);
  std::expected<void, DdsError> instantiate(WriterRecord& w);
  std::expected<void, DdsError> instantiate(ReaderRecord& r);
  void delete_domain_participant();
  /// The partitions of every publisher: the swarm's, with security also the vehicle's.
  std::vector<std::string> base_publisher_partitions() const;
  /// The health thread: peer_health's tick once a second, and the recovery it asks for.
  void watch_peers();

  ParticipantOptions options_;
  fdds::DomainParticipantQos qos_;
  /// Held exclusively while the entities are re-created; shared by writes and partition moves.
  mutable std::shared_mutex guard_;
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  mutable std::mutex records_mutex_;  ///< the records' containers (entities made from several threads)
  std::map<std::string, TopicRecord> topics_;
  int filter_count_ = 0;
  std::atomic<int> incompatible_qos_{0};
  std::vector<WriterRecord> writers_;
  std::vector<ReaderRecord> readers_;
  std::vector<std::unique_ptr<PartitionedPublisher>> own_publishers_;
  std::vector<std::unique_ptr<PartitionedSubscriber>> own_subscribers_;
  WriterOwnership ownership_;
  std::unique_ptr<DiscoveryListener> discovery_listener_;
  mutable std::mutex own_prefix_mutex_;
  GuidPrefix own_prefix_{};
  std::atomic<int> recoveries_{0};
  mutable std::mutex health_mutex_;  ///< health_, health_stop_
  PeerHealth health_;
  std::thread health_thread_;
  struct StallHook;  ///< the handshake fault injection's state, shared with the transport's filter
  std::shared_ptr<StallHook> stall_;
  std::condition_variable health_wake_;
  bool health_stop_ = false;
};

/// Whether two writers (publication handles: their GUIDs) are of one process, or with security of
/// one identity: the first 6 bytes of the GUID prefix (plain: vendor, host, pid; with security the
/// DDS-Security spec derives them from the certificate's subject; peer_health.hpp). A process
/// that re-created its participant writes the same vehicle's samples through such a new writer.
inline bool same_process(const fdds::InstanceHandle_t& a, const fdds::InstanceHandle_t& b) {
  for (int i = 0; i < 6; ++i)
    if (a.value[i] != b.value[i]) return false;
  return true;
}

/// Writes what `participant` knows of its peers into a node's status file: "dds_peers" (each
/// remote participant: guid, name, subject, state authorised / pending / refused / discovered,
/// for_s in that state), the counts per state, "dds_recoveries" and "dds_writes_refused".
void report_peers(const Participant& participant, app::StatusFile& status);

/// Closes `participant` while the owner's pointer to it is still set, then deletes it: what every
/// node's destructor does (Participant::close says why).
inline void close_and_reset(std::unique_ptr<Participant>& participant) {
  if (participant) participant->close();
  participant.reset();
}

}  // namespace flock::dds
