#include "handpose/model/thicken_hand_mesh.h"

#include <cmath>

#include "handpose/core/error.h"

namespace handpose {

HandModel ThickenHandMesh(const HandModel& model, double offset_mm) {
  CheckInput(std::isfinite(offset_mm) && std::abs(offset_mm) < 10, "ThickenHandMesh", "offset_mm must lie in (-10, 10)");
  SkinnedMesh mesh = model.mesh();
  TriangleMesh& surface = mesh.mesh;
  if (!surface.has_vertex_normals()) surface.request_vertex_normals();
  if (!surface.has_face_normals()) surface.request_face_normals();
  surface.update_normals();
  const auto offset = static_cast<float>(offset_mm);
  // New positions from the original normals, then the normals of the new surface.
  std::vector<TriangleMesh::Point> moved;
  moved.reserve(surface.n_vertices());
  for (const auto vertex : surface.vertices()) moved.push_back(surface.point(vertex) + offset * surface.normal(vertex));
  for (const auto vertex : surface.vertices()) surface.set_point(vertex, moved[static_cast<std::size_t>(vertex.idx())]);
  surface.update_normals();
  return HandModel(std::move(mesh), model.keypoints(), model.source(), model.side());
}

}  // namespace handpose
