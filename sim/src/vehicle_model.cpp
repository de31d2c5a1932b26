#include "flock/sim/vehicle_model.hpp"

#include <cmath>
#include "flock/core/detail/param_check.hpp"

namespace flock::sim {
namespace {

class IdealModel final : public VehicleModel {
 public:
  explicit IdealModel(double max_speed_mps) : max_speed_mps_(max_speed_mps) {}
  void set_velocity_command(const Vec3& v, double) override { command_ = v; }
  void advance(double, double dt_s) override {
    Vec3 target = command_;
    if (target.norm() > max_speed_mps_) target *= max_speed_mps_ / target.norm();
    acceleration_mps2_ = (target - velocity_mps_) / dt_s;
    position_m_ += velocity_mps_ * dt_s + 0.5 * dt_s * dt_s * acceleration_mps2_;
    velocity_mps_ = target;
  }
  void reset(const Vec3& p, const Vec3& v) override {
    position_m_ = p;
    velocity_mps_ = v;
    command_ = v;
    acceleration_mps2_.setZero();
  }

 private:
  double max_speed_mps_;
  Vec3 command_ = Vec3::Zero();
};

/// v̇ = (v*(t − delay) − v)/τ, integrated with exact exponential steps of substep_s.
class TelloModel final : public VehicleModel {
 public:
  TelloModel(const VehicleModelParams& p, unsigned seed) : p_(p), rng_(seed) {}
  void set_velocity_command(const Vec3& v, double stamp_s) override {
    Vec3 c = v;
    if (c.norm() > p_.max_speed_mps) c *= p_.max_speed_mps / c.norm();
    pending_.push_back({stamp_s + p_.delay_s, c});
  }
  void advance(double now_s, double dt_s) override {
    const Vec3 v0 = velocity_mps_;
    const int n = std::max(1, static_cast<int>(std::ceil(dt_s / p_.substep_s - 1e-9)));
    const double h = dt_s / n;
    const double decay = std::exp(-h / p_.time_constant_s);
    for (int i = 0; i < n; ++i) {
      const double t = now_s + i * h;
      while (!pending_.empty() && pending_.front().effective_s <= t + 1e-12) {
        active_ = pending_.front().velocity_mps;
        pending_.pop_front();
      }
      const Vec3 v_next = active_ + (velocity_mps_ - active_) * decay;
      // exact position integral of the exponential approach over h
      position_m_ += active_ * h + (velocity_mps_ - active_) * p_.time_constant_s * (1.0 - decay);
      velocity_mps_ = v_next;
      if (p_.noise_mps > 0.0) {
        for (int k = 0; k < 3; ++k) velocity_mps_[k] += noise_(rng_) * p_.noise_mps * std::sqrt(h);
      }
    }
    acceleration_mps2_ = (velocity_mps_ - v0) / dt_s;
  }
  void reset(const Vec3& p, const Vec3& v) override {
    position_m_ = p;
    velocity_mps_ = v;
    active_ = v;
    pending_.clear();
    acceleration_mps2_.setZero();
  }

 private:
  struct Pending {
    double effective_s;
    Vec3 velocity_mps;
  };
  VehicleModelParams p_;
  std::mt19937 rng_;
  std::normal_distribution<double> noise_{0.0, 1.0};
  std::deque<Pending> pending_;
  Vec3 active_ = Vec3::Zero();
};

}  // namespace


std::expected<std::unique_ptr<VehicleModel>, core::ParamError> make_vehicle_model(
    const VehicleModelParams& params, unsigned seed) {
  if (auto ok = params.validate(); !ok) return std::unexpected(ok.error());
  if (params.kind == "tello") return std::make_unique<TelloModel>(params, seed);
  return std::make_unique<IdealModel>(params.max_speed_mps);
}

}  // namespace flock::sim
