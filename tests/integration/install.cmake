# The install step and relocation: cmake --install into a folder of the test's own, then the
# installed flock-swarm flies with the source and build trees hidden (install/install_relocatable.sh).
if(TARGET flock-swarm)
  add_test(NAME install_relocatable
    COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/install/install_relocatable.sh ${CMAKE_BINARY_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/install_relocatable 125)
  set_tests_properties(install_relocatable PROPERTIES LABELS "integration;install" RUN_SERIAL TRUE TIMEOUT 120)
endif()
