handpose_add_test(NAME synth_tests
  SOURCES
    pose_generator_test.cc
    scene_test.cc
    render_color_frame_test.cc
    sensor_model_test.cc
    synthesize_dataset_test.cc
  DEPS handpose::synth handpose::testing_render
  LABELS synth)
