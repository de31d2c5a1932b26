#pragma once
// Vehicle models that stand in for hardware, shared by flock-sim (DDS) and flock-experiment.
// Both take world-frame velocity commands, as a Tello does:
//  - "ideal": a double integrator that reaches the commanded velocity in one step
//    (u = (v* − v)/dt, p += v·dt + u·dt²/2);
//  - "tello": first-order velocity lag with time constant τ behind a pure delay, with optional
//    Gaussian velocity noise (paper Section "Experiment": τ 0.3–0.4 s, delay 0.2–0.4 s).
// A model never sees time on its own: advance() takes the step, set_velocity_command() the stamp.

#include "flock/core/types.hpp"
#include "flock/core/vehicle_params.hpp"

#include <deque>
#include <expected>
#include <memory>
#include <random>
#include <string>

namespace flock::sim {

using core::Vec3;

using core::VehicleModelParams;  ///< core/vehicle_params.hpp

class VehicleModel {
 public:
  virtual ~VehicleModel() = default;
  virtual void set_velocity_command(const Vec3& velocity_mps, double stamp_s) = 0;
  /// Advance the physics from now_s to now_s + dt_s.
  virtual void advance(double now_s, double dt_s) = 0;
  virtual void reset(const Vec3& position_m, const Vec3& velocity_mps) = 0;
  const Vec3& position_m() const { return position_m_; }
  const Vec3& velocity_mps() const { return velocity_mps_; }
  /// Acceleration realised over the last advance() (for effort and logs).
  const Vec3& acceleration_mps2() const { return acceleration_mps2_; }

 protected:
  Vec3 position_m_ = Vec3::Zero();
  Vec3 velocity_mps_ = Vec3::Zero();
  Vec3 acceleration_mps2_ = Vec3::Zero();
};

/// `seed` drives the noise of the tello model; ideal ignores it.
std::expected<std::unique_ptr<VehicleModel>, core::ParamError> make_vehicle_model(
    const VehicleModelParams& params, unsigned seed);

}  // namespace flock::sim
