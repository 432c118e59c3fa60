// Writes a triangle mesh as a binary little-endian PLY file (float vertices, int32 faces), atomically.
// Any mesh viewer (MeshLab, Blender) opens it.
#pragma once

#include <filesystem>

#include <Eigen/Core>

namespace handpose {

void WritePly(const std::filesystem::path& path, const Eigen::Matrix3Xf& positions, const Eigen::Matrix3Xi& triangles);

}  // namespace handpose
