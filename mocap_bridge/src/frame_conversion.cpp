#include "flock/natnet/frame_conversion.hpp"

#include <cmath>

namespace flock::natnet {

std::expected<UpAxis, std::string> parse_up_axis(std::string_view text) {
  if (text == "y" || text == "Y") return UpAxis::y;
  if (text == "z" || text == "Z") return UpAxis::z;
  return std::unexpected("up axis must be y or z, got '" + std::string(text) + "'");
}

Vec3d position_to_enu(Vec3f p, UpAxis up) {
  if (up == UpAxis::z) return {p.x, p.y, p.z};
  return {p.x, -static_cast<double>(p.z), p.y};
}

bool is_valid_orientation(Quatf q) {
  const double n2 = static_cast<double>(q.x) * q.x + static_cast<double>(q.y) * q.y +
                    static_cast<double>(q.z) * q.z + static_cast<double>(q.w) * q.w;
  return std::isfinite(n2) && n2 > 1e-12;
}

Quatd orientation_to_enu(Quatf q, UpAxis up) {
  Quatd out = up == UpAxis::z ? Quatd{q.x, q.y, q.z, q.w} : Quatd{q.x, -static_cast<double>(q.z), q.y, q.w};
  if (!is_valid_orientation(q)) return out;
  const double n = std::sqrt(out.x * out.x + out.y * out.y + out.z * out.z + out.w * out.w);
  return {out.x / n, out.y / n, out.z / n, out.w / n};
}

double yaw_enu_rad(Quatd q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

}  // namespace flock::natnet
