# flock::idl — the topic types, generated at build time by fastddsgen (nothing generated is committed).
# -typeobject: Fast DDS's SQL content filters (the agents' per-id pose filter) need the TypeObject.
set(FLOCK_IDL_FILES flock_msgs.idl)
set(FLOCK_IDL_OUT ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(FLOCK_IDL_INCLUDE_DIR ${FLOCK_IDL_OUT}/include)

set(flock_idl_sources)
foreach(idl ${FLOCK_IDL_FILES})
  get_filename_component(stem ${idl} NAME_WE)
  set(outdir ${FLOCK_IDL_INCLUDE_DIR}/flock/msg)
  set(outputs
    ${outdir}/${stem}.h ${outdir}/${stem}.cxx
    ${outdir}/${stem}PubSubTypes.h ${outdir}/${stem}PubSubTypes.cxx
    ${outdir}/${stem}TypeObject.h ${outdir}/${stem}TypeObject.cxx)
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${outdir}
    COMMAND ${FASTDDSGEN} -typeobject -replace -d ${outdir} ${CMAKE_CURRENT_SOURCE_DIR}/${idl}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${idl}
    COMMENT "fastddsgen ${idl}"
    VERBATIM)
  list(APPEND flock_idl_sources
    ${outdir}/${stem}.cxx ${outdir}/${stem}PubSubTypes.cxx ${outdir}/${stem}TypeObject.cxx)
endforeach()

add_library(flock_idl STATIC ${flock_idl_sources})
add_library(flock::idl ALIAS flock_idl)
# Generated code is not ours to lint; keep its warnings out of the build log.
target_compile_options(flock_idl PRIVATE -w)
target_include_directories(flock_idl
  PUBLIC ${FLOCK_IDL_INCLUDE_DIR}
  PRIVATE ${FLOCK_IDL_INCLUDE_DIR}/flock/msg)
target_link_libraries(flock_idl PUBLIC fastrtps fastcdr)
# fastcdr 1.0 headers are ambiguous under C++20 rewritten comparisons; the generated code is C++17.
set_target_properties(flock_idl PROPERTIES POSITION_INDEPENDENT_CODE ON CXX_STANDARD 17)
