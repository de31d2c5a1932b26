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

#include <cstdlib>
#include <random>
#include <set>
#include <sstream>


namespace flock::dds {
namespace {

using eprosima::fastrtps::types::ReturnCode_t;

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

/// Learns each remote writer's partitions from discovery (its vehicle partitions, and whether it
/// publishes in the spatial cells), and logs the participants that authentication refused. Access control has already checked those partitions against the
/// writer's signed permissions when its samples reach a reader (a writer it refuses is not matched).
static std::string guid_text(const eprosima::fastrtps::rtps::GUID_t& guid) {
  std::ostringstream out;
  out << guid;
  return out.str();
}

class Participant::DiscoveryListener final : public fdds::DomainParticipantListener {
 public:
  explicit DiscoveryListener(WriterOwnership& ownership) : ownership_(ownership) {}
  void on_publisher_discovery(fdds::DomainParticipant*, eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    using Status = eprosima::fastrtps::rtps::WriterDiscoveryInfo::DISCOVERY_STATUS;
    const fdds::InstanceHandle_t handle(info.info.guid());
    if (info.status == Status::REMOVED_WRITER) {
      ownership_.remove(handle);
    } else {  // DISCOVERED_WRITER, and CHANGED_QOS_WRITER: e.g. a state writer moving to another cell
      ownership_.set(handle, info.info.m_qos.m_partition.getNames());
    }
  }
  void onParticipantAuthentication(fdds::DomainParticipant*,
                                   eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override {
    using Status = eprosima::fastrtps::rtps::ParticipantAuthenticationInfo::AUTHENTICATION_STATUS;
    if (info.status == Status::UNAUTHORIZED_PARTICIPANT) {
      app::make_logger("dds")->warn("security: refused participant {} (its certificate or permissions did not verify "
                               "against this enclave's CAs)", guid_text(info.guid));
    } else {
      app::make_logger("dds")->debug("security: participant {} authenticated", guid_text(info.guid));
    }
  }

 private:
  WriterOwnership& ownership_;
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
  if (options.drop_data_percent > 0) {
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
    lossy->drop_data_messages_filter_ = [rng, rng_mutex, p = options.drop_data_percent / 100.0](auto&) {
      std::lock_guard lock(*rng_mutex);
      return std::bernoulli_distribution(p)(*rng);
    };
    transports = {lossy};
    log->warn("fault injection: dropping {} % of the DDS data messages this participant sends",
              options.drop_data_percent);
  }
  if (options.state_delay_s > 0)
    log->warn("fault injection: every 'state' sample is delivered {:.3f} s late", options.state_delay_s);

  std::unique_ptr<Participant> self(new Participant(options));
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
  self->discovery_listener_ = std::make_unique<DiscoveryListener>(self->ownership_);
  self->participant_ = factory->create_participant(options.domain_id, pqos, self->discovery_listener_.get(),
                                                   fdds::StatusMask::none());
  if (self->participant_ == nullptr) {
    return std::unexpected(DdsError{
        self->secure() ? DdsErrc::kSecurity : DdsErrc::kParticipant,
        "cannot create a participant on domain " + std::to_string(options.domain_id) + " with profile '" +
            options.profile + "'" +
            (self->secure() ? "; Fast DDS's security plugins refused the enclave '" + options.security_enclave + "'"
                            : std::string())});
  }
  // Plain names: the swarm is the partition. ROS 2 names: no partition (ROS 2 uses none); the
  // swarm is the topics' namespace instead.
  const std::string partition = dds_partition(options.naming());
  fdds::PublisherQos pub_qos = fdds::PUBLISHER_QOS_DEFAULT;
  for (const auto& p : self->base_publisher_partitions()) pub_qos.partition().push_back(p.c_str());
  self->publisher_ = self->participant_->create_publisher(pub_qos);
  if (self->publisher_ == nullptr) {
    return std::unexpected(DdsError{DdsErrc::kPublisher, "cannot create the publisher for swarm '" +
                                                             options.swarm + "'"});
  }
  fdds::SubscriberQos sub_qos = fdds::SUBSCRIBER_QOS_DEFAULT;
  if (!partition.empty()) sub_qos.partition().push_back(partition.c_str());
  self->subscriber_ = self->participant_->create_subscriber(sub_qos);
  if (self->subscriber_ == nullptr) {
    return std::unexpected(DdsError{DdsErrc::kSubscriber, "cannot create the subscriber for swarm '" +
                                                              options.swarm + "'"});
  }
  log->debug("participant '{}' on domain {} (profile '{}', swarm '{}', {} names)", options.node_name,
             options.domain_id, options.profile, options.swarm, options.ros2_names ? "ROS 2" : "plain");
  return self;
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
  fdds::PublisherQos qos = publisher_->get_qos();
  qos.partition() = partition_policy(base_, extra);
  if (publisher_->set_qos(qos) != ReturnCode_t::RETCODE_OK)
    return std::unexpected(DdsError{DdsErrc::kPublisher, "cannot move a publisher to partitions " + joined(extra)});
  extra_ = extra;
  return {};
}

std::expected<void, DdsError> PartitionedSubscriber::set_partitions(const std::vector<std::string>& partitions) {
  if (partitions == partitions_) return {};
  fdds::SubscriberQos qos = subscriber_->get_qos();
  qos.partition() = partition_policy(partitions);
  if (subscriber_->set_qos(qos) != ReturnCode_t::RETCODE_OK)
    return std::unexpected(DdsError{DdsErrc::kSubscriber, "cannot move a subscriber to partitions " + joined(partitions)});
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
  fdds::PublisherQos qos = fdds::PUBLISHER_QOS_DEFAULT;
  qos.partition() = partition_policy(base, extra);
  fdds::Publisher* raw = participant_->create_publisher(qos);
  if (raw == nullptr)
    return std::unexpected(DdsError{DdsErrc::kPublisher, "cannot create a publisher in partitions " + joined(extra)});
  std::unique_ptr<PartitionedPublisher> p(new PartitionedPublisher(raw, base));
  p->extra_ = extra;
  std::lock_guard lock(mutex_);
  own_publishers_.push_back(std::move(p));
  return own_publishers_.back().get();
}

std::expected<PartitionedSubscriber*, DdsError> Participant::make_subscriber(const std::vector<std::string>& partitions) {
  if (options_.ros2_names)
    return std::unexpected(DdsError{DdsErrc::kBadOption, "ROS 2 names use no partitions: cannot subscribe to " + joined(partitions)});
  fdds::SubscriberQos qos = fdds::SUBSCRIBER_QOS_DEFAULT;
  qos.partition() = partition_policy(partitions);
  fdds::Subscriber* raw = participant_->create_subscriber(qos);
  if (raw == nullptr)
    return std::unexpected(DdsError{DdsErrc::kSubscriber, "cannot create a subscriber of partitions " + joined(partitions)});
  std::unique_ptr<PartitionedSubscriber> s(new PartitionedSubscriber(raw));
  s->partitions_ = partitions;
  std::lock_guard lock(mutex_);
  own_subscribers_.push_back(std::move(s));
  return own_subscribers_.back().get();
}

std::optional<bool> Participant::writer_in_pose_partitions(const fdds::InstanceHandle_t& writer) const {
  return ownership_.in_spatial(writer);
}

detail::OwnerCheck Participant::owner_check(const std::string& topic) {
  if (!secure() || (topic != "state" && topic != "velocity_command")) return {};
  const auto own_prefix = participant_->guid().guidPrefix;
  return [this, own_prefix](const fdds::SampleInfo& info, std::uint32_t id) {
    // This process's own writers are trusted: the local access control checked their partitions.
    if (eprosima::fastrtps::rtps::iHandle2GUID(info.publication_handle).guidPrefix == own_prefix)
      return true;
    return ownership_.owns(info.publication_handle, id);
  };
}

Participant::~Participant() { close(); }

void Participant::close() {
  if (participant_ == nullptr) return;
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  participant_ = nullptr;
}

std::expected<fdds::Topic*, DdsError> Participant::find_or_create_topic(
    const std::string& name, const std::function<fdds::TopicDataType*()>& make_type) {
  std::lock_guard lock(mutex_);
  if (auto it = topics_.find(name); it != topics_.end()) return it->second;
  fdds::TypeSupport type(make_type());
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
  topics_[name] = topic;
  return topic;
}

std::expected<fdds::DataWriter*, DdsError> Participant::create_writer(
    fdds::Topic* topic, const std::string& topic_name, const EndpointOptions& options, fdds::Publisher* publisher) {
  fdds::DataWriterQos qos = publisher->get_default_datawriter_qos();
  const std::string profile = topic_name + "_writer";
  if (publisher->get_datawriter_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK) {
    return std::unexpected(DdsError{DdsErrc::kProfile, "no data_writer profile '" + profile + "'"});
  }
  if (options.deadline_s) qos.deadline().period = eprosima::fastrtps::Duration_t(*options.deadline_s);
  auto listener = std::make_unique<detail::WriterListener>(topic_name, incompatible_qos_);
  fdds::DataWriter* writer = publisher->create_datawriter(topic, qos, listener.get(),
                                                           fdds::StatusMask::offered_incompatible_qos());
  if (writer == nullptr) {
    return std::unexpected(DdsError{DdsErrc::kWriter, "cannot create a writer on '" + topic_name + "'"});
  }
  std::lock_guard lock(mutex_);
  writer_listeners_.push_back(std::move(listener));
  return writer;
}

std::expected<fdds::DataReader*, DdsError> Participant::create_reader(
    fdds::Topic* topic, const std::string& topic_name, const EndpointOptions& options,
    fdds::DataReaderListener* listener, fdds::Subscriber* subscriber) {
  fdds::DataReaderQos qos = subscriber->get_default_datareader_qos();
  const std::string profile = topic_name + "_reader";
  if (subscriber->get_datareader_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK) {
    return std::unexpected(DdsError{DdsErrc::kProfile, "no data_reader profile '" + profile + "'"});
  }
  if (options.deadline_s) qos.deadline().period = eprosima::fastrtps::Duration_t(*options.deadline_s);
  if (options.volatile_durability) qos.durability().kind = fdds::VOLATILE_DURABILITY_QOS;

  fdds::TopicDescription* description = topic;
  if (options.content_filter) {
    std::lock_guard lock(mutex_);
    const std::string name = topic_name + "_filtered_" + std::to_string(filter_count_++);
    fdds::ContentFilteredTopic* filtered =
        participant_->create_contentfilteredtopic(name, topic, *options.content_filter, {});
    if (filtered != nullptr) {
      description = filtered;
    } else {
      app::make_logger("dds")->warn("content filter '{}' refused on '{}': reading the whole topic",
                               *options.content_filter, topic_name);
    }
  }
  fdds::DataReader* reader =
      subscriber->create_datareader(description, qos, listener, fdds::StatusMask::all());
  if (reader == nullptr) {
    return std::unexpected(DdsError{DdsErrc::kReader, "cannot create a reader on '" + topic_name + "'"});
  }
  return reader;
}

}  // namespace flock::dds
