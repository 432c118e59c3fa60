handpose_add_module(NAME synth
  SOURCES
    src/pose_generator.cc
    src/render_color_frame.cc
    src/scene.cc
    src/sensor_model.cc
    src/synth_user.cc
    src/synthesize_dataset.cc
  PUBLIC_DEPS handpose::render
  PRIVATE_DEPS opencv_core opencv_imgproc)
