// The command-line flags of forest inference and of the hand-mask clean-up, shared by the tools that
// segment (segment, evaluate segmentation, track), so that each flag has one name and one meaning.
#pragma once

#include <CLI/CLI.hpp>

#include "handpose/forest/clean_hand_mask.h"
#include "handpose/forest/decision_forest.h"

namespace handpose {

// --stride, --early-exit-trees, --early-exit-probability, --refine-boundaries, --refine-stride.
void AddForestInferenceOptions(CLI::App& app, ForestInferenceOptions& options);

// --threshold, --median, --flood-threshold, --flood-step, --flood-max-steps.
void AddHandMaskOptions(CLI::App& app, HandMaskOptions& options);

}  // namespace handpose
