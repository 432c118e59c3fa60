handpose_add_test(NAME convnet_tests
  SOURCES
    convnet_model_file_test.cc
    gemm_test.cc
    inference_allocation_test.cc
    inference_engine_test.cc
    layers_test.cc
    network_architecture_test.cc
    network_pass_test.cc
    preprocess_test.cc
    sgd_momentum_test.cc
    train_convnet_test.cc
  DEPS handpose::convnet
  LABELS convnet)
# The same suite on the portable kernels (the AVX-512 ones are what runs above on machines that have it).
gtest_discover_tests(convnet_tests TEST_PREFIX "portable_kernels." DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS convnet ENVIRONMENT "HANDPOSE_DISABLE_AVX512=1")
