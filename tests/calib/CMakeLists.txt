# The fixture: static synthetic scenes seen by synth's three-camera rig, with the sensor model.
add_library(handpose_testing_rig STATIC synthetic_rig.cc)
target_link_libraries(handpose_testing_rig PUBLIC handpose_testing handpose::synth)
handpose_set_warnings(handpose_testing_rig)
handpose_add_sanitizers(handpose_testing_rig)

handpose_add_test(NAME calib_tests
  SOURCES
    absolute_orientation_test.cc
    align_point_clouds_test.cc
    calibrate_cameras_test.cc
    fuse_depth_frames_test.cc
    point_kd_tree_test.cc
  DEPS handpose::calib handpose_testing_rig
  LABELS calib)

if(HANDPOSE_BUILD_TOOLS)
  # The calibrate tool run as a user would (tests/tools/run_command.*).
  handpose_add_test(NAME calibrate_tool_tests
    SOURCES calibrate_tool_test.cc ../tools/run_command.cc
    DEPS handpose::calib handpose_testing_rig
    LABELS "calib;tools")
  target_compile_definitions(calibrate_tool_tests PRIVATE HANDPOSE_TOOL_DIR="$<TARGET_FILE_DIR:calibrate>")
  add_dependencies(calibrate_tool_tests calibrate)
endif()
