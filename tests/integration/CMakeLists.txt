# End-to-end tests on emulated robots: planner → references → host Fleet → emulated CAN bus →
# firmware cores (MPC) → Box2D bodies, and the safe stop under faults.
pushgrasp_add_test(NAME test_integration
  SOURCES test_emulated_demo.cpp test_emulated_robot.cpp test_object_feedback.cpp
  LIBRARIES pushgrasp::emulator pushgrasp::cli_files
  LABELS integration)

if(TARGET pushgrasp)
  add_test(NAME "demo_cli: writes plan, trace, candump log; drive over sim completes"
    COMMAND sh -c "set -e
      out=${CMAKE_CURRENT_BINARY_DIR}/demo
      $<TARGET_FILE:pushgrasp> demo --scenario ${CMAKE_CURRENT_SOURCE_DIR}/ellipse_smooth_bumpers.json --samples 200 --out $out --no-figures | grep -q '^success *yes'
      test -s $out/plan.json; test -s $out/demo.json
      head -n1 $out/trace.csv | grep -q '^t,object_x,object_y,object_theta,ref_x,ref_y,ref_theta,r1_x'
      grep -qE '^[(][0-9]+[.][0-9]{6}[)] sim [0-9A-F]{3}#[0-9A-F]*$' $out/bus.log
      $<TARGET_FILE:pushgrasp> drive $out/plan.json --link sim --quiet
      status=0; $<TARGET_FILE:pushgrasp> drive $out/plan.json --link sim --nodes 1,2 2> $out/err.txt || status=$?; test $status -eq 2
      grep -q 'nodes' $out/err.txt")
  set_tests_properties("demo_cli: writes plan, trace, candump log; drive over sim completes" PROPERTIES LABELS "integration")
endif()

# Object feedback from the command line: the demo with emulated motion capture, drive with the
# emulator's world and with motion capture on stdin (here: an input that ends at once → the
# feedback is lost, the run completes), and a bad pose URL (exit 2, the message names it).
if(TARGET pushgrasp)
  add_test(NAME "object_feedback_cli: demo and drive with object poses"
    COMMAND sh -c "set -e
      out=${CMAKE_CURRENT_BINARY_DIR}/feedback
      $<TARGET_FILE:pushgrasp> demo --scenario ${CMAKE_CURRENT_SOURCE_DIR}/ellipse_smooth_bumpers.json --samples 200 --out $out --no-figures --object-feedback > $out.txt
      grep -q '^success *yes' $out.txt; grep -q '^feedback *object poses [0-9]* used, 0 rejected, 0 lost' $out.txt
      head -n1 $out/trace.csv | grep -q ',corr_dx,corr_dy,corr_dtheta$'
      $<TARGET_FILE:pushgrasp> drive $out/plan.json --link sim --object-pose sim | grep -q '^feedback sim: [0-9]* poses, [0-9]* used, 0 rejected, 0 lost'
      $<TARGET_FILE:pushgrasp> drive $out/plan.json --link sim --object-pose stdin < /dev/null 2> $out.err | grep -q '^feedback stdin: 0 poses, 0 used, 0 rejected, 1 lost'
      grep -q 'end of input' $out.err
      status=0; $<TARGET_FILE:pushgrasp> drive $out/plan.json --link sim --object-pose udp:99999 2> $out.err || status=$?; test $status -eq 2
      grep -q 'udp:99999' $out.err")
  set_tests_properties("object_feedback_cli: demo and drive with object poses" PROPERTIES LABELS "integration")
endif()
