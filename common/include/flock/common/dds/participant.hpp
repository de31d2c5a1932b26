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

#include "flock/common/dds/error.hpp"
#include "flock/common/dds/names.hpp"
#include "flock/common/dds/security.hpp"
#include "flock/common/dds/topics.hpp"
#include "flock/common/dds/validation.hpp"

#include <fastdds/dds/core/status/DeadlineMissedStatus.hpp>
#include <fastdds/dds/core/status/IncompatibleQosStatus.hpp>
#include <fastdds/dds/core/status/LivelinessChangedStatus.hpp>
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

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <expected>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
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

template <class Msg>
class Writer {
 public:
  Writer() = default;
  explicit Writer(fdds::DataWriter* w) : writer_(w) {}
  bool write(Msg& sample) { return writer_ != nullptr && writer_->write(&sample); }
  fdds::InstanceHandle_t handle() const { return writer_->get_instance_handle(); }
  fdds::DataWriter* raw() const { return writer_; }
  explicit operator bool() const { return writer_ != nullptr; }

 private:
  fdds::DataWriter* writer_ = nullptr;
};

template <class Msg>
class Reader {
 public:
  Reader() = default;
  explicit Reader(fdds::DataReader* r) : reader_(r) {}
  fdds::DataReader* raw() const { return reader_; }
  explicit operator bool() const { return reader_ != nullptr; }

 private:
  fdds::DataReader* reader_ = nullptr;
};

/// A publisher of its own (Participant::make_publisher). Its writers publish in the participant's
/// partitions (the swarm's; with security also the vehicle's "@v<N>") plus `extra` ones, which
/// set_partitions changes at run time: PARTITION is a changeable QoS, and discovery tells every
/// remote reader, which matches or unmatches the writers as the new partitions say. Not with ROS 2
/// names (no partitions). Owned by the participant; set_partitions is not thread-safe.
class PartitionedPublisher {
 public:
  std::expected<void, DdsError> set_partitions(const std::vector<std::string>& extra);
  const std::vector<std::string>& extra_partitions() const { return extra_; }
  fdds::Publisher* raw() const { return publisher_; }

 private:
  friend class Participant;
  PartitionedPublisher(fdds::Publisher* p, std::vector<std::string> base) : publisher_(p), base_(std::move(base)) {}
  fdds::Publisher* publisher_;
  std::vector<std::string> base_;
  std::vector<std::string> extra_;
};

/// A subscriber of its own (Participant::make_subscriber) whose readers read exactly the given
/// partitions (not the swarm's), changeable at run time like PartitionedPublisher's.
class PartitionedSubscriber {
 public:
  std::expected<void, DdsError> set_partitions(const std::vector<std::string>& partitions);
  const std::vector<std::string>& partitions() const { return partitions_; }
  fdds::Subscriber* raw() const { return subscriber_; }

 private:
  friend class Participant;
  explicit PartitionedSubscriber(fdds::Subscriber* s) : subscriber_(s) {}
  fdds::Subscriber* subscriber_;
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
    auto topic = topic_for<Msg>();
    if (!topic) return std::unexpected(topic.error());
    auto w = create_writer(*topic, TopicTraits<Msg>::kName, options, on != nullptr ? on->raw() : publisher_);
    if (!w) return std::unexpected(w.error());
    return Writer<Msg>(*w);
  }

  /// A reader on the participant's subscriber (the swarm's partition), or on `on` (make_subscriber).
  template <class Msg>
  std::expected<Reader<Msg>, DdsError> make_reader(ReaderCallbacks<Msg> callbacks,
                                                   const EndpointOptions& options = {},
                                                   PartitionedSubscriber* on = nullptr) {
    auto topic = topic_for<Msg>();
    if (!topic) return std::unexpected(topic.error());
    const double delay_s = std::string(TopicTraits<Msg>::kName) == "state" ? options_.state_delay_s : 0.0;
    auto listener = std::make_unique<detail::CallbackListener<Msg>>(std::move(callbacks), incompatible_qos_, delay_s,
                                                                    owner_check(TopicTraits<Msg>::kName));
    auto r = create_reader(*topic, TopicTraits<Msg>::kName, options, listener.get(),
                           on != nullptr ? on->raw() : subscriber_);
    if (!r) return std::unexpected(r.error());
    std::lock_guard lock(mutex_);
    listeners_.push_back(std::move(listener));
    return Reader<Msg>(*r);
  }

  /// A publisher of its own, in the participant's partitions plus `extra` (PartitionedPublisher);
  /// with `only_extra`, in the `extra` ones alone (not empty: no publisher in the default partition).
  std::expected<PartitionedPublisher*, DdsError> make_publisher(const std::vector<std::string>& extra,
                                                                bool only_extra = false);
  /// A subscriber of its own, reading exactly `partitions` (PartitionedSubscriber).
  std::expected<PartitionedSubscriber*, DdsError> make_subscriber(const std::vector<std::string>& partitions);

  fdds::DomainParticipant* raw() const { return participant_; }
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

 private:
  explicit Participant(ParticipantOptions options) : options_(std::move(options)) {}

  class DiscoveryListener;
  /// With security, for the topics whose samples carry a vehicle id (state, velocity_command):
  /// the writer of a sample must own its id. Otherwise empty (no check).
  detail::OwnerCheck owner_check(const std::string& topic);

  template <class Msg>
  std::expected<fdds::Topic*, DdsError> topic_for() {
    return find_or_create_topic(TopicTraits<Msg>::kName,
                                [] { return new typename TopicTraits<Msg>::PubSubType(); });
  }
  std::expected<fdds::Topic*, DdsError> find_or_create_topic(
      const std::string& name, const std::function<fdds::TopicDataType*()>& make_type);
  std::expected<fdds::DataWriter*, DdsError> create_writer(fdds::Topic* topic,
                                                           const std::string& topic_name,
                                                           const EndpointOptions& options,
                                                           fdds::Publisher* publisher);
  std::expected<fdds::DataReader*, DdsError> create_reader(fdds::Topic* topic,
                                                           const std::string& topic_name,
                                                           const EndpointOptions& options,
                                                           fdds::DataReaderListener* listener,
                                                           fdds::Subscriber* subscriber);
  /// The partitions of every publisher: the swarm's, with security also the vehicle's.
  std::vector<std::string> base_publisher_partitions() const;

  ParticipantOptions options_;
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  std::mutex mutex_;
  std::map<std::string, fdds::Topic*> topics_;
  int filter_count_ = 0;
  std::atomic<int> incompatible_qos_{0};
  std::vector<std::unique_ptr<fdds::DataReaderListener>> listeners_;
  std::vector<std::unique_ptr<fdds::DataWriterListener>> writer_listeners_;
  std::vector<std::unique_ptr<PartitionedPublisher>> own_publishers_;
  std::vector<std::unique_ptr<PartitionedSubscriber>> own_subscribers_;
  WriterOwnership ownership_;
  std::unique_ptr<fdds::DomainParticipantListener> discovery_listener_;
};

/// Closes `participant` while the owner's pointer to it is still set, then deletes it: what every
/// node's destructor does (Participant::close says why).
inline void close_and_reset(std::unique_ptr<Participant>& participant) {
  if (participant) participant->close();
  participant.reset();
}

}  // namespace flock::dds
