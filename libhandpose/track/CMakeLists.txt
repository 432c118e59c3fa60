set(track_sources
    src/convert_sensor_depth.cc
    src/depth_agreement.cc
    src/depth_agreement_scorer.cc
    src/depth_directory_source.cc
    src/draw_depth_agreement.cc
    src/draw_tracked_frame.cc
    src/find_hand_center.cc
    src/hand_tracker.cc
    src/keypoint_refiner.cc
    src/multi_hand_tracker.cc
    src/sample_hand_points.cc
    src/side_deciding_tracker.cc
    src/tracker_models.cc
    src/tracking_summary.cc)
set(track_private_deps opencv_imgproc handpose::render)
if(HANDPOSE_HAVE_OPENNI2)
  list(APPEND track_sources src/openni2_source.cc)
  list(APPEND track_private_deps PkgConfig::OPENNI2)
endif()

handpose_add_module(NAME track
  SOURCES ${track_sources}
  PUBLIC_DEPS handpose::forest handpose::convnet handpose::ik
  PRIVATE_DEPS ${track_private_deps})
if(HANDPOSE_HAVE_OPENNI2)
  target_compile_definitions(handpose_track PUBLIC HANDPOSE_HAVE_OPENNI2=1)
endif()
