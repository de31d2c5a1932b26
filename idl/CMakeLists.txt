# flock::idl — the topic types, generated at build time by fastddsgen (nothing generated is committed).
# No -typeobject: with it, every generated type registers its TypeObject on construction and Fast DDS
# 2.9 puts TYPE_INFORMATION (PID 0x75) into every endpoint announcement, in an encoding Cyclone DDS
# rejects, so other vendors never match the nodes (docs/interop.md). Participant also switches
# auto_fill_type_information/auto_fill_type_object off on every type it registers.
set(FLOCK_IDL_FILES flock_msgs.idl)
set(FLOCK_IDL_OUT ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(FLOCK_IDL_INCLUDE_DIR ${FLOCK_IDL_OUT}/include)
# flock::idl_typeobject: the same IDL with -typeobject, of which only the TypeObject code is built.
# Only flock-dds-ping links it (its SQL content-filter mode needs the TypeObjects registered); the
# nodes never do.
set(FLOCK_IDL_TYPEOBJECT_INCLUDE_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated-typeobject/include)

set(flock_idl_sources)
set(flock_idl_typeobject_sources)
foreach(idl ${FLOCK_IDL_FILES})
  get_filename_component(stem ${idl} NAME_WE)
  set(outdir ${FLOCK_IDL_INCLUDE_DIR}/flock/msg)
  set(outputs
    ${outdir}/${stem}.h ${outdir}/${stem}.cxx
    ${outdir}/${stem}PubSubTypes.h ${outdir}/${stem}PubSubTypes.cxx)
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${outdir}
    COMMAND ${FASTDDSGEN} -replace -d ${outdir} ${CMAKE_CURRENT_SOURCE_DIR}/${idl}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${idl}
    COMMENT "fastddsgen ${idl}"
    VERBATIM)
  list(APPEND flock_idl_sources ${outdir}/${stem}.cxx ${outdir}/${stem}PubSubTypes.cxx)

  set(tdir ${FLOCK_IDL_TYPEOBJECT_INCLUDE_DIR}/flock/msg)
  add_custom_command(
    OUTPUT ${tdir}/${stem}TypeObject.h ${tdir}/${stem}TypeObject.cxx
    COMMAND ${CMAKE_COMMAND} -E make_directory ${tdir}
    COMMAND ${FASTDDSGEN} -typeobject -replace -d ${tdir} ${CMAKE_CURRENT_SOURCE_DIR}/${idl}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${idl}
    COMMENT "fastddsgen -typeobject ${idl} (flock-dds-ping only)"
    VERBATIM)
  list(APPEND flock_idl_typeobject_sources ${tdir}/${stem}TypeObject.cxx)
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

add_library(flock_idl_typeobject STATIC ${flock_idl_typeobject_sources})
add_library(flock::idl_typeobject ALIAS flock_idl_typeobject)
target_compile_options(flock_idl_typeobject PRIVATE -w)
target_include_directories(flock_idl_typeobject PUBLIC ${FLOCK_IDL_TYPEOBJECT_INCLUDE_DIR})
target_link_libraries(flock_idl_typeobject PUBLIC flock_idl)
set_target_properties(flock_idl_typeobject PROPERTIES POSITION_INDEPENDENT_CODE ON CXX_STANDARD 17)
