handpose_add_module(NAME render
  SOURCES
    src/depth_renderer.cc
    src/egl_context.cc
    src/render_thread.cc
    src/gl_program.cc
  PUBLIC_DEPS handpose::model
  PRIVATE_DEPS PkgConfig::EGL PkgConfig::GLESV2 opencv_core Threads::Threads)
