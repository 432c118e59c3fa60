// The hand model handpose makes itself, so that everything runs on a machine without LibHand's
// files. It has LibHand's skeleton — the same 22 joints, names, hierarchy and joint frames (rounded;
// LibHand by Marin Saric, CC BY 3.0), so the 42 coefficients, the rig and the 36 NYU keypoints and
// spheres mean the same — and an original mesh built around it:
//  1. the hand as a signed distance field: tapered capsules along every finger segment (radii from
//     the NYU bounding spheres), a flattened palm blended smoothly (polynomial smooth-min) with the
//     metacarpals, the thumb's base and a forearm stub;
//  2. surface nets on a fine grid give a closed mesh;
//  3. each vertex is weighted to the bones near it (inverse distance to the bone segments, among
//     bones within a few millimetres of the nearest, at most 4), smooth across joints without
//     bleeding into the neighbouring finger;
//  4. quadric decimation (decimate_skinned_mesh.h) to the paper's face count.
// The per-user scale of the rig scales it like any other model.
#pragma once

#include "handpose/model/hand_model.h"

namespace handpose {

struct DefaultHandOptions {
  // Grid step of the distance field (mm): finer gives a smoother surface before decimation.
  double voxel_mm = 0.8;
  // Triangles after decimation (the paper's decimated LibHand has 3,381 faces).
  int target_triangles = 3381;
  // Bones whose segment lies within this distance (mm) of a vertex's nearest bone also weight it.
  double weight_falloff_mm = 6.0;
  // Influences a vertex keeps (the GPU skinning takes 4).
  int max_influences = 4;

  void Check() const;
};

HandModel GenerateDefaultHand(const DefaultHandOptions& options = {});

}  // namespace handpose
