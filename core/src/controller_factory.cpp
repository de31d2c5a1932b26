#include "flock/core/controller_factory.hpp"

#include "flock/core/mrf_controller.hpp"

namespace flock::core {
namespace {

template <typename C, typename P>
std::expected<std::unique_ptr<Controller>, ParamError> build(ControllerKind kind, const P& params) {
  auto c = C::create(params);
  if (!c) {
    ParamError e = c.error();
    e.message = std::string(to_string(kind)) + ": " + e.message;
    return std::unexpected(std::move(e));
  }
  return std::make_unique<C>(std::move(*c));
}

}  // namespace

std::string_view to_string(ControllerKind kind) {
  switch (kind) {
    case ControllerKind::kMrf: return "mrf";
    case ControllerKind::kVasarhelyi: return "vasarhelyi";
    case ControllerKind::kOlfatiSaber: return "olfati-saber";
  }
  return "unknown";
}

std::expected<ControllerKind, std::string> parse_controller_kind(std::string_view name) {
  std::string known;
  for (const auto kind : kControllerKinds) {
    if (name == to_string(kind)) return kind;
    if (!known.empty()) known += kind == kControllerKinds.back() ? " or " : ", ";
    known += to_string(kind);
  }
  return std::unexpected("unknown controller '" + std::string(name) + "' (expected " + known + ")");
}

std::expected<std::unique_ptr<Controller>, ParamError> make_controller(ControllerKind kind,
                                                                       const ControllerParams& params) {
  switch (kind) {
    case ControllerKind::kMrf: return build<MrfController>(kind, params.mrf);
    case ControllerKind::kVasarhelyi: return build<VasarhelyiController>(kind, params.vasarhelyi);
    case ControllerKind::kOlfatiSaber: return build<OlfatiSaberController>(kind, params.olfati);
  }
  return std::unexpected(ParamError{"controller", "unknown controller kind"});
}

}  // namespace flock::core
