#include "flock/common/dds/participant.hpp"

#include "flock/common/data_dir.hpp"
#include "flock/common/exit_code.hpp"

#include "flock/common/app/logging.hpp"
#include "flock/common/dds/names.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>
#include <fastdds/dds/topic/ContentFilteredTopic.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/test_UDPv4TransportDescriptor.h>
#include <fastdds/rtps/common/Token.h>
#include <fastrtps/config.h>

#include <charconv>
#include <cmath>
#include <algorithm>
#include <cstdlib>
#include <random>
#include <set>
#include <sstream>


namespace flock::dds {
namespace {

using eprosima::fastrtps::types::ReturnCode_t;

constexpr const char* kRecoveryRankProperty = "flock.recovery_rank";

std::expected<void, DdsError> load_profiles_once(const std::string& file) {
  static std::mutex mutex;
  static std::set<std::string> loaded;
  std::lock_guard lock(mutex);
  if (loaded.contains(file)) return {};
  if (fdds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(file) !=
      ReturnCode_t::RETCODE_OK) {
    return std::unexpected(DdsError{DdsErrc::kProfileFile,
                                    "cannot load Fast DDS XML profiles from '" + file + "'"});
  }
  loaded.insert(file);
  return {};
}

const char* policy_name(fdds::QosPolicyId_t id) {
  switch (id) {
    case fdds::DURABILITY_QOS_POLICY_ID: return "DURABILITY";
    case fdds::PRESENTATION_QOS_POLICY_ID: return "PRESENTATION";
    case fdds::DEADLINE_QOS_POLICY_ID: return "DEADLINE";
    case fdds::LATENCYBUDGET_QOS_POLICY_ID: return "LATENCY_BUDGET";
    case fdds::OWNERSHIP_QOS_POLICY_ID: return "OWNERSHIP";
    case fdds::LIVELINESS_QOS_POLICY_ID: return "LIVELINESS";
    case fdds::PARTITION_QOS_POLICY_ID: return "PARTITION";
    case fdds::RELIABILITY_QOS_POLICY_ID: return "RELIABILITY";
    case fdds::DESTINATIONORDER_QOS_POLICY_ID: return "DESTINATION_ORDER";
    case fdds::DATAREPRESENTATION_QOS_POLICY_ID: return "DATA_REPRESENTATION";
    case fdds::DISABLEPOSITIVEACKS_QOS_POLICY_ID: return "DISABLE_POSITIVE_ACKS";
    default: return "QoS policy";
  }
}

}  // namespace

static std::string guid_text(const eprosima::fastrtps::rtps::GUID_t& guid) {
  std::ostringstream out;
  out << guid;
  return out.str();
}

static GuidPrefix prefix_of(const eprosima::fastrtps::rtps::GuidPrefix_t& p) {
  GuidPrefix out{};
  std::copy(std::begin(p.value), std::end(p.value), out.begin());
  return out;
}

static double steady_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// --dds-stall-handshake-with: the participant of that name, once discovered, gets none of this
/// process's DDS-Security handshake messages (DATA from the participant stateless message writer,
/// ENTITYID_P2P_BUILTIN_PARTICIPANT_STATELESS_WRITER, that carry its GUID prefix).
struct Participant::StallHook {
  std::string peer_name;
  bool once = false;
  std::atomic<bool> active{true};
  std::mutex mutex;
  std::vector<GuidPrefix> blocked;

  void discovered(const std::string& name, const GuidPrefix& prefix) {
    if (name != peer_name) return;
    std::lock_guard lock(mutex);
    blocked.push_back(prefix);
  }
  /// `body`: a DATA submessage after its header (extraFlags, octetsToInlineQos, readerId, writerId, ...).
  bool drops(const std::uint8_t* body, std::uint32_t size) {
    static constexpr std::uint8_t kStatelessWriter[4] = {0x00, 0x02, 0x01, 0xC3};
    if (!active.load() || size < 20 || !std::equal(body + 8, body + 12, kStatelessWriter)) return false;
    const std::uint32_t scan = std::min<std::uint32_t>(size, 20 + 512);
    std::lock_guard lock(mutex);
    for (const auto& p : blocked)
      if (std::search(body + 20, body + scan, p.begin(), p.end()) != body + scan) return true;
    return false;
  }
};

/// Feeds the participant's peer health (who was discovered, who authenticated) and learns each
/// remote writer's partitions from discovery (its vehicle partitions, and whether it publishes in
/// the pose partitions). Access control has already checked those partitions against the writer's
/// signed permissions when its samples reach a reader (a writer it refuses is not matched).
class Participant::DiscoveryListener final : public fdds::DomainParticipantListener {
 public:
  explicit DiscoveryListener(Participant& owner) : owner_(owner) {}
  void on_participant_discovery(fdds::DomainParticipant*, eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    using Status = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERY_STATUS;
    const GuidPrefix prefix = prefix_of(info.info.m_guid.guidPrefix);
    std::lock_guard lock(owner_.health_mutex_);
    if (info.status == Status::DISCOVERED_PARTICIPANT || info.status == Status::CHANGED_QOS_PARTICIPANT) {
      PeerIdentity peer;
      peer.prefix = prefix;
      peer.guid = guid_text(info.info.m_guid);
      peer.name = info.info.m_participantName.to_string();
      std::ostringstream locators;
      for (const auto& l : info.info.metatraffic_locators.unicast) locators << (locators.tellp() > 0 ? " " : "") << l;
      peer.locators = locators.str();
      for (const auto& property : info.info.m_properties) {
        if (property.first() == kRecoveryRankProperty) {
          int rank = 0;
          const std::string text = property.second();
          if (std::from_chars(text.data(), text.data() + text.size(), rank).ec == std::errc()) peer.rank = rank;
        }
      }
#if HAVE_SECURITY
      if (const std::string* sn = eprosima::fastrtps::rtps::DataHolderHelper::find_property_value(
              info.info.identity_token_, "dds.cert.sn"))
        peer.subject = *sn;
#endif
      if (owner_.stall_) owner_.stall_->discovered(peer.name, prefix);
      owner_.health_.discovered(peer, steady_s());
    } else {  // REMOVED_PARTICIPANT, DROPPED_PARTICIPANT (lease expired), IGNORED_PARTICIPANT
      owner_.health_.removed(prefix);
    }
  }
  void on_publisher_discovery(fdds::DomainParticipant*, eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    using Status = eprosima::fastrtps::rtps::WriterDiscoveryInfo::DISCOVERY_STATUS;
    const fdds::InstanceHandle_t handle(info.info.guid());
    if (info.status == Status::REMOVED_WRITER) {
      owner_.ownership_.remove(handle);
    } else {  // DISCOVERED_WRITER, and CHANGED_QOS_WRITER: e.g. a state writer moving to another cell
      owner_.ownership_.set(handle, info.info.m_qos.m_partition.getNames());
    }
  }
  void onParticipantAuthentication(fdds::DomainParticipant*,
                                   eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override {
    using Status = eprosima::fastrtps::rtps::ParticipantAuthenticationInfo::AUTHENTICATION_STATUS;
    const GuidPrefix prefix = prefix_of(info.guid.guidPrefix);
    std::lock_guard lock(owner_.health_mutex_);
    if (info.status == Status::UNAUTHORIZED_PARTICIPANT) {
      owner_.health_.refused(prefix, steady_s());
      app::make_logger("dds")->warn("security: refused participant {} (its certificate or permissions did not verify "
                                    "against this enclave's CAs)", guid_text(info.guid));
    } else {
      owner_.health_.authorised(prefix, steady_s());
      app::make_logger("dds")->debug("security: participant {} authenticated", guid_text(info.guid));
    }
  }

 private:
  Participant& owner_;
};

void detail::report_incompatible_qos(const std::string& topic, const char* side,
                                     const fdds::IncompatibleQosStatus& status, std::atomic<int>& counter) {
  counter += static_cast<int>(status.total_count_change);
  app::make_logger("dds")->error(
      "incompatible QoS on topic '{}': this {} refused a remote endpoint on policy {} (id {}, {} so far); "
      "every node of a swarm must use the same preset and DDS profiles",
      topic, side, policy_name(status.last_policy_id), static_cast<unsigned>(status.last_policy_id),
      status.total_count);
}

int exit_code(DdsErrc code) {
  switch (code) {
    case DdsErrc::kBadOption:
    case DdsErrc::kSecurity:
    case DdsErrc::kProfileFile:
    case DdsErrc::kProfile: return to_int(ExitCode::kBadInput);
    case DdsErrc::kDuplicateId: return to_int(ExitCode::kDuplicateId);
    default: return to_int(ExitCode::kFailure);
  }
}

std::string default_profiles_file() { return common::data_path("dds/flock_profiles.xml", "FLOCK_DDS_PROFILES"); }

std::expected<std::unique_ptr<Participant>, DdsError> Participant::create(
    const ParticipantOptions& options) {
  auto log = app::make_logger("dds");
  const std::string file = options.profiles_file.empty() ? default_profiles_file()
                                                          : options.profiles_file;
  if (auto loaded = load_profiles_once(file); !loaded) return std::unexpected(loaded.error());

  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos pqos;
  if (factory->get_participant_qos_from_profile(options.profile, pqos) != ReturnCode_t::RETCODE_OK) {
    return std::unexpected(DdsError{DdsErrc::kProfile, "no participant profile '" + options.profile +
                                                           "' in '" + file + "'"});
  }
  pqos.name(options.node_name);
  if (auto named = check_swarm_name(options.naming()); !named) {
    return std::unexpected(DdsError{DdsErrc::kProfile, named.error()});
  }
  if (options.drop_data_percent < 0 || options.drop_data_percent > 100) {
    return std::unexpected(DdsError{DdsErrc::kProfile, "drop_data_percent " + std::to_string(options.drop_data_percent) +
                                                           " must be in 0..100"});
  }
  std::shared_ptr<StallHook> stall;
  if (!options.stall_handshake_with.empty()) {
    stall = std::make_shared<StallHook>();
    stall->peer_name = options.stall_handshake_with;
    stall->once = options.stall_handshake_once;
  }
  if (options.drop_data_percent > 0 || stall) {
    namespace rtps = eprosima::fastdds::rtps;
    auto& transports = pqos.transport().user_transports;
    auto udp = transports.size() == 1 ? std::dynamic_pointer_cast<rtps::UDPv4TransportDescriptor>(transports[0])
                                      : nullptr;
    if (udp == nullptr || pqos.transport().use_builtin_transports) {
      return std::unexpected(DdsError{DdsErrc::kProfile, "dropping data messages needs a UDP-only profile (one UDPv4 "
                                                         "transport, no SHM); '" + options.profile + "' is not"});
    }
    auto lossy = std::make_shared<rtps::test_UDPv4TransportDescriptor>();
    lossy->interfaceWhiteList = udp->interfaceWhiteList;
    lossy->maxInitialPeersRange = udp->maxInitialPeersRange;
    lossy->sendBufferSize = udp->sendBufferSize;
    lossy->receiveBufferSize = udp->receiveBufferSize;
    // dropDataMessagesPercentage itself is a counter (exactly every k-th DATA message), which aliases
    // with periodic traffic and starves fixed streams; a Bernoulli draw per DATA message is loss.
    auto rng = std::make_shared<std::mt19937>(std::random_device{}());
    auto rng_mutex = std::make_shared<std::mutex>();
    lossy->drop_data_messages_filter_ = [rng, rng_mutex, p = options.drop_data_percent / 100.0,
                                         stall](eprosima::fastrtps::rtps::CDRMessage_t& msg) {
      if (stall && stall->drops(msg.buffer + msg.pos, msg.length - msg.pos)) return true;
      if (p <= 0.0) return false;
      std::lock_guard lock(*rng_mutex);
      return std::bernoulli_distribution(p)(*rng);
    };
    transports = {lossy};
    if (options.drop_data_percent > 0)
      log->warn("fault injection: dropping {} % of the DDS data messages this participant sends",
                options.drop_data_percent);
    if (stall)
      log->warn("fault injection: dropping every DDS-Security handshake message to '{}'{}", stall->peer_name,
                stall->once ? " from this process's first participant" : "");
  }
  if (options.state_delay_s > 0)
    log->warn("fault injection: every 'state' sample is delivered {:.3f} s late", options.state_delay_s);

  std::unique_ptr<Participant> self(new Participant(options));
  self->stall_ = std::move(stall);
  if (!options.security_enclave.empty()) {
    if (options.ros2_names) {
      return std::unexpected(DdsError{DdsErrc::kSecurity,
                                      "--security with --ros2-names is not supported: the vehicle ids are bound to "
                                      "identities through partitions, which ROS 2 names do not use (docs/security.md)"});
    }
    auto enclave = check_enclave(options.security_enclave);
    if (!enclave) return std::unexpected(enclave.error());
    if (options.vehicle_id != 0 && enclave->vehicle_id != options.vehicle_id) {
      const std::string whose = enclave->vehicle_id == 0 ? "no vehicle's"
                                                         : "vehicle " + std::to_string(enclave->vehicle_id) + "'s";
      return std::unexpected(DdsError{DdsErrc::kSecurity, "this process flies vehicle " + std::to_string(options.vehicle_id) +
                                                              " but the enclave '" + options.security_enclave + "' is " +
                                                              whose + " (cert.pem subject " + enclave->subject + ")"});
    }
    // An enclave of a vehicle writes in its partition even from a tool (flock-ctl inject).
    self->options_.vehicle_id = enclave->vehicle_id;
    add_security_properties(pqos, options.security_enclave);
    if (enclave->valid_for_s < 7 * 86400.0)
      log->warn("security: the certificate of '{}' expires in {:.1f} days", options.security_enclave,
                enclave->valid_for_s / 86400.0);
    log->info("security: enclave '{}' ({})", options.security_enclave, enclave->subject);
  }
  // Every participant learns the remote writers' partitions: the owner check (security) and
  // whether a vehicle's pose source publishes in the vehicles' pose partitions
  // (writer_in_pose_partitions).
  if (!options.ros2_names) self->ownership_.set_spatial_prefixes({pose_partition_prefix(options.naming())});
  self->discovery_listener_ = std::make_unique<DiscoveryListener>(*self);
  // Announced in discovery: which side of a stalled handshake re-creates first (peer_health.hpp).
  pqos.properties().properties().emplace_back(kRecoveryRankProperty,
                                              std::to_string(static_cast<int>(options.recovery_rank)), true);
  self->qos_ = pqos;
  if (!(options.handshake_stall_s > 0.0 && std::isfinite(options.handshake_stall_s))) {
    return std::unexpected(DdsError{DdsErrc::kBadOption, "handshake stall time " +
                                                             std::to_string(options.handshake_stall_s) +
                                                             " s must be a positive number of seconds"});
  }
  self->health_ = PeerHealth(PeerHealthOptions{.secure = self->secure(), .stall_after_s = options.handshake_stall_s});
  if (auto made = self->create_domain_participant(); !made) return std::unexpected(made.error());
  if (auto made = self->create_pub_sub(); !made) return std::unexpected(made.error());
  log->debug("participant '{}' on domain {} (profile '{}', swarm '{}', {} names)", options.node_name,
             options.domain_id, options.profile, options.swarm, options.ros2_names ? "ROS 2" : "plain");
  if (self->secure()) self->health_thread_ = std::thread([p = self.get()] { p->watch_peers(); });
  return self;
}

std::expected<void, DdsError> Participant::create_domain_participant() {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  participant_ = factory->create_participant(options_.domain_id, qos_, discovery_listener_.get(), fdds::StatusMask::none());
  if (participant_ == nullptr) {
    return std::unexpected(DdsError{
        secure() ? DdsErrc::kSecurity : DdsErrc::kParticipant,
        "cannot create a participant on domain " + std::to_string(options_.domain_id) + " with profile '" +
            options_.profile + "'" +
            (secure() ? "; Fast DDS's security plugins refused the enclave '" + options_.security_enclave + "'"
                      : std::string())});
  }
  const GuidPrefix prefix = prefix_of(participant_->guid().guidPrefix);
  {
    std::lock_guard lock(own_prefix_mutex_);
    own_prefix_ = prefix;
  }
  std::lock_guard lock(health_mutex_);
  health_.set_self(prefix, static_cast<int>(options_.recovery_rank));
  return {};
}

std::expected<void, DdsError> Participant::create_pub_sub() {
  // Plain names: the swarm is the partition. ROS 2 names: no partition (ROS 2 uses none); the
  // swarm is the topics' namespace instead.
  const std::string partition = dds_partition(options_.naming());
  fdds::PublisherQos pub_qos = fdds::PUBLISHER_QOS_DEFAULT;
  for (const auto& p : base_publisher_partitions()) pub_qos.partition().push_back(p.c_str());
  publisher_ = participant_->create_publisher(pub_qos);
  if (publisher_ == nullptr) {
    return std::unexpected(DdsError{DdsErrc::kPublisher, "cannot create the publisher for swarm '" +
                                                             options_.swarm + "'"});
  }
  fdds::SubscriberQos sub_qos = fdds::SUBSCRIBER_QOS_DEFAULT;
  if (!partition.empty()) sub_qos.partition().push_back(partition.c_str());
  subscriber_ = participant_->create_subscriber(sub_qos);
  if (subscriber_ == nullptr) {
    return std::unexpected(DdsError{DdsErrc::kSubscriber, "cannot create the subscriber for swarm '" +
                                                              options_.swarm + "'"});
  }
  return {};
}

std::vector<std::string> Participant::base_publisher_partitions() const {
  std::vector<std::string> out;
  const std::string partition = dds_partition(options_.naming());
  if (!partition.empty()) out.push_back(partition);
  // With security, a vehicle's writers also publish in its partition, which only its permissions grant.
  if (secure() && options_.vehicle_id != 0) out.push_back(vehicle_partition(options_.vehicle_id));
  return out;
}

namespace {
fdds::PartitionQosPolicy partition_policy(const std::vector<std::string>& a, const std::vector<std::string>& b = {}) {
  fdds::PartitionQosPolicy policy;
  for (const auto& p : a) policy.push_back(p.c_str());
  for (const auto& p : b) policy.push_back(p.c_str());
  return policy;
}
std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}
}  // namespace

std::expected<void, DdsError> PartitionedPublisher::set_partitions(const std::vector<std::string>& extra) {
  if (extra == extra_) return {};
  std::shared_lock lock(*guard_);
  if (publisher_ != nullptr) {
    fdds::PublisherQos qos = publisher_->get_qos();
    qos.partition() = partition_policy(base_, extra);
    if (publisher_->set_qos(qos) != ReturnCode_t::RETCODE_OK)
      return std::unexpected(DdsError{DdsErrc::kPublisher, "cannot move a publisher to partitions " + joined(extra)});
  }  // else: being re-created, with extra_ below
  extra_ = extra;
  return {};
}

std::expected<void, DdsError> PartitionedSubscriber::set_partitions(const std::vector<std::string>& partitions) {
  if (partitions == partitions_) return {};
  std::shared_lock lock(*guard_);
  if (subscriber_ != nullptr) {
    fdds::SubscriberQos qos = subscriber_->get_qos();
    qos.partition() = partition_policy(partitions);
    if (subscriber_->set_qos(qos) != ReturnCode_t::RETCODE_OK)
      return std::unexpected(DdsError{DdsErrc::kSubscriber, "cannot move a subscriber to partitions " + joined(partitions)});
  }
  partitions_ = partitions;
  return {};
}

std::expected<PartitionedPublisher*, DdsError> Participant::make_publisher(const std::vector<std::string>& extra,
                                                                         bool only_extra) {
  if (options_.ros2_names && !extra.empty())
    return std::unexpected(DdsError{DdsErrc::kBadOption, "ROS 2 names use no partitions: cannot publish in " + joined(extra)});
  if (only_extra && extra.empty())
    return std::unexpected(DdsError{DdsErrc::kBadOption, "a publisher of its own partitions alone needs at least one"});
  const auto base = only_extra ? std::vector<std::string>{} : base_publisher_partitions();
  std::shared_lock guard(guard_);
  fdds::PublisherQos qos = fdds::PUBLISHER_QOS_DEFAULT;
  qos.partition() = partition_policy(base, extra);
  fdds::Publisher* raw = participant_->create_publisher(qos);
  if (raw == nullptr)
    return std::unexpected(DdsError{DdsErrc::kPublisher, "cannot create a publisher in partitions " + joined(extra)});
  std::unique_ptr<PartitionedPublisher> p(new PartitionedPublisher(raw, base, &guard_));
  p->extra_ = extra;
  std::lock_guard lock(records_mutex_);
  own_publishers_.push_back(std::move(p));
  return own_publishers_.back().get();
}

std::expected<PartitionedSubscriber*, DdsError> Participant::make_subscriber(const std::vector<std::string>& partitions) {
  if (options_.ros2_names)
    return std::unexpected(DdsError{DdsErrc::kBadOption, "ROS 2 names use no partitions: cannot subscribe to " + joined(partitions)});
  std::shared_lock guard(guard_);
  fdds::SubscriberQos qos = fdds::SUBSCRIBER_QOS_DEFAULT;
  qos.partition() = partition_policy(partitions);
  fdds::Subscriber* raw = participant_->create_subscriber(qos);
  if (raw == nullptr)
    return std::unexpected(DdsError{DdsErrc::kSubscriber, "cannot create a subscriber of partitions " + joined(partitions)});
  std::unique_ptr<PartitionedSubscriber> s(new PartitionedSubscriber(raw, &guard_));
  s->partitions_ = partitions;
  std::lock_guard lock(records_mutex_);
  own_subscribers_.push_back(std::move(s));
  return own_subscribers_.back().get();
}

std::optional<bool> Participant::writer_in_pose_partitions(const fdds::InstanceHandle_t& writer) const {
  return ownership_.in_spatial(writer);
}

detail::OwnerCheck Participant::owner_check(const std::string& topic) {
  if (!secure() || (topic != "state" && topic != "velocity_command")) return {};
  return [this](const fdds::SampleInfo& info, std::uint32_t id) {
    // This process's own writers are trusted: the local access control checked their partitions.
    const GuidPrefix writer = prefix_of(eprosima::fastrtps::rtps::iHandle2GUID(info.publication_handle).guidPrefix);
    {
      std::lock_guard lock(own_prefix_mutex_);
      if (writer == own_prefix_) return true;
    }
    return ownership_.owns(info.publication_handle, id);
  };
}

Participant::Participant(ParticipantOptions options) : options_(std::move(options)) {}

Participant::~Participant() { close(); }

void Participant::close() {
  {
    std::lock_guard lock(health_mutex_);
    health_stop_ = true;
  }
  health_wake_.notify_all();
  if (health_thread_.joinable() && health_thread_.get_id() != std::this_thread::get_id()) health_thread_.join();
  std::unique_lock guard(guard_);
  delete_domain_participant();
}

void Participant::delete_domain_participant() {
  if (participant_ == nullptr) return;
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  participant_ = nullptr;
  publisher_ = nullptr;
  subscriber_ = nullptr;
  for (auto& [name, t] : topics_) t.topic = nullptr;
  for (auto& w : writers_) w.slot->writer = nullptr;
  for (auto& r : readers_) r.slot->reader = nullptr;
  for (auto& p : own_publishers_) p->publisher_ = nullptr;
  for (auto& sub : own_subscribers_) sub->subscriber_ = nullptr;
}

std::expected<void, DdsError> Participant::recreate(const std::string& reason) {
  auto log = app::make_logger("dds");
  std::unique_lock guard(guard_);
  log->warn("re-creating this process's DDS participant: {}; its DDS view is gone until discovery and "
            "authentication are done again", reason);
  const double t0_s = steady_s();
  delete_domain_participant();
  if (stall_ && stall_->once) stall_->active = false;
  {
    std::lock_guard lock(health_mutex_);
    health_.recovered(steady_s());
    recoveries_ = health_.recoveries();
  }
  auto fail = [&](const DdsError& e) {
    log->error("re-creating the DDS participant failed: {}; this process has no DDS view", e.message);
    delete_domain_participant();
    return std::unexpected(e);
  };
  if (auto made = create_domain_participant(); !made) return fail(made.error());
  if (auto made = create_pub_sub(); !made) return fail(made.error());
  for (auto& p : own_publishers_) {
    fdds::PublisherQos qos = fdds::PUBLISHER_QOS_DEFAULT;
    qos.partition() = partition_policy(p->base_, p->extra_);
    p->publisher_ = participant_->create_publisher(qos);
    if (p->publisher_ == nullptr)
      return fail(DdsError{DdsErrc::kPublisher, "cannot re-create a publisher in partitions " + joined(p->extra_)});
  }
  for (auto& sub : own_subscribers_) {
    fdds::SubscriberQos qos = fdds::SUBSCRIBER_QOS_DEFAULT;
    qos.partition() = partition_policy(sub->partitions_);
    sub->subscriber_ = participant_->create_subscriber(qos);
    if (sub->subscriber_ == nullptr)
      return fail(DdsError{DdsErrc::kSubscriber, "cannot re-create a subscriber of " + joined(sub->partitions_)});
  }
  for (auto& w : writers_)
    if (auto made = instantiate(w); !made) return fail(made.error());
  for (auto& r : readers_)
    if (auto made = instantiate(r); !made) return fail(made.error());
  log->info("DDS participant re-created in {:.0f} ms ({} writers, {} readers); recovery {} of this process",
            1e3 * (steady_s() - t0_s), writers_.size(), readers_.size(), recoveries());
  return {};
}

std::vector<PeerView> Participant::peers() const {
  std::lock_guard lock(health_mutex_);
  return health_.peers(steady_s());
}

std::uint64_t Participant::writes_refused() const {
  std::uint64_t n = 0;
  std::lock_guard lock(records_mutex_);
  for (const auto& w : writers_) n += w.slot->refused.load();
  return n;
}

void report_peers(const Participant& participant, app::StatusFile& status) {
  common::Json list = common::Json::array();
  int counts[4] = {0, 0, 0, 0};
  for (const auto& p : participant.peers()) {
    ++counts[static_cast<int>(p.state)];
    list.push_back({{"guid", p.id.guid},
                    {"name", p.id.name},
                    {"subject", p.id.subject},
                    {"state", to_string(p.state)},
                    {"for_s", common::json_number(p.since_s, 1)}});
  }
  status.set_json("dds_peers", std::move(list));
  status.set("dds_peers_discovered", counts[static_cast<int>(PeerState::kDiscovered)]);
  status.set("dds_peers_pending", counts[static_cast<int>(PeerState::kPending)]);
  status.set("dds_peers_authorised", counts[static_cast<int>(PeerState::kAuthorised)]);
  status.set("dds_peers_refused", counts[static_cast<int>(PeerState::kRefused)]);
  status.set("dds_recoveries", participant.recoveries());
  status.set("dds_writes_refused", static_cast<double>(participant.writes_refused()));
}

void Participant::watch_peers() {
  auto log = app::make_logger("dds");
  std::unique_lock lock(health_mutex_);
  while (!health_stop_) {
    health_wake_.wait_for(lock, std::chrono::seconds(1));
    if (health_stop_) break;
    auto tick = health_.tick(steady_s());
    for (const auto& p : tick.newly_stalled) {
      log->warn("security: participant {} ('{}', {}, at {}) is still not authenticated {:.0f} s after its discovery",
                p.id.guid, p.id.name, p.id.subject.empty() ? "certificate subject not announced" : p.id.subject,
                p.id.locators.empty() ? "no locator" : p.id.locators, p.since_s);
    }
    if (!tick.recover) continue;
    lock.unlock();
    (void)recreate(*tick.recover);  // logs its own failure; the next tick tries again after the backoff
    lock.lock();
  }
}

std::expected<fdds::Topic*, DdsError> Participant::topic_locked(const std::string& name) {
  auto it = topics_.find(name);
  if (it == topics_.end()) return std::unexpected(DdsError{DdsErrc::kTopic, "no topic record '" + name + "'"});
  if (it->second.topic != nullptr) return it->second.topic;
  fdds::TypeSupport type(it->second.make_type());
  const std::string type_name = dds_type_name(type.get_type_name(), options_.naming());
  type->setName(type_name.c_str());
  // No type information in discovery (PID 0x75 TYPE_INFORMATION, 0x72 TYPE_OBJECT): Fast DDS 2.9
  // encodes it in a way Cyclone DDS rejects, which hides every endpoint from it. Matching is by
  // type name, as in DDS before XTypes.
  type->auto_fill_type_information(false);
  type->auto_fill_type_object(false);
  // ROS 2 names: keyless, as the types ROS 2 builds from .msg files are. Fast DDS matches a keyed
  // endpoint only with a keyed one (topic kind), so keyed writers would be invisible to ROS 2.
  // What the keys gave becomes per topic instead of per vehicle (docs/interop.md).
  if (options_.ros2_names) type->m_isGetKeyDefined = false;
  if (participant_->find_type(type_name).empty()) {
    if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
      return std::unexpected(DdsError{DdsErrc::kType, "cannot register type '" + type_name + "'"});
    }
  }
  const std::string topic_name = dds_topic_name(name, options_.naming());
  fdds::Topic* topic = participant_->create_topic(topic_name, type_name, fdds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) {
    return std::unexpected(DdsError{DdsErrc::kTopic, "cannot create topic '" + topic_name + "'"});
  }
  it->second.topic = topic;
  return topic;
}

std::expected<void, DdsError> Participant::instantiate(WriterRecord& w) {
  auto topic = topic_locked(w.topic);
  if (!topic) return std::unexpected(topic.error());
  fdds::Publisher* publisher = w.on != nullptr ? w.on->publisher_ : publisher_;
  fdds::DataWriter* writer =
      publisher->create_datawriter(*topic, w.qos, w.listener.get(), fdds::StatusMask::offered_incompatible_qos());
  if (writer == nullptr) {
    return std::unexpected(DdsError{DdsErrc::kWriter, "cannot create a writer on '" + w.topic + "'"});
  }
  w.slot->writer = writer;
  std::lock_guard lock(w.slot->handle_mutex);
  w.slot->handle = writer->get_instance_handle();
  return {};
}

std::expected<void, DdsError> Participant::instantiate(ReaderRecord& r) {
  auto topic = topic_locked(r.topic);
  if (!topic) return std::unexpected(topic.error());
  fdds::TopicDescription* description = *topic;
  if (r.content_filter) {
    const std::string name = r.topic + "_filtered_" + std::to_string(filter_count_++);
    fdds::ContentFilteredTopic* filtered = participant_->create_contentfilteredtopic(name, *topic, *r.content_filter, {});
    if (filtered != nullptr) {
      description = filtered;
    } else {
      app::make_logger("dds")->warn("content filter '{}' refused on '{}': reading the whole topic", *r.content_filter,
                                    r.topic);
      r.content_filter.reset();
    }
  }
  fdds::Subscriber* subscriber = r.on != nullptr ? r.on->subscriber_ : subscriber_;
  fdds::DataReader* reader = subscriber->create_datareader(description, r.qos, r.listener.get(), fdds::StatusMask::all());
  if (reader == nullptr) {
    return std::unexpected(DdsError{DdsErrc::kReader, "cannot create a reader on '" + r.topic + "'"});
  }
  r.slot->reader = reader;
  return {};
}

std::expected<detail::WriterSlot*, DdsError> Participant::add_writer(const std::string& topic,
                                                                     std::function<fdds::TopicDataType*()> make_type,
                                                                     const EndpointOptions& options,
                                                                     PartitionedPublisher* on) {
  std::shared_lock guard(guard_);
  std::lock_guard lock(records_mutex_);
  topics_.try_emplace(topic, TopicRecord{std::move(make_type), nullptr});
  fdds::Publisher* publisher = on != nullptr ? on->publisher_ : publisher_;
  WriterRecord w;
  w.topic = topic;
  w.on = on;
  w.qos = publisher->get_default_datawriter_qos();
  const std::string profile = topic + "_writer";
  if (publisher->get_datawriter_qos_from_profile(profile, w.qos) != ReturnCode_t::RETCODE_OK) {
    return std::unexpected(DdsError{DdsErrc::kProfile, "no data_writer profile '" + profile + "'"});
  }
  if (options.deadline_s) w.qos.deadline().period = eprosima::fastrtps::Duration_t(*options.deadline_s);
  w.listener = std::make_unique<detail::WriterListener>(topic, incompatible_qos_);
  w.slot = std::make_unique<detail::WriterSlot>();
  w.slot->guard = &guard_;
  if (auto made = instantiate(w); !made) return std::unexpected(made.error());
  writers_.push_back(std::move(w));
  return writers_.back().slot.get();
}

std::expected<detail::ReaderSlot*, DdsError> Participant::add_reader(const std::string& topic,
                                                                     std::function<fdds::TopicDataType*()> make_type,
                                                                     const EndpointOptions& options,
                                                                     std::unique_ptr<fdds::DataReaderListener> listener,
                                                                     PartitionedSubscriber* on) {
  std::shared_lock guard(guard_);
  std::lock_guard lock(records_mutex_);
  topics_.try_emplace(topic, TopicRecord{std::move(make_type), nullptr});
  fdds::Subscriber* subscriber = on != nullptr ? on->subscriber_ : subscriber_;
  ReaderRecord r;
  r.topic = topic;
  r.on = on;
  r.content_filter = options.content_filter;
  r.qos = subscriber->get_default_datareader_qos();
  const std::string profile = topic + "_reader";
  if (subscriber->get_datareader_qos_from_profile(profile, r.qos) != ReturnCode_t::RETCODE_OK) {
    return std::unexpected(DdsError{DdsErrc::kProfile, "no data_reader profile '" + profile + "'"});
  }
  if (options.deadline_s) r.qos.deadline().period = eprosima::fastrtps::Duration_t(*options.deadline_s);
  if (options.volatile_durability) r.qos.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  r.listener = std::move(listener);
  r.slot = std::make_unique<detail::ReaderSlot>();
  if (auto made = instantiate(r); !made) return std::unexpected(made.error());
  readers_.push_back(std::move(r));
  return readers_.back().slot.get();
}

}  // namespace flock::dds
