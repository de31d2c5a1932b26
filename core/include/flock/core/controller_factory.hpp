#pragma once
// The controllers by name: one enum, its names (the config's and the command lines' spelling),
// and one factory that validates the parameters of the chosen controller and builds it.

#include "flock/core/controller.hpp"
#include "flock/core/mrf_params.hpp"
#include "flock/core/olfati_saber.hpp"
#include "flock/core/vasarhelyi.hpp"

#include <array>
#include <expected>
#include <memory>
#include <string>
#include <string_view>

namespace flock::core {

enum class ControllerKind { kMrf, kVasarhelyi, kOlfatiSaber };

inline constexpr std::array<ControllerKind, 3> kControllerKinds{
    ControllerKind::kMrf, ControllerKind::kVasarhelyi, ControllerKind::kOlfatiSaber};

/// "mrf", "vasarhelyi", "olfati-saber".
std::string_view to_string(ControllerKind kind);

/// The kind named `name` (exactly as to_string spells it); otherwise an error naming `name` and
/// listing the known names.
std::expected<ControllerKind, std::string> parse_controller_kind(std::string_view name);

/// The parameters of every controller; make_controller reads the chosen one's.
struct ControllerParams {
  MrfParams mrf;
  VasarhelyiParams vasarhelyi;
  OlfatiSaberParams olfati;
};

/// A validated controller of `kind`; a bad parameter gives its ParamError, whose message starts
/// with the controller's name.
std::expected<std::unique_ptr<Controller>, ParamError> make_controller(ControllerKind kind,
                                                                       const ControllerParams& params);

}  // namespace flock::core
