# flock::natnet — NatNet parser, ENU conversion, body map, command encoding.
# C++ standard library only: no sockets, no logging, so the fuzz build can link it.
add_library(flock_natnet STATIC
  src/parser.cpp
  src/frame_conversion.cpp
  src/body_map.cpp
  src/commands.cpp
)
add_library(flock::natnet ALIAS flock_natnet)
target_include_directories(flock_natnet PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(flock_natnet PUBLIC cxx_std_23)
set_target_properties(flock_natnet PROPERTIES POSITION_INDEPENDENT_CODE ON)
