# Box2D pushing world, floor friction, agents and run metrics (pushgrasp::sim).
find_package(box2d 2.4 REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)

add_library(pushgrasp_sim
  src/geometry.cpp
  src/world.cpp
  src/push.cpp
  src/planned_push.cpp)
add_library(pushgrasp::sim ALIAS pushgrasp_sim)
target_include_directories(pushgrasp_sim PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(pushgrasp_sim PUBLIC pushgrasp::planner Eigen3::Eigen PRIVATE box2d::box2d)
target_compile_features(pushgrasp_sim PUBLIC cxx_std_20)
pushgrasp_host_warnings(pushgrasp_sim)

if(PUSHGRASP_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(bench_sim bench/bench_sim.cpp)
  target_link_libraries(bench_sim PRIVATE pushgrasp::sim benchmark::benchmark)
  pushgrasp_host_warnings(bench_sim)
  set_target_properties(bench_sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
endif()

# Emulated robots (the emulator issue): e-puck bodies in the World, each running the firmware
# core behind a sim HAL on an emulated CAN bus; missions streamed by host link sessions.
add_library(pushgrasp_emulator
  src/emulated_robot.cpp
  src/emulated_mission.cpp
  src/object_feedback.cpp)
add_library(pushgrasp::emulator ALIAS pushgrasp_emulator)
target_include_directories(pushgrasp_emulator PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(pushgrasp_emulator PUBLIC pushgrasp::sim pushgrasp::core pushgrasp::link pushgrasp::planner)
target_compile_features(pushgrasp_emulator PUBLIC cxx_std_20)
pushgrasp_host_warnings(pushgrasp_emulator)

if(PUSHGRASP_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(bench_emulator bench/bench_emulator.cpp)
  target_link_libraries(bench_emulator PRIVATE pushgrasp::emulator pushgrasp::cli_files benchmark::benchmark)
  target_compile_definitions(bench_emulator PRIVATE PUSHGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  pushgrasp_host_warnings(bench_emulator)
  set_target_properties(bench_emulator PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
endif()
