// Surface nets (Gibson 1998): extracts a closed triangle mesh from a signed distance function sampled
// on a regular grid. One vertex per grid cell that the surface crosses, at the mean of the crossings
// on the cell's edges; one quad (two triangles) per grid edge with a sign change. Simpler than
// marching cubes (no case tables) and its vertices are well spread, which suits decimation after.
#pragma once

#include <array>
#include <functional>
#include <vector>

#include <Eigen/Core>

namespace handpose {

struct SurfaceNetsMesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<std::array<int, 3>> triangles;  // counter-clockwise seen from outside (f > 0)
};

// Samples distance(p) (negative inside) on the grid origin + step * (i, j, k), 0 <= i < size.x()
// etc. The surface must not touch the grid's border.
SurfaceNetsMesh ExtractSurfaceNets(const std::function<float(const Eigen::Vector3f&)>& distance,
                                   const Eigen::Vector3f& origin, float step, const Eigen::Vector3i& size);

}  // namespace handpose
