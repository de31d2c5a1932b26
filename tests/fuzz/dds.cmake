# fuzz_cdr: every topic type's CDR deserialisation (the code fastddsgen generates from idl/, on
# fastcdr) and validate() of the DDS boundary, on raw payload bytes. The fuzz build has no Fast DDS
# participant, so the types are generated here (type code only: fastcdr, no fastrtps) and the
# validation source is compiled in.
find_program(FLOCK_FUZZ_FASTDDSGEN fastddsgen)
find_package(fastcdr QUIET)
find_package(spdlog QUIET)
if(NOT FLOCK_FUZZ_FASTDDSGEN OR NOT fastcdr_FOUND OR NOT spdlog_FOUND)
  message(STATUS "fuzz_cdr skipped: needs fastddsgen, fastcdr and spdlog")
  return()
endif()
set(_fuzz_idl_dir ${CMAKE_CURRENT_BINARY_DIR}/idl/include/flock/msg)
add_custom_command(
  OUTPUT ${_fuzz_idl_dir}/flock_msgs.h ${_fuzz_idl_dir}/flock_msgs.cxx
  COMMAND ${CMAKE_COMMAND} -E make_directory ${_fuzz_idl_dir}
  COMMAND ${FLOCK_FUZZ_FASTDDSGEN} -replace -d ${_fuzz_idl_dir} ${PROJECT_SOURCE_DIR}/idl/flock_msgs.idl
  DEPENDS ${PROJECT_SOURCE_DIR}/idl/flock_msgs.idl
  COMMENT "fastddsgen flock_msgs.idl (fuzz: type code only)"
  VERBATIM)
add_library(flock_fuzz_msgs STATIC ${_fuzz_idl_dir}/flock_msgs.cxx)
target_include_directories(flock_fuzz_msgs PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/idl/include)
target_link_libraries(flock_fuzz_msgs PUBLIC fastcdr)
target_compile_options(flock_fuzz_msgs PRIVATE -w ${FLOCK_FUZZ_LIB_FLAGS})
# fastcdr 1.0 headers are ambiguous under C++20 rewritten comparisons; the generated code is C++17.
set_target_properties(flock_fuzz_msgs PROPERTIES CXX_STANDARD 17)

flock_add_fuzzer(fuzz_cdr ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_cdr.cpp flock_fuzz_msgs spdlog::spdlog)
target_sources(fuzz_cdr PRIVATE ${PROJECT_SOURCE_DIR}/common/src/dds/validation.cpp)
target_include_directories(fuzz_cdr PRIVATE ${PROJECT_SOURCE_DIR}/common/include)
