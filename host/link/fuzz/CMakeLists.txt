# libFuzzer targets for the host link's text decoders (slcan lines, candump log lines, pose lines).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang" OR NOT COMMAND pushgrasp_add_fuzzer)
  return()
endif()
pushgrasp_add_fuzzer(fuzz_slcan_candump fuzz_slcan_candump.cpp)
target_link_libraries(fuzz_slcan_candump PRIVATE pushgrasp::link)
pushgrasp_add_fuzzer(fuzz_pose_line fuzz_pose_line.cpp)
target_link_libraries(fuzz_pose_line PRIVATE pushgrasp::link)
