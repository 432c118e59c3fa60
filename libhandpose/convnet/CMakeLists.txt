handpose_add_module(NAME convnet
  SOURCES
    src/conv2d.cc
    src/fully_connected.cc
    src/gemm.cc
    src/inference_engine.cc
    src/matrix_vector.cc
    src/max_pool.cc
    src/network_architecture.cc
    src/network_parameters.cc
    src/network_pass.cc
    src/sgd_momentum.cc
  PUBLIC_DEPS handpose::core Eigen3::Eigen
  PRIVATE_DEPS opencv_imgproc)
