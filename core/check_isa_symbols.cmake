# cmake -DNM=nm -DOBJECT=variant.o -DALLOWED="regex" -P check_isa_symbols.cmake
# An MRF step variant (core/CMakeLists.txt) may define, visibly to the linker, only symbols whose
# demangled names hold its own renamed namespaces (ALLOWED): any other weak or global definition
# (an inline function or template instance of the standard library, say) could be the copy the
# linker keeps for the whole program, with that variant's instructions in it. (DW.ref.__gxx_personality_v0,
# a pointer to the C++ personality routine that every object with exceptions holds, is data.)
execute_process(COMMAND ${NM} -C --defined-only ${OBJECT} OUTPUT_VARIABLE symbols RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "check_isa_symbols: ${NM} failed on ${OBJECT}")
endif()
string(REPLACE "\n" ";" lines "${symbols}")
set(bad "")
foreach(line IN LISTS lines)
  # "address TYPE name": lower-case types are local, except weak (w, v) and unique (u) ones.
  if(line MATCHES "^[0-9a-fA-F]* ([A-Zuvw]) (.*)$")
    set(type "${CMAKE_MATCH_1}")
    set(name "${CMAKE_MATCH_2}")
    if(NOT name MATCHES "${ALLOWED}")
      string(APPEND bad "\n  ${type} ${name}")
    endif()
  endif()
endforeach()
if(bad)
  message(FATAL_ERROR "check_isa_symbols: ${OBJECT} defines symbols another variant may share:${bad}")
endif()
