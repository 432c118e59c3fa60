handpose_add_module(NAME model
  SOURCES
    src/generate_default_hand.cc
    src/hand_keypoints.cc
    src/hand_model.cc
    src/hand_model_file.cc
    src/hand_rig.cc
    src/hand_shape.cc
    src/hand_side.cc
    src/hand_shape_file.cc
    src/influence_limit_error.cc
    src/libhand_pose.cc
    src/linear_blend_skinning.cc
    src/check_gltf_structure.cc
    src/dataset_users.cc
    src/decimate_skinned_mesh.cc
    src/fit_keypoint_sequence.cc
    src/fit_keypoints.cc
    src/load_skinned_mesh.cc
    src/mirror_hand_model.cc
    src/mirror_pose_coefficients.cc
    src/nyu_keypoint_targets.cc
    src/pose_coefficients.cc
    src/pose_file.cc
    src/reduced_pose.cc
    src/scale_finger_lengths.cc
    src/skeleton.cc
    src/skinned_mesh.cc
    src/surface_nets.cc
    src/thicken_hand_mesh.cc
    src/write_ply.cc
  PUBLIC_DEPS handpose::core OpenMeshCore OpenMeshTools
  # opencv_core for LibHand pose files (cv::FileStorage)
  PRIVATE_DEPS assimp::assimp Ceres::ceres)
target_compile_definitions(handpose_model PRIVATE
    HANDPOSE_INSTALLED_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/handpose"
    HANDPOSE_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
