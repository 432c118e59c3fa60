handpose_add_module(NAME core
  SOURCES
    src/binary_file.cc
    src/camera.cc
    src/camera_file.cc
    src/json_error_text.cc
    src/printable_text.cc
    src/camera_presets.cc
    src/dataset_layout.cc
    src/depth_image.cc
    src/draw_depth_preview.cc
    src/depth_png.cc
    src/error.cc
    src/file_io.cc
    src/find_model_file.cc
    src/joints_text.cc
    src/mat_file.cc
    src/nyu_dataset.cc
    src/nyu_joints.cc
    src/nyu_mat_files.cc
    src/parallel_for.cc
    src/png_io.cc
    src/point_cloud.cc
    src/progress.cc
    src/random.cc
  PUBLIC_DEPS Eigen3::Eigen opencv_core nlohmann_json::nlohmann_json
  PRIVATE_DEPS opencv_imgproc TBB::tbb PNG::PNG ZLIB::ZLIB PkgConfig::MATIO Threads::Threads)
target_compile_definitions(handpose_core PRIVATE
    HANDPOSE_INSTALLED_MODEL_DIR="${CMAKE_INSTALL_FULL_DATADIR}/handpose/models"
    HANDPOSE_SOURCE_MODEL_DIR="${PROJECT_SOURCE_DIR}/data/models")
# ThreadSanitizer cannot see inside Debian's uninstrumented TBB: that build runs ParallelFor on
# std::threads (parallel_for.cc).
if(HANDPOSE_TSAN)
  target_compile_definitions(handpose_core PRIVATE HANDPOSE_PARALLEL_STD_THREADS)
endif()
