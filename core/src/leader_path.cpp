#include "flock/core/leader_path.hpp"

#include <charconv>
#include <cmath>
#include <numbers>
#include <sstream>

namespace flock::core {
namespace {

/// A path made of straight and circular pieces joined tangentially, flown at constant speed
/// after a hold. `tail`: what happens after the last piece (continue straight, or stop).
class PiecewisePath final : public LeaderPath {
 public:
  struct Piece {
    double length_m;
    double turn_rad_per_m;  // 0: straight; >0 CCW; <0 CW
  };
  enum class Tail { kStraight, kStop, kRepeat };

  PiecewisePath(Vec3 start, double heading_rad, double speed_mps, double hold_s,
                std::vector<Piece> pieces, Tail tail)
      : start_(start), heading_(heading_rad), speed_(speed_mps), hold_(hold_s),
        pieces_(std::move(pieces)), tail_(tail) {
    for (const auto& pc : pieces_) total_m_ += pc.length_m;
  }

  PathSample at(double t_s) const override {
    double s = std::max(0.0, t_s - hold_) * speed_;
    bool moving = t_s > hold_;
    if (tail_ == Tail::kRepeat && total_m_ > 0) s = std::fmod(s, total_m_);
    if (tail_ == Tail::kStop && s >= total_m_) {
      s = total_m_;
      moving = false;
    }
    Vec3 pos = start_;
    double heading = heading_;
    for (const auto& pc : pieces_) {
      const double ds = std::min(s, pc.length_m);
      advance(pos, heading, ds, pc.turn_rad_per_m);
      s -= ds;
      if (s <= 0.0) break;
    }
    if (s > 0.0) advance(pos, heading, s, 0.0);
    PathSample out;
    out.position_m = pos;
    if (moving) out.velocity_mps = speed_ * Vec3(std::cos(heading), std::sin(heading), 0.0);
    return out;
  }

 private:
  static void advance(Vec3& pos, double& heading, double ds, double curvature) {
    if (std::abs(curvature) < 1e-12) {
      pos += ds * Vec3(std::cos(heading), std::sin(heading), 0.0);
      return;
    }
    const double r = 1.0 / curvature;
    const double h1 = heading + ds * curvature;
    pos += Vec3(r * (std::sin(h1) - std::sin(heading)), -r * (std::cos(h1) - std::cos(heading)), 0.0);
    heading = h1;
  }

  Vec3 start_;
  double heading_, speed_, hold_;
  std::vector<Piece> pieces_;
  Tail tail_;
  double total_m_ = 0.0;
};

/// Waypoints: straight segments between successive points (3-D), then hold at the last one.
class WaypointPath final : public LeaderPath {
 public:
  WaypointPath(std::vector<Vec3> pts, double speed_mps, double hold_s)
      : pts_(std::move(pts)), speed_(speed_mps), hold_(hold_s) {}
  PathSample at(double t_s) const override {
    double s = std::max(0.0, t_s - hold_) * speed_;
    for (std::size_t i = 0; i + 1 < pts_.size(); ++i) {
      const Vec3 seg = pts_[i + 1] - pts_[i];
      const double len = seg.norm();
      if (len < 1e-12) continue;
      if (s < len) return {pts_[i] + seg * (s / len), t_s > hold_ ? Vec3(seg * (speed_ / len)) : Vec3::Zero()};
      s -= len;
    }
    return {pts_.back(), Vec3::Zero()};
  }

 private:
  std::vector<Vec3> pts_;
  double speed_, hold_;
};

}  // namespace

std::expected<std::unique_ptr<LeaderPath>, std::string> make_path(const PathParams& p) {
  if (!(std::isfinite(p.speed_mps) && p.speed_mps >= 0.0)) return std::unexpected("path speed_mps must be >= 0");
  if (!(std::isfinite(p.hold_s) && p.hold_s >= 0.0)) return std::unexpected("path hold_s must be >= 0");
  if (!p.start_m.allFinite()) return std::unexpected("path start must be finite");
  using Piece = PiecewisePath::Piece;
  if (p.kind == "s-curve") {
    if (!(p.s_radius_m > 0.0) || !(p.s_leg_m >= 0.0)) return std::unexpected("s-curve needs s_radius_m > 0 and s_leg_m >= 0");
    const double half = std::numbers::pi * p.s_radius_m;
    const double k = 1.0 / p.s_radius_m;
    return std::make_unique<PiecewisePath>(
        p.start_m, p.heading_rad, p.speed_mps, p.hold_s,
        std::vector<Piece>{{p.s_leg_m, 0.0}, {half, k}, {half, -k}, {p.s_leg_m, 0.0}},
        PiecewisePath::Tail::kStraight);
  }
  if (p.kind == "line")
    return std::make_unique<PiecewisePath>(p.start_m, p.heading_rad, p.speed_mps, p.hold_s,
                                           std::vector<Piece>{}, PiecewisePath::Tail::kStraight);
  if (p.kind == "circle") {
    if (!(p.circle_radius_m > 0.0)) return std::unexpected("circle needs circle_radius_m > 0");
    return std::make_unique<PiecewisePath>(
        p.start_m, p.heading_rad, p.speed_mps, p.hold_s,
        std::vector<Piece>{{2 * std::numbers::pi * p.circle_radius_m, 1.0 / p.circle_radius_m}},
        PiecewisePath::Tail::kRepeat);
  }
  if (p.kind == "waypoints") {
    if (p.waypoints_m.empty()) return std::unexpected("waypoints path needs at least one waypoint");
    std::vector<Vec3> pts{p.start_m};
    pts.insert(pts.end(), p.waypoints_m.begin(), p.waypoints_m.end());
    return std::make_unique<WaypointPath>(std::move(pts), p.speed_mps, p.hold_s);
  }
  return std::unexpected("unknown path kind '" + p.kind + "' (expected s-curve, line, circle or waypoints)");
}

std::expected<std::vector<Vec3>, std::string> parse_waypoints(std::string_view text) {
  std::vector<Vec3> out;
  int line_no = 0;
  while (!text.empty()) {
    const auto eol = text.find('\n');
    std::string_view line = text.substr(0, eol);
    text = eol == std::string_view::npos ? std::string_view{} : text.substr(eol + 1);
    ++line_no;
    if (const auto hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
    double v[3] = {0, 0, 0};
    int count = 0;
    std::size_t i = 0;
    while (true) {
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r' || line[i] == ','))
        ++i;
      if (i >= line.size()) break;
      if (count == 3) return std::unexpected("waypoint line " + std::to_string(line_no) + ": more than 3 numbers");
      const char* first = line.data() + i;
      const char* last = line.data() + line.size();
      auto [ptr, ec] = std::from_chars(first, last, v[count]);
      if (ec != std::errc{} || !std::isfinite(v[count]) ||
          (ptr != last && *ptr != ' ' && *ptr != '\t' && *ptr != '\r' && *ptr != ','))
        return std::unexpected("waypoint line " + std::to_string(line_no) + ": '" +
                               std::string(line.substr(i)) + "' is not a number");
      i = static_cast<std::size_t>(ptr - line.data());
      ++count;
    }
    if (count == 0) continue;
    if (count < 2)
      return std::unexpected("waypoint line " + std::to_string(line_no) + ": expected 'x y [z]' in metres");
    out.emplace_back(v[0], v[1], v[2]);
  }
  if (out.empty()) return std::unexpected("waypoint file holds no waypoint");
  return out;
}

LeaderCommand track_leader_path(const PathSample& ref, const Vec3& position_m, const Vec3& velocity_mps,
                                double gain_per_s, double max_speed_mps, double lead_s,
                                std::span<const Vec3> passive_positions_m, const SeparationGuard& guard,
                                std::span<const Airframe> moving) {
  LeaderCommand c;
  c.velocity_cmd_mps = ref.velocity_mps + gain_per_s * (ref.position_m - position_m);
  const double v = c.velocity_cmd_mps.norm();
  if (v > max_speed_mps) c.velocity_cmd_mps *= max_speed_mps / v;
  if (!passive_positions_m.empty()) {
    c.velocity_cmd_mps = limit_closing_speed(position_m, c.velocity_cmd_mps, passive_positions_m, guard);
  }
  if (!moving.empty()) c.velocity_cmd_mps = limit_closing_speed(position_m, c.velocity_cmd_mps, moving, guard);
  if (lead_s > 0.0) c.input_mps2 = (c.velocity_cmd_mps - velocity_mps) / lead_s;
  return c;
}

}  // namespace flock::core
