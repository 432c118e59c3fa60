// handpose's own hand model file (.hand): a versioned binary file (core/binary_file.h, kind
// "hand-model") holding the skinned mesh in millimetres, the skeleton, every vertex's influences and
// the placed keypoints with their spheres — everything LoadHandModel needs, with nothing left to
// interpret (units, bind shapes, mirrors are resolved). Written by make-hand-model and
// `hand-model decimate`; docs/formats.md has the layout.
#pragma once

#include <filesystem>

#include "handpose/model/hand_model.h"

namespace handpose {

inline constexpr int kHandModelFileVersion = 1;

// Files hold right hands: a left hand's model (MirrorHandModel) is an Error, and is made on loading.
void WriteHandModelFile(const std::filesystem::path& path, const HandModel& model);
HandModel ReadHandModelFile(const std::filesystem::path& path);

}  // namespace handpose
