#pragma once
// DDS-Security for a participant (docs/security.md): an enclave is one process's folder of an
// SROS2-layout keystore (scripts/keystore.sh), DIR/enclaves/NAME/{cert.pem, key.pem,
// identity_ca.cert.pem, identity_crl.pem, permissions_ca.cert.pem, governance.p7s, permissions.p7s}.
// check_enclave() reads and verifies it before Fast DDS does, so that a missing file, an unreadable
// key, a certificate of another CA, an expired or revoked certificate or a document signed by
// another permissions CA is an error naming the file, not a participant that fails to start for a
// reason only Fast DDS's log knows.
//
// identity_crl.pem is the identity CA's certificate revocation list (keystore.sh revoke). Fast DDS
// 2.9 reads it (dds.sec.auth.builtin.PKI-DH.identity_crl) when the participant is created and
// then refuses every remote participant whose certificate it lists, in each handshake.
//
// The vehicle id is bound to the identity through partitions: the writers of an agent or the
// leader publish in the swarm's partition and in "@v<N>", which only vehicle N's signed
// permissions grant, and Fast DDS's access control refuses to match a remote writer whose
// partitions its permissions do not grant. A reader then accepts a sample for vehicle N only from a
// writer it saw in "@v<N>" (WriterOwnership).

#include "flock/common/dds/error.hpp"

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/rtps/common/InstanceHandle.h>

#include <cstdint>
#include <expected>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace flock::dds {

/// The identity CA's revocation list in an enclave. keystore.sh create, enclave and revoke always
/// write it; an enclave of a keystore made before revocation existed has none, and then none of
/// its certificates is checked for revocation.
inline constexpr const char* kEnclaveCrlFile = "identity_crl.pem";
/// The files of an enclave, in the order check_enclave reads them; all but kEnclaveCrlFile required.
inline constexpr const char* kEnclaveFiles[] = {"identity_ca.cert.pem",    "cert.pem",       kEnclaveCrlFile, "key.pem",
                                                 "permissions_ca.cert.pem", "governance.p7s", "permissions.p7s"};

struct EnclaveInfo {
  std::string subject;      ///< the certificate's subject, RFC 2253
  std::uint32_t vehicle_id = 0;  ///< from the subject's OU "agent N" / "leader N"; 0: no vehicle
  double valid_for_s = 0.0;  ///< seconds until the certificate expires
};

/// Verifies the enclave folder: every file present and readable, the certificate signed by the
/// identity CA, valid now and not on the enclave's CRL (if it has one: a CRL that is not the
/// identity CA's, or not valid now, is an error too, as it is for Fast DDS), the key the
/// certificate's, governance and permissions signed by the permissions CA. Errors
/// (DdsErrc::kSecurity) name the file and what is wrong with it.
std::expected<EnclaveInfo, DdsError> check_enclave(const std::string& dir);

/// Sets the builtin PKI-DH, Access-Permissions and AES-GCM-GMAC plugins on `qos`, with the enclave's
/// files; the CRL (identity_crl) when the enclave has one.
void add_security_properties(eprosima::fastdds::dds::DomainParticipantQos& qos, const std::string& dir);

/// "@v<N>": vehicle N's partition; parse_vehicle_partition is its inverse (nullopt: not one).
std::string vehicle_partition(std::uint32_t id);
std::optional<std::uint32_t> parse_vehicle_partition(std::string_view partition);

/// What discovery says of each remote writer's partitions: which vehicle ids it may publish for
/// (its "@v<N>" partitions, for the owner check of security), and whether it publishes in the
/// swarm's spatial partitions (one starting with a given prefix: the participant gives
/// "<swarm>.p.", that of the vehicle pose partitions; docs/swarm.md).
/// Thread-safe: discovery and reader callbacks run on different Fast DDS threads.
class WriterOwnership {
 public:
  using Handle = eprosima::fastrtps::rtps::InstanceHandle_t;
  /// Before any set(): the prefixes of the swarm's spatial partitions (none: no spatial partitions).
  void set_spatial_prefixes(std::vector<std::string> prefixes) { spatial_prefixes_ = std::move(prefixes); }
  void set(const Handle& writer, const std::vector<std::string>& partitions);
  void remove(const Handle& writer);
  /// True if `writer` was seen in vehicle `id`'s partition.
  bool owns(const Handle& writer, std::uint32_t id) const;
  /// Whether `writer` publishes in some spatial partition; nullopt for a writer not (yet) discovered.
  std::optional<bool> in_spatial(const Handle& writer) const;

 private:
  struct Seen {
    std::vector<std::uint32_t> ids;
    bool in_spatial = false;
  };
  std::vector<std::string> spatial_prefixes_;
  mutable std::mutex mutex_;
  std::map<Handle, Seen> writers_;
};

}  // namespace flock::dds
