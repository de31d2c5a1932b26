#include "flock/common/dds/peer_health.hpp"

#include <algorithm>
#include <cmath>
#include <spdlog/fmt/fmt.h>

namespace flock::dds {

const char* to_string(PeerState s) {
  switch (s) {
    case PeerState::kDiscovered: return "discovered";
    case PeerState::kPending: return "pending";
    case PeerState::kAuthorised: return "authorised";
    case PeerState::kRefused: return "refused";
  }
  return "?";
}

std::array<std::uint8_t, 6> PeerHealth::process_of(const GuidPrefix& p) {
  std::array<std::uint8_t, 6> out{};
  std::copy_n(p.begin(), out.size(), out.begin());
  return out;
}

bool PeerHealth::recovers_first(const PeerIdentity& peer) const {
  if (peer.rank != self_rank_) return self_rank_ < peer.rank;
  return self_ > peer.prefix;
}

void PeerHealth::discovered(const PeerIdentity& peer, double now_s) {
  if (auto it = peers_.find(peer.prefix); it != peers_.end()) {
    it->second.id = peer;  // updated announcement
    return;
  }
  // A new participant of a process whose earlier one is still pending here: that process
  // re-created its participant, and the old one's removal has not arrived (yet).
  const auto process = process_of(peer.prefix);
  std::erase_if(peers_, [&](const auto& e) {
    return process_of(e.first) == process && e.second.state == PeerState::kPending;
  });
  peers_[peer.prefix] = Entry{peer, options_.secure ? PeerState::kPending : PeerState::kDiscovered, now_s, false};
}

void PeerHealth::authorised(const GuidPrefix& peer, double now_s) {
  auto& e = peers_[peer];
  if (e.id.guid.empty()) e.id.prefix = peer;
  e.state = PeerState::kAuthorised;
  e.since_s = now_s;
}

void PeerHealth::refused(const GuidPrefix& peer, double now_s) {
  auto& e = peers_[peer];
  if (e.id.guid.empty()) e.id.prefix = peer;
  e.state = PeerState::kRefused;
  e.since_s = now_s;
}

void PeerHealth::removed(const GuidPrefix& peer) { peers_.erase(peer); }

int PeerHealth::count(PeerState s) const {
  return static_cast<int>(std::ranges::count_if(peers_, [s](const auto& e) { return e.second.state == s; }));
}

PeerHealth::Tick PeerHealth::tick(double now_s) {
  Tick out;
  bool any_pending = false;
  for (auto& [prefix, e] : peers_) {
    if (e.state != PeerState::kPending) continue;
    any_pending = true;
    if (!e.reported && now_s - e.since_s >= options_.stall_after_s) {
      e.reported = true;
      out.newly_stalled.push_back(PeerView{e.id, e.state, now_s - e.since_s});
    }
  }
  if (any_pending) {
    all_authorised_since_s_.reset();
  } else {
    if (!all_authorised_since_s_) all_authorised_since_s_ = now_s;
    if (now_s - *all_authorised_since_s_ >= options_.stall_after_s) backoff_step_ = 0;
  }
  if (!options_.secure || !any_pending || now_s < next_recovery_s_) return out;
  for (const auto& [prefix, e] : peers_) {
    if (e.state != PeerState::kPending) continue;
    if (recoveries_caused_[process_of(prefix)] >= options_.max_recoveries_per_process) continue;
    const double first = options_.stall_after_s;
    const double due_s = recovers_first(e.id) ? first : options_.lesser_factor * first;
    const double age_s = now_s - e.since_s;
    if (age_s < due_s) continue;
    out.recover = fmt::format("participant {} ('{}'{}{}) not authorised {:.1f} s after its discovery", e.id.guid,
                              e.id.name, e.id.subject.empty() ? "" : ", ", e.id.subject, age_s);
    break;
  }
  return out;
}

void PeerHealth::recovered(double now_s) {
  ++recoveries_;
  for (const auto& [prefix, e] : peers_)
    if (e.state == PeerState::kPending && now_s - e.since_s >= options_.stall_after_s)
      ++recoveries_caused_[process_of(prefix)];
  const double backoff_s =
      std::min(options_.max_backoff_s, options_.stall_after_s * std::pow(2.0, static_cast<double>(backoff_step_)));
  ++backoff_step_;
  next_recovery_s_ = now_s + backoff_s;
  peers_.clear();
  all_authorised_since_s_.reset();
}

std::vector<PeerView> PeerHealth::peers(double now_s) const {
  std::vector<PeerView> out;
  out.reserve(peers_.size());
  for (const auto& [prefix, e] : peers_) out.push_back(PeerView{e.id, e.state, now_s - e.since_s});
  return out;
}

}  // namespace flock::dds
