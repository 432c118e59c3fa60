handpose_add_module(NAME convnet
  SOURCES
    src/augment_crop.cc
    src/conv2d.cc
    src/conv_head.cc
    src/convnet_model_file.cc
    src/draw_heatmap_view.cc
    src/dropout.cc
    src/evaluate_heatmaps.cc
    src/fit_heatmap_peak.cc
    src/fully_connected.cc
    src/gemm.cc
    src/hand_crop.cc
    src/heatmap_ensemble.cc
    src/heatmap_targets.cc
    src/inference_engine.cc
    src/int8_rows.cc
    src/learning_rate_schedule.cc
    src/load_crop_dataset.cc
    src/make_convnet_model.cc
    src/matrix_vector.cc
    src/max_pool.cc
    src/network_architecture.cc
    src/network_parameters.cc
    src/network_pass.cc
    src/palm_facing.cc
    src/peak_spread_weight.cc
    src/preprocess_hand.cc
    src/preprocess_options.cc
    src/sgd_momentum.cc
    src/adam.cc
    src/train_convnet.cc
    src/training_curve.cc
    src/upsample_bilinear.cc
    src/weight_precision.cc
  PUBLIC_DEPS handpose::core Eigen3::Eigen
  PRIVATE_DEPS opencv_imgproc Threads::Threads Ceres::ceres)
