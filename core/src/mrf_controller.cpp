// MrfController: parameters, candidates and the choice of the step's instruction-set variant
// (mrf_isa.hpp); the step itself is in mrf_engine.cpp.
#include "flock/core/mrf_controller.hpp"

#include "flock/core/candidates.hpp"

#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <utility>

namespace flock::core {
namespace {

/// The variants this build holds, best first, each with the CPU test it needs (GCC's names of the
/// x86-64 psABI levels; they include the OS's support for the AVX and AVX-512 registers).
struct Variant {
  const flock_mrf_isa::Ops& (*ops)();
  bool (*runs_here)();
};

const std::vector<Variant>& variants() {
  static const std::vector<Variant> all{
#ifdef FLOCK_MRF_HAVE_X86_64_V4
      {flock_mrf_isa::ops_x86_64_v4, [] { return __builtin_cpu_init(), __builtin_cpu_supports("x86-64-v4") != 0; }},
#endif
#ifdef FLOCK_MRF_HAVE_X86_64_V3
      {flock_mrf_isa::ops_x86_64_v3, [] { return __builtin_cpu_init(), __builtin_cpu_supports("x86-64-v3") != 0; }},
#endif
      {flock_mrf_isa::ops_default, [] { return true; }},
  };
  return all;
}

const flock_mrf_isa::Ops* find(std::string_view isa) {
  for (const auto& v : variants())
    if (v.ops().name == isa && v.runs_here()) return &v.ops();
  return nullptr;
}

/// FLOCK_MRF_ISA if it names a level this CPU runs, else the best one; chosen once per process.
const flock_mrf_isa::Ops& chosen() {
  static const flock_mrf_isa::Ops* ops = [] {
    if (const char* env = std::getenv("FLOCK_MRF_ISA"); env != nullptr && *env != '\0') {
      if (const auto* named = find(env)) return named;
      std::string known;
      for (const auto& v : variants())
        if (v.runs_here()) known += std::string(known.empty() ? "" : ", ") + v.ops().name;
      // core has no logger: one line on stderr, once per process, naming the bad value.
      std::fprintf(stderr, "FLOCK_MRF_ISA=%s is not a level this CPU runs (%s): using the best one\n", env,
                   known.c_str());
    }
    for (const auto& v : variants())
      if (v.runs_here()) return &v.ops();
    return &flock_mrf_isa::ops_default();
  }();
  return *ops;
}

flock_mrf_isa::Vehicle plain(const VehicleState& s) {
  flock_mrf_isa::Vehicle v;
  flock_mrf_isa::vehicle_fields(v, s, [](auto& plain, const auto& field) { plain = field; });
  return v;
}

}  // namespace

std::expected<MrfController, ParamError> MrfController::create(const MrfParams& params) {
  if (auto ok = params.validate(); !ok) return std::unexpected(ok.error());
  return MrfController(params, chosen());
}

std::expected<MrfController, ParamError> MrfController::create(const MrfParams& params, std::string_view isa) {
  if (auto ok = params.validate(); !ok) return std::unexpected(ok.error());
  const auto* ops = find(isa);
  if (ops == nullptr) {
    std::string message(isa);
    message += ": not an instruction-set level that this build holds and this CPU runs";
    return std::unexpected(ParamError{"isa", std::move(message)});
  }
  return MrfController(params, *ops);
}

std::vector<std::string_view> MrfController::isa_levels() {
  std::vector<std::string_view> out;
  for (const auto& v : variants())
    if (v.runs_here()) out.emplace_back(v.ops().name);
  return out;
}

MrfController::MrfController(const MrfParams& params, const flock_mrf_isa::Ops& ops)
    : params_(params), candidates_(make_candidates(params)), ops_(&ops) {
  std::vector<double> xyz;
  xyz.reserve(3 * candidates_.size());
  for (const auto& c : candidates_) xyz.insert(xyz.end(), {c.x(), c.y(), c.z()});
  engine_ = ops_->create(&params_, sizeof params_, xyz.data(), static_cast<int>(candidates_.size()));
  if (engine_ == nullptr) throw std::logic_error("MrfController: the step variants disagree on MrfParams");
}

MrfController::MrfController(const MrfController& other)
    : params_(other.params_), candidates_(other.candidates_), ops_(other.ops_), engine_(ops_->clone(other.engine_)) {}

MrfController::MrfController(MrfController&& other) noexcept
    : params_(other.params_),
      candidates_(std::move(other.candidates_)),
      ops_(other.ops_),
      engine_(std::exchange(other.engine_, nullptr)),
      neighbours_(std::move(other.neighbours_)) {}

MrfController& MrfController::operator=(const MrfController& other) {
  if (this != &other) *this = MrfController(other);
  return *this;
}

MrfController& MrfController::operator=(MrfController&& other) noexcept {
  if (this != &other) {
    if (engine_ != nullptr) ops_->destroy(engine_);
    params_ = other.params_;
    candidates_ = std::move(other.candidates_);
    ops_ = other.ops_;
    engine_ = std::exchange(other.engine_, nullptr);
    neighbours_ = std::move(other.neighbours_);
  }
  return *this;
}

MrfController::~MrfController() {
  if (engine_ != nullptr) ops_->destroy(engine_);
}

ControlOutput MrfController::step(const VehicleState& self, std::span<const VehicleState> neighbours,
                                  const std::optional<VehicleState>& leader, double dt_s) const {
  neighbours_.resize(neighbours.size());
  for (std::size_t i = 0; i < neighbours.size(); ++i) neighbours_[i] = plain(neighbours[i]);
  const flock_mrf_isa::Vehicle me = plain(self);
  flock_mrf_isa::Vehicle l;
  if (leader.has_value()) l = plain(*leader);
  flock_mrf_isa::Output o;
  ops_->step(engine_, me, neighbours_.data(), static_cast<int>(neighbours_.size()), leader.has_value() ? &l : nullptr,
             dt_s, o);
  ControlOutput out;
  flock_mrf_isa::output_fields(o, out, [](const auto& plain, auto& field) { field = plain; });
  return out;
}

int MrfController::belief_count() const { return ops_->belief_count(engine_); }

Eigen::ArrayXd MrfController::belief(int node) const {
  if (node < 0 || node >= belief_count()) throw std::out_of_range("MrfController::belief: no such node");
  Eigen::ArrayXd q(static_cast<Eigen::Index>(candidates_.size()));
  ops_->belief(engine_, node, q.data());
  return q;
}

std::string_view MrfController::isa() const { return ops_->name; }

}  // namespace flock::core
