#pragma once
// Where the installed data lives: presets, scenarios, the Fast DDS profiles and the plot script.
// A binary finds them relative to itself, as `cmake --install` lays them out:
//     PREFIX/bin/flock-*            PREFIX/share/flock/{presets,scenarios,dds,scripts}
// The build tree has the same layout (build/bin, build/share/flock linking to the sources), so a
// binary run from either finds its data; no source path is compiled in. $FLOCK_DATA_DIR replaces
// PREFIX/share/flock; each item's own variable ($FLOCK_PRESET_DIR, ...) overrides that again.

#include <string>
#include <string_view>

namespace flock::common {

/// $FLOCK_DATA_DIR if set, else <dir of this executable>/../share/flock (absolute).
std::string data_dir();

/// $`env_var` if set and not empty, else data_dir()/`relative`.
std::string data_path(std::string_view relative, const char* env_var = nullptr);

}  // namespace flock::common
