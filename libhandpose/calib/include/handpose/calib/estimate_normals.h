// Surface normals of a point cloud from its neighbourhoods, for point-to-plane ICP.
//
// The normal of a point is the eigenvector of the smallest eigenvalue of the covariance of its k
// nearest neighbours (the point included), oriented towards the camera at the origin of the cloud's
// frame (n . p < 0), which is where a depth camera's cloud was seen from.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "handpose/calib/point_kd_tree.h"

namespace handpose {

// One unit normal per point of tree.points(); k >= 3 neighbours; num_threads 0 = all cores.
std::vector<Eigen::Vector3d> EstimateNormals(const PointKdTree& tree, int k = 10, int num_threads = 0);

}  // namespace handpose
