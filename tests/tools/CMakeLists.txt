# Tests that run the built tools as a user would, through their command lines.
handpose_add_test(NAME tool_tests
  SOURCES bad_input_tool_test.cc convnet_tool_test.cc evaluate_segmentation_tool_test.cc evaluate_tool_test.cc fit_dataset_tool_test.cc hand_model_tool_test.cc io_faults_tool_test.cc
          kill_resume_tool_test.cc label_hands_tool_test.cc long_jobs.cc fit_keypoints_tool_test.cc option_checks_tool_test.cc synth_tool_test.cc
          outputs_tool_test.cc track_tool_test.cc run_command.cc
  DEPS handpose::forest handpose::ik handpose::convnet nlohmann_json::nlohmann_json opencv_imgproc
  LABELS tools)
target_compile_definitions(tool_tests PRIVATE HANDPOSE_TOOL_DIR="$<TARGET_FILE_DIR:evaluate>")
add_dependencies(tool_tests calibrate convert-convnet evaluate fit-dataset fit-keypoints hand-model label-hands
                 make-hand-model segment synth track train-convnet train-forest)

# The long jobs as array jobs on a real one-node Slurm cluster (started by the suite as root; the tests
# skip where it cannot start). One test at a time holds the cluster.
handpose_add_test(NAME slurm_tests
  SOURCES slurm_tool_test.cc long_jobs.cc run_command.cc
  DEPS handpose::forest handpose::ik handpose::convnet nlohmann_json::nlohmann_json
  LABELS "tools;slurm"
  RESOURCE_LOCK slurm_cluster)
target_compile_definitions(slurm_tests PRIVATE HANDPOSE_TOOL_DIR="$<TARGET_FILE_DIR:evaluate>")
add_dependencies(slurm_tests evaluate fit-dataset synth train-forest)
