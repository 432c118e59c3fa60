#include "handpose/model/write_ply.h"

#include <string>

#include "handpose/core/binary_file.h"
#include "handpose/core/error.h"
#include "handpose/core/file_io.h"

namespace handpose {

void WritePly(const std::filesystem::path& path, const Eigen::Matrix3Xf& positions, const Eigen::Matrix3Xi& triangles) {
  CheckInput(positions.allFinite(), path.string(), "mesh positions must be finite");
  CheckInput(triangles.size() == 0 || (triangles.minCoeff() >= 0 && triangles.maxCoeff() < positions.cols()),
             path.string(), "a triangle names a vertex that does not exist");
  std::string bytes = "ply\nformat binary_little_endian 1.0\ncomment written by handpose (units: mm)\nelement vertex " +
                      std::to_string(positions.cols()) + "\nproperty float x\nproperty float y\nproperty float z\n" +
                      "element face " + std::to_string(triangles.cols()) +
                      "\nproperty list uchar int vertex_indices\nend_header\n";
  BinaryWriter writer;
  for (Eigen::Index v = 0; v < positions.cols(); ++v) {
    for (int c = 0; c < 3; ++c) writer.Write<float>(positions(c, v));
  }
  for (Eigen::Index f = 0; f < triangles.cols(); ++f) {
    writer.Write<std::uint8_t>(3);
    for (int c = 0; c < 3; ++c) writer.Write<std::int32_t>(triangles(c, f));
  }
  WriteFileAtomically(path, bytes + writer.bytes());
}

}  // namespace handpose
