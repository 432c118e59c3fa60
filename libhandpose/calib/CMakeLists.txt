handpose_add_module(NAME calib
  SOURCES
    src/absolute_orientation.cc
    src/align_point_clouds.cc
    src/calibrate_cameras.cc
    src/estimate_normals.cc
    src/fuse_depth_frames.cc
    src/pivot_rig_pose.cc
    src/point_kd_tree.cc
  PUBLIC_DEPS handpose::core Eigen3::Eigen opencv_core)
