# flock-view: the swarm live in a browser and in Foxglove (websocketpp on standalone Asio).
find_path(WEBSOCKETPP_INCLUDE_DIR websocketpp/server.hpp)
find_path(ASIO_INCLUDE_DIR asio.hpp)
if(NOT WEBSOCKETPP_INCLUDE_DIR OR NOT ASIO_INCLUDE_DIR)
  message(WARNING "flock-view skipped: libwebsocketpp-dev and libasio-dev are needed (scripts/install-deps.sh)")
  return()
endif()
find_package(Threads REQUIRED)
# The WebSocket server alone: C++17 (websocketpp 0.8 does not build as C++20) and no flock header
# (Asio's <fcntl.h> declares `struct flock`), see ws/ws_server.hpp.
add_library(flock_view_ws STATIC ws/ws_server.cpp)
set_target_properties(flock_view_ws PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
target_include_directories(flock_view_ws PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/ws)
target_include_directories(flock_view_ws SYSTEM PRIVATE ${WEBSOCKETPP_INCLUDE_DIR} ${ASIO_INCLUDE_DIR})
target_compile_definitions(flock_view_ws PRIVATE ASIO_STANDALONE _WEBSOCKETPP_CPP11_STL_)
target_link_libraries(flock_view_ws PRIVATE nlohmann_json::nlohmann_json Threads::Threads)

add_library(flock_view STATIC src/frames.cpp src/view_node.cpp)
add_library(flock::view ALIAS flock_view)
target_include_directories(flock_view PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flock_view PUBLIC flock::dds flock::config flock::core nlohmann_json::nlohmann_json)

add_executable(flock-view src/main.cpp)
target_link_libraries(flock-view PRIVATE flock::view flock_view_ws flock::data_dir CLI11::CLI11)
