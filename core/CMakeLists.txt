# flock::core — the algorithm. Eigen only: no DDS, no sockets, no logging.
add_library(flock_core STATIC
  src/potentials.cpp
  src/candidates.cpp
  src/mrf_params.cpp
  src/mrf_controller.cpp
  src/mrf_engine.cpp
  src/controller_factory.cpp
  src/vasarhelyi.cpp
  src/olfati_saber.cpp
  src/neighbours.cpp
  src/metrics.cpp
  src/leader_path.cpp
  src/lost_vehicles.cpp
  src/separation_guard.cpp
  src/velocity_estimator.cpp
  src/jog.cpp
  src/guidance.cpp
  src/spatial_grid.cpp
  src/spatial_cells.cpp
  src/vehicle_params.cpp
)
add_library(flock::core ALIAS flock_core)
target_include_directories(flock_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flock_core PUBLIC Eigen3::Eigen)
set_target_properties(flock_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The MRF step (src/mrf_engine.cpp) once per x86-64 level, chosen at run time by MrfController
# (mrf_isa.hpp): the library's own flags ("default"), and in a portable build also x86-64-v3
# (AVX2, FMA) and x86-64-v4 (AVX-512), where Eigen's packets are 8 and 16 floats wide instead of
# SSE2's 4. Each variant renames the namespaces flock and Eigen, so that no inline function or
# template compiled for one level is shared with another (the linker keeps one copy of each);
# check_isa_symbols.cmake fails the build if a variant defines any other shareable symbol.
target_compile_definitions(flock_core PRIVATE FLOCK_MRF_OPS=ops_default FLOCK_MRF_ISA_NAME="default")
option(FLOCK_ISA_VARIANTS "Portable x86-64 builds: also compile the MRF step for x86-64-v3 and v4" ON)
# Not in a Debug build: at -O0 the std:: templates the step calls (std::min, std::abs, ...) are
# emitted out of line in each variant, where the linker could hand the AVX-512 copy to the default
# path (check_isa_symbols.cmake refuses such a build); speed does not matter there anyway.
if(FLOCK_ISA_VARIANTS AND NOT FLOCK_NATIVE AND NOT CMAKE_BUILD_TYPE STREQUAL "Debug"
   AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64)$"
   AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_GREATER_EQUAL 12)
  foreach(level 3 4)
    set(variant flock_core_mrf_x86_64_v${level})
    add_library(${variant} OBJECT src/mrf_engine.cpp)
    target_include_directories(${variant} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
    target_link_libraries(${variant} PRIVATE Eigen3::Eigen)
    target_compile_options(${variant} PRIVATE -march=x86-64-v${level})
    if(level EQUAL 4)
      # GCC 12's AVX-512 intrinsics trip its own -Wmaybe-uninitialized (_mm512_undefined_pd, GCC
      # bug 105593, fixed in 13); the -march=native build on an AVX-512 machine shows the same.
      target_compile_options(${variant} PRIVATE -Wno-maybe-uninitialized)
    endif()
    target_compile_definitions(${variant} PRIVATE flock=flock_isa_v${level} Eigen=Eigen_isa_v${level}
                               FLOCK_MRF_OPS=ops_x86_64_v${level} FLOCK_MRF_ISA_NAME="x86-64-v${level}")
    set_target_properties(${variant} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    target_sources(flock_core PRIVATE $<TARGET_OBJECTS:${variant}>)
    target_compile_definitions(flock_core PRIVATE FLOCK_MRF_HAVE_X86_64_V${level})
    add_custom_command(TARGET flock_core POST_BUILD
                       COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DOBJECT=$<TARGET_OBJECTS:${variant}>
                               -DALLOWED=flock_isa_v${level}|Eigen_isa_v${level}|flock_mrf_isa::ops_x86_64_v${level}|DW.ref.__gxx_personality_v0
                               -P ${CMAKE_CURRENT_SOURCE_DIR}/check_isa_symbols.cmake
                       VERBATIM)
  endforeach()
endif()
