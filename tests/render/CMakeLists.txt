handpose_add_test(NAME render_tests
  SOURCES
    depth_renderer_test.cc
    egl_context_test.cc
    render_thread_test.cc
  DEPS handpose::render handpose::testing_render
  LABELS render)
