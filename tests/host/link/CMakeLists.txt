pushgrasp_add_test(NAME test_link
  SOURCES test_fleet_memory.cpp test_transports.cpp test_candump.cpp test_bus_load_fleet.cpp
  LIBRARIES pushgrasp::link)
target_include_directories(test_link PRIVATE "${PROJECT_SOURCE_DIR}/tests/common/proto")
target_compile_definitions(test_link PRIVATE
  PUSHGRASP_PYTHON="${PUSHGRASP_SYSTEM_PYTHON}"
  LINK_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

# SocketCAN on a real vcan0: prints SKIPPED with the reason (exit 77) where the kernel has no
# AF_CAN or no vcan0 (create one: ip link add dev vcan0 type vcan && ip link set up vcan0).
add_executable(test_link_vcan vcan_check.cpp)
target_link_libraries(test_link_vcan PRIVATE pushgrasp::link)
pushgrasp_host_warnings(test_link_vcan)
add_test(NAME "test_link_vcan: SocketCAN on vcan0" COMMAND test_link_vcan vcan0)
set_tests_properties("test_link_vcan: SocketCAN on vcan0" PROPERTIES SKIP_RETURN_CODE 77 LABELS unit)

# Object pose input (motion capture → host): parser, UDP over loopback, pipes as fd:N and stdin.
pushgrasp_add_test(NAME test_pose_input
  SOURCES test_pose_input.cpp
  LIBRARIES pushgrasp::link)
