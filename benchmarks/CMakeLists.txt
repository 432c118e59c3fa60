# Google Benchmark programs: speed is measured here, never in tests. docs/results.md records the
# figures with the machine, in each stage's section. Run: build/benchmarks/<name> [--benchmark_filter=...]
find_package(benchmark REQUIRED)

function(handpose_add_benchmark name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE handpose::handpose benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE HANDPOSE_SHARED_DATA_DIR="${HANDPOSE_SHARED_DATA_DIR}")
  handpose_set_warnings(${name})
endfunction()

handpose_add_benchmark(model_benchmark model_benchmark.cc)
handpose_add_benchmark(render_benchmark render_benchmark.cc)
handpose_add_benchmark(forest_benchmark forest_benchmark.cc)

# A plain program (not Google Benchmark): PSO, PrPSO and Nelder-Mead on the standard test functions of
# tests/testing/optim_test_functions.h; prints the table of docs/results.md, "Optimisers".
add_executable(optim_comparison optim_comparison.cc)
target_link_libraries(optim_comparison PRIVATE handpose::optim)
target_include_directories(optim_comparison PRIVATE ${PROJECT_SOURCE_DIR}/tests)
handpose_set_warnings(optim_comparison)
handpose_add_benchmark(convnet_benchmark convnet_benchmark.cc)
handpose_add_benchmark(ik_benchmark ik_benchmark.cc)

# A plain program: jitter against lag of the IK's Kalman filter on a synthetic track (docs/results.md,
# "Inverse kinematics").
add_executable(ik_filter_comparison ik_filter_comparison.cc)
target_link_libraries(ik_filter_comparison PRIVATE handpose::ik)
handpose_set_warnings(ik_filter_comparison)

# A plain program for scripts/convnet_pytorch_peer.py: our outputs and gradients on a fixed batch
# (parity with PyTorch), and our timings of the same network.
add_executable(convnet_parity_dump convnet_parity_dump.cc)
target_link_libraries(convnet_parity_dump PRIVATE handpose::convnet nlohmann_json::nlohmann_json)
handpose_set_warnings(convnet_parity_dump)
handpose_add_benchmark(track_benchmark track_benchmark.cc)
