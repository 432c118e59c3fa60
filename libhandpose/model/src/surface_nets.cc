#include "handpose/model/surface_nets.h"

#include "handpose/core/error.h"
#include "handpose/core/parallel_for.h"

namespace handpose {

SurfaceNetsMesh ExtractSurfaceNets(const std::function<float(const Eigen::Vector3f&)>& distance,
                                   const Eigen::Vector3f& origin, float step, const Eigen::Vector3i& size) {
  CheckInput(step > 0 && size.minCoeff() >= 2, "ExtractSurfaceNets", "the grid needs a positive step and 2+ samples a side");
  const int nx = size.x(), ny = size.y(), nz = size.z();
  const auto index = [&](int i, int j, int k) { return (static_cast<std::size_t>(k) * ny + j) * nx + i; };
  std::vector<float> field(static_cast<std::size_t>(nx) * ny * nz);
  ParallelFor(0, nz, [&](std::int64_t begin, std::int64_t end) {
    for (auto k = static_cast<int>(begin); k < end; ++k) {
      for (int j = 0; j < ny; ++j) {
        for (int i = 0; i < nx; ++i) field[index(i, j, k)] = distance(origin + step * Eigen::Vector3f(i, j, k));
      }
    }
  });

  // One vertex per cell (min corner i, j, k) that the surface crosses.
  SurfaceNetsMesh mesh;
  std::vector<int> cell_vertex(field.size(), -1);
  static constexpr int kCorner[8][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}};
  static constexpr int kEdge[12][2] = {{0, 1}, {2, 3}, {4, 5}, {6, 7}, {0, 2}, {1, 3}, {4, 6}, {5, 7}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
  for (int k = 0; k + 1 < nz; ++k) {
    for (int j = 0; j + 1 < ny; ++j) {
      for (int i = 0; i + 1 < nx; ++i) {
        float value[8];
        int inside = 0;
        for (int c = 0; c < 8; ++c) {
          value[c] = field[index(i + kCorner[c][0], j + kCorner[c][1], k + kCorner[c][2])];
          inside += value[c] < 0;
        }
        if (inside == 0 || inside == 8) continue;
        Eigen::Vector3f sum = Eigen::Vector3f::Zero();
        int crossings = 0;
        for (const auto& edge : kEdge) {
          const float a = value[edge[0]], b = value[edge[1]];
          if ((a < 0) == (b < 0)) continue;
          const float t = a / (a - b);
          const Eigen::Vector3f pa(kCorner[edge[0]][0], kCorner[edge[0]][1], kCorner[edge[0]][2]);
          const Eigen::Vector3f pb(kCorner[edge[1]][0], kCorner[edge[1]][1], kCorner[edge[1]][2]);
          sum += pa + t * (pb - pa);
          ++crossings;
        }
        cell_vertex[index(i, j, k)] = static_cast<int>(mesh.vertices.size());
        mesh.vertices.push_back(origin + step * (Eigen::Vector3f(i, j, k) + sum / static_cast<float>(crossings)));
      }
    }
  }

  // One quad per grid edge with a sign change, joining the four cells around the edge.
  const auto emit = [&](int a, int b, int c, int d, bool flip) {
    if (a < 0 || b < 0 || c < 0 || d < 0) return;
    if (flip) {
      mesh.triangles.push_back({a, c, b});
      mesh.triangles.push_back({a, d, c});
    } else {
      mesh.triangles.push_back({a, b, c});
      mesh.triangles.push_back({a, c, d});
    }
  };
  const auto cell = [&](int i, int j, int k) {
    if (i < 0 || j < 0 || k < 0 || i + 1 >= nx || j + 1 >= ny || k + 1 >= nz) return -1;
    return cell_vertex[index(i, j, k)];
  };
  for (int k = 0; k < nz; ++k) {
    for (int j = 0; j < ny; ++j) {
      for (int i = 0; i < nx; ++i) {
        const bool here = field[index(i, j, k)] < 0;
        if (i + 1 < nx && here != (field[index(i + 1, j, k)] < 0)) {
          emit(cell(i, j - 1, k - 1), cell(i, j, k - 1), cell(i, j, k), cell(i, j - 1, k), !here);
        }
        if (j + 1 < ny && here != (field[index(i, j + 1, k)] < 0)) {
          emit(cell(i - 1, j, k - 1), cell(i - 1, j, k), cell(i, j, k), cell(i, j, k - 1), !here);
        }
        if (k + 1 < nz && here != (field[index(i, j, k + 1)] < 0)) {
          emit(cell(i - 1, j - 1, k), cell(i, j - 1, k), cell(i, j, k), cell(i - 1, j, k), !here);
        }
      }
    }
  }
  return mesh;
}

}  // namespace handpose
