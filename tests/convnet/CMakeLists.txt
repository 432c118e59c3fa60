set(convnet_test_sources
    convnet_model_file_test.cc
    adam_test.cc
    crop_dataset_test.cc
    draw_heatmap_view_test.cc
    dropout_test.cc
    fit_heatmap_peak_test.cc
    gemm_test.cc
    heatmap_ensemble_test.cc
    inference_engine_test.cc
    layers_test.cc
    network_architecture_test.cc
    network_pass_test.cc
    palm_facing_test.cc
    peak_spread_weight_test.cc
    preprocess_test.cc
    sgd_momentum_test.cc
    train_convnet_test.cc)
# The TSan build's ParallelFor starts std::threads, which allocate: the allocation count is not its.
if(NOT HANDPOSE_TSAN)
  list(APPEND convnet_test_sources inference_allocation_test.cc)
endif()
handpose_add_test(NAME convnet_tests
  SOURCES ${convnet_test_sources}
  DEPS handpose::convnet handpose::testing_model
  LABELS convnet)
# The same suite on the portable kernels (the AVX-512 ones are what runs above on machines that have it).
gtest_discover_tests(convnet_tests TEST_PREFIX "portable_kernels." DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS convnet ENVIRONMENT "HANDPOSE_DISABLE_AVX512=1")

# Parity with PyTorch: needs the helper (benchmarks) and, at run time, /usr/bin/python3 with torch.
if(TARGET convnet_parity_dump)
  handpose_add_test(NAME convnet_pytorch_parity_test SOURCES pytorch_parity_test.cc LABELS convnet)
  target_compile_definitions(convnet_pytorch_parity_test PRIVATE
      HANDPOSE_PARITY_HELPER="$<TARGET_FILE:convnet_parity_dump>"
      HANDPOSE_PEER_SCRIPT="${PROJECT_SOURCE_DIR}/scripts/convnet_pytorch_peer.py")
  add_dependencies(convnet_pytorch_parity_test convnet_parity_dump)
endif()
