# flock::parse — the one strict parser of user-typed numbers (standard library only).
add_library(flock_parse STATIC src/number_parse.cpp)
add_library(flock::parse ALIAS flock_parse)
target_include_directories(flock_parse PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(flock_parse PUBLIC cxx_std_23)
set_target_properties(flock_parse PROPERTIES POSITION_INDEPENDENT_CODE ON)

# flock::data_dir — where the installed data is, relative to the executable (standard library only).
add_library(flock_data_dir STATIC src/data_dir.cpp)
add_library(flock::data_dir ALIAS flock_data_dir)
target_include_directories(flock_data_dir PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(flock_data_dir PUBLIC cxx_std_23)
set_target_properties(flock_data_dir PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(flock_config STATIC src/config.cpp src/flight_setup.cpp)
add_library(flock::config ALIAS flock_config)
target_include_directories(flock_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flock_config PUBLIC flock::core flock::parse flock::data_dir)
set_target_properties(flock_config PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(flock_runlog STATIC src/run_recorder.cpp)
add_library(flock::runlog ALIAS flock_runlog)
target_include_directories(flock_runlog PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flock_runlog PUBLIC flock::core nlohmann_json::nlohmann_json PRIVATE flock::data_dir)

# flock::failsafe — the vehicles' failsafe mode machine (pure: no DDS, no clock).
add_library(flock_failsafe STATIC src/failsafe/mode_machine.cpp)
add_library(flock::failsafe ALIAS flock_failsafe)
target_include_directories(flock_failsafe PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flock_failsafe PUBLIC flock::config)
set_target_properties(flock_failsafe PROPERTIES POSITION_INDEPENDENT_CODE ON)
