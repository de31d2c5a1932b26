# libFuzzer targets, built only with FLOCK_BUILD_FUZZ=ON (preset `fuzz`, clang, no DDS).
# One target per parser of outside bytes: NatNet datagrams, Tello state strings, config text, the
# --drone/--body ids; plus the Tello link and the agent's mode machine driven by event scripts.
# Run them with scripts/run-fuzz.sh SECONDS. Seeds: corpus/<target>/ here, plus the real NatNet
# packets in tests/data/natnet and the shipped presets in config/presets (read at run time).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "FLOCK_BUILD_FUZZ needs clang (libFuzzer); configure with the `fuzz` preset")
endif()

set(FLOCK_FUZZ_SANITIZERS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer)
# Libraries under test get coverage instrumentation and sanitizers, without libFuzzer's main().
set(FLOCK_FUZZ_LIB_FLAGS -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer)

# clang 14 cannot use libstdc++ 12's <expected> (it needs __cpp_concepts >= 202002). If so, every
# target of the fuzz build gets compat/ first on its include path (see compat/expected).
include(CheckCXXSourceCompiles)
set(CMAKE_REQUIRED_FLAGS "-std=c++2b")
check_cxx_source_compiles("#include <expected>
int main() { std::expected<int, int> e = 1; return *e - 1; }" FLOCK_HAS_STD_EXPECTED)
unset(CMAKE_REQUIRED_FLAGS)
set(FLOCK_FUZZ_COMPAT_FLAGS "")
if(NOT FLOCK_HAS_STD_EXPECTED)
  set(FLOCK_FUZZ_COMPAT_FLAGS "-I${CMAKE_CURRENT_SOURCE_DIR}/compat")
  message(STATUS "fuzz: std::expected unavailable with this compiler; using tests/fuzz/compat/expected")
endif()

function(flock_collect_targets dir out)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(sub ${subdirs})
    flock_collect_targets(${sub} sub_targets)
    list(APPEND targets ${sub_targets})
  endforeach()
  set(${out} ${targets} PARENT_SCOPE)
endfunction()

function(flock_add_fuzzer name source)
  add_executable(${name} ${source})
  target_compile_options(${name} PRIVATE ${FLOCK_FUZZ_COMPAT_FLAGS} ${FLOCK_FUZZ_SANITIZERS})
  target_link_options(${name} PRIVATE ${FLOCK_FUZZ_SANITIZERS})
  target_link_libraries(${name} PRIVATE ${ARGN})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
endfunction()

function(flock_instrument_for_fuzzing target)
  if(TARGET ${target})
    set_property(TARGET ${target} APPEND PROPERTY COMPILE_OPTIONS ${FLOCK_FUZZ_LIB_FLAGS})
  endif()
endfunction()

if(FLOCK_FUZZ_COMPAT_FLAGS)
  flock_collect_targets(${PROJECT_SOURCE_DIR} _all_targets)
  foreach(target ${_all_targets})
    get_target_property(_type ${target} TYPE)
    if(NOT _type STREQUAL "INTERFACE_LIBRARY" AND NOT _type STREQUAL "UTILITY")
      set_property(TARGET ${target} APPEND PROPERTY COMPILE_OPTIONS ${FLOCK_FUZZ_COMPAT_FLAGS})
    endif()
  endforeach()
endif()
foreach(lib flock_natnet flock_tello flock_config flock_parse)
  flock_instrument_for_fuzzing(${lib})
endforeach()

flock_add_fuzzer(fuzz_natnet ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_natnet.cpp flock::natnet)
flock_add_fuzzer(fuzz_tello_state ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_tello_state.cpp flock::tello)
flock_add_fuzzer(fuzz_tello_link ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_tello_link.cpp flock::tello)
if(TARGET flock_config)
  flock_add_fuzzer(fuzz_config ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_config.cpp flock::config)
else()
  message(STATUS "fuzz_config skipped: flock_config is not defined")
endif()

flock_add_fuzzer(fuzz_id_parsers ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_id_parsers.cpp flock::tello flock::natnet flock::parse)
if(TARGET flock_config)
  flock_add_fuzzer(fuzz_mode_machine ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_mode_machine.cpp flock::failsafe)
endif()

# Other areas may add their own fuzz targets here.
foreach(area core dds)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}.cmake)
    include(${CMAKE_CURRENT_SOURCE_DIR}/${area}.cmake)
  endif()
endforeach()
