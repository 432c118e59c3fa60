#include "handpose/model/decimate_skinned_mesh.h"

#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModNormalFlippingT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>

#include <algorithm>
#include <limits>

#include "handpose/core/error.h"
#include "handpose/core/parallel_for.h"

namespace handpose {
namespace {

// Closest point on triangle (a, b, c) to p (Ericson, Real-Time Collision Detection, 5.1.5).
Eigen::Vector3f ClosestPointOnTriangle(const Eigen::Vector3f& p, const Eigen::Vector3f& a, const Eigen::Vector3f& b,
                                       const Eigen::Vector3f& c) {
  const Eigen::Vector3f ab = b - a, ac = c - a, ap = p - a;
  const float d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3f bp = p - b;
  const float d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const float vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  const Eigen::Vector3f cp = p - c;
  const float d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const float vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  const float va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const float denominator = 1.0f / (va + vb + vc);
  return a + ab * (vb * denominator) + ac * (vc * denominator);
}

}  // namespace

void DecimationOptions::Check() const {
  CheckInput(target_triangles >= 4, "DecimationOptions", "target_triangles must be at least 4");
  CheckInput(max_normal_deviation_degrees >= 0 && max_normal_deviation_degrees <= 180, "DecimationOptions",
             "max_normal_deviation_degrees must lie in [0, 180]");
}

std::vector<float> PointToMeshDistances(const Eigen::Matrix3Xf& points, const Eigen::Matrix3Xf& vertices,
                                        const Eigen::Matrix3Xi& triangles) {
  std::vector<float> distances(static_cast<std::size_t>(points.cols()));
  ParallelFor(0, points.cols(), [&](std::int64_t begin, std::int64_t end) {
    for (std::int64_t i = begin; i < end; ++i) {
      const Eigen::Vector3f p = points.col(i);
      float best = std::numeric_limits<float>::infinity();
      for (Eigen::Index t = 0; t < triangles.cols(); ++t) {
        const Eigen::Vector3f q = ClosestPointOnTriangle(p, vertices.col(triangles(0, t)), vertices.col(triangles(1, t)),
                                                         vertices.col(triangles(2, t)));
        best = std::min(best, (q - p).squaredNorm());
      }
      distances[static_cast<std::size_t>(i)] = std::sqrt(best);
    }
  });
  return distances;
}

SkinnedMesh DecimateSkinnedMesh(const SkinnedMesh& mesh, const DecimationOptions& options, DecimationReport* report) {
  options.Check();
  mesh.Check("DecimateSkinnedMesh");
  CheckInput(options.target_triangles < mesh.triangle_count(), "DecimateSkinnedMesh",
             "the mesh has " + std::to_string(mesh.triangle_count()) + " triangles, no more than the " +
                 std::to_string(options.target_triangles) + " asked for");
  TriangleMesh work = mesh.mesh;
  work.request_vertex_status();
  work.request_edge_status();
  work.request_face_status();
  work.request_face_normals();
  work.update_face_normals();
  // Remember each vertex's index in the input, to carry its weights over.
  OpenMesh::VPropHandleT<int> source_index;
  work.add_property(source_index);
  for (const auto vertex : work.vertices()) work.property(source_index, vertex) = vertex.idx();

  using Decimater = OpenMesh::Decimater::DecimaterT<TriangleMesh>;
  Decimater decimater(work);
  OpenMesh::Decimater::ModQuadricT<TriangleMesh>::Handle quadric;
  decimater.add(quadric);
  decimater.module(quadric).unset_max_err();
  OpenMesh::Decimater::ModNormalFlippingT<TriangleMesh>::Handle normal_flipping;
  if (options.max_normal_deviation_degrees > 0) {
    decimater.add(normal_flipping);
    decimater.module(normal_flipping).set_max_normal_deviation(options.max_normal_deviation_degrees);
  }
  if (!decimater.initialize()) throw Error("DecimateSkinnedMesh: OpenMesh's decimater could not be initialised");
  decimater.decimate_to_faces(0, static_cast<std::size_t>(options.target_triangles));
  work.garbage_collection();

  SkinnedMesh result;
  result.skeleton = mesh.skeleton;
  result.mesh.request_vertex_normals();
  result.mesh.request_face_normals();
  for (const auto vertex : work.vertices()) {
    result.mesh.add_vertex(work.point(vertex));
    result.influences.push_back(mesh.influences[static_cast<std::size_t>(work.property(source_index, vertex))]);
  }
  for (const auto face : work.faces()) {
    std::vector<TriangleMesh::VertexHandle> corners;
    for (const auto vertex : work.fv_range(face)) corners.push_back(TriangleMesh::VertexHandle(vertex.idx()));
    result.mesh.add_face(corners);
  }
  result.mesh.update_normals();
  result.source_face_count = result.triangle_count();
  result.Check("decimated mesh");

  if (report != nullptr) {
    report->triangles_before = mesh.triangle_count();
    report->triangles_after = result.triangle_count();
    report->vertices_before = mesh.vertex_count();
    report->vertices_after = result.vertex_count();
    const Eigen::Matrix3Xf before = RestPositions(mesh), after = RestPositions(result);
    const std::vector<float> forward = PointToMeshDistances(before, after, Triangles(result));
    const std::vector<float> backward = PointToMeshDistances(after, before, Triangles(mesh));
    double sum = 0;
    float largest = 0;
    for (const std::vector<float>* distances : {&forward, &backward}) {
      for (float d : *distances) {
        sum += d;
        largest = std::max(largest, d);
      }
    }
    report->max_error_mm = largest;
    report->mean_error_mm = sum / static_cast<double>(forward.size() + backward.size());
  }
  return result;
}

}  // namespace handpose
