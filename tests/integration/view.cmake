# flock-view (issue 15): the page, a plain and a Foxglove WebSocket client, and a headless
# chromium, beside a 5-vehicle swarm. Label "view"; serial like the other DDS tests.
if(TARGET flock-view)
  add_test(NAME view_live
    COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/view/view.sh $<TARGET_FILE_DIR:flock-swarm> ${CMAKE_CURRENT_BINARY_DIR}/view_live)
  set_tests_properties(view_live PROPERTIES LABELS "integration;dds;view" RUN_SERIAL TRUE TIMEOUT 240)
endif()
