# pushgrasp::link — transports (serial, TCP, SocketCAN, slcan, in-process bus), the message
# channel, robot sessions and the fleet, candump-format traffic logs, the object pose input
# (motion capture over UDP, stdin or a descriptor). POSIX.
add_library(pushgrasp_link STATIC
  src/transport.cpp
  src/fd_stream.cpp
  src/socketcan.cpp
  src/slcan.cpp
  src/memory_bus.cpp
  src/candump_log.cpp
  src/channel.cpp
  src/fleet.cpp
  src/pose_input.cpp)
add_library(pushgrasp::link ALIAS pushgrasp_link)
target_include_directories(pushgrasp_link PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(pushgrasp_link PUBLIC pushgrasp::proto)
target_compile_features(pushgrasp_link PUBLIC cxx_std_20)
pushgrasp_host_warnings(pushgrasp_link)

if(PUSHGRASP_BUILD_FUZZERS AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/fuzz/CMakeLists.txt")
  add_subdirectory(fuzz)
endif()
