// Renders the skinned hand model as metric depth on the GPU (OpenGL ES 3.2 through EGL): skinning in
// the vertex shader (the strongest 4 influences a vertex, renormalised; influence_limit_error.h
// measures what that moves), bone matrices of every pose in a float texture, a
// perspective projection with the sensor's intrinsics, and z in millimetres written to a 32-bit float
// target (0 where there is no hand). Many poses go into one framebuffer in one instanced draw: pose k
// fills tile k of a grid, each tile showing a region of interest of the camera image at a chosen
// resolution, which is how the fitting stage scores a whole swarm at once. One pose at the camera's
// full resolution is the special case of one tile.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core/mat.hpp>

#include "handpose/core/camera.h"
#include "handpose/model/hand_model.h"
#include "handpose/render/egl_context.h"

namespace handpose {

// Influences a vertex keeps in the mesh drawn (the strongest, renormalised: LimitInfluences).
inline constexpr int kRendererInfluences = 4;

// Where the mesh is skinned. On a real GPU the vertex shader does it (kGpu). On llvmpipe the vertex
// shader runs on the CPU anyway, and its 16 texel fetches a vertex cost more than skinning every pose
// on all cores with the packed CPU skinning and uploading the vertices (kCpu); kAuto picks kCpu for
// software renderers. Both draw the same 4-influence mesh, so they give the same depth.
enum class SkinningPath { kAuto, kGpu, kCpu };

// Where ScoreTiles sums the data term. On a real GPU a compute shader reduces every tile and one
// float a tile is read back (kGpu). On llvmpipe that shader runs on the CPU through emulated texel
// fetches and took ~40 % of a fit's CPU time; reading the tiles back and summing them in C++ against
// the observed depth resampled once to tile resolution is several times cheaper (kCpu); kAuto picks
// kCpu for software renderers. Both score the same pixels, equal up to float rounding of the sums.
enum class ScoringPath { kAuto, kGpu, kCpu };

struct DepthRendererOptions {
  // Most poses one RenderTiles call takes.
  int max_poses = 64;
  // Near and far planes (mm). With a 32-bit float depth buffer the ordering precision is far below a
  // millimetre over 200-2000 mm; the depth written out is the exact interpolated z, not the buffer.
  float near_mm = 50;
  float far_mm = 5000;
  SkinningPath skinning = SkinningPath::kAuto;
  ScoringPath scoring = ScoringPath::kAuto;
  // Triangles of the mesh drawn; 0 draws the model's own. A swarm's 64x64 tiles see a hand at ~4 mm
  // a pixel, where a 1,000-triangle decimation (0.3 mm mean surface error for the default hand)
  // looks the same and renders ~2.7x faster on llvmpipe (docs/results.md, "Depth renderer").
  int triangles = 0;
  // Joints whose triangles are not drawn: a triangle whose three vertices all follow one of these
  // most strongly is left out. Fitting hides the forearm stub ("carpals") this way, since the
  // observed hand it is compared with ends at the wrist.
  std::vector<std::string> hidden_joints;

  void Check() const;
};

// Options for whole frames: one pose at a time, near and far planes that hold a room (50-10,000 mm).
DepthRendererOptions FullFrameRendererOptions();

// What every tile shows: a region of the camera image (pixels of the full image, x, y, width,
// height), scaled to tile_width x tile_height. Tiles are laid out tiles_per_row to a row. Pose k of a
// RenderTiles call fills tile first_tile + k of a grid of tile_count tiles: a batch split between
// render threads draws each pose in the tile (and so with the arithmetic) it would have had in one
// call for the whole batch, which keeps the scores independent of the number of threads.
struct TileLayout {
  CameraIntrinsics camera;
  // Pose of the model frame's camera relative to this camera: x_this = camera_from_model * x.
  Eigen::Isometry3d camera_from_model = Eigen::Isometry3d::Identity();
  cv::Rect region;  // empty: the whole image
  int tile_width = 0;   // 0: region width
  int tile_height = 0;  // 0: region height
  int tiles_per_row = 8;
  int first_tile = 0;
  int tile_count = 0;  // 0: first_tile + the number of poses

  void Check() const;
};

class DepthRenderer {
 public:
  // The context must be current on this thread whenever the renderer is used.
  DepthRenderer(const EglContext& context, const HandModel& model, const DepthRendererOptions& options = {});
  ~DepthRenderer();
  DepthRenderer(const DepthRenderer&) = delete;
  DepthRenderer& operator=(const DepthRenderer&) = delete;

  // Draws another model of the same mesh from now on: the same vertices, triangles and joints in other
  // places (a user's finger lengths and thickness: hand_shape.h). One vertex upload; the programs and
  // framebuffers stay. Needs a renderer that draws the model's own triangles (triangles 0); the model
  // must outlive the renderer, as the constructor's does.
  void SetModel(const HandModel& model);

  // One pose at the camera's full resolution: CV_32FC1 depth in mm, 0 = no hand.
  cv::Mat Render(const PoseCoefficients& pose, double scale, const CameraIntrinsics& camera);

  // Poses into tiles; the result stays on the GPU until ReadTiles.
  void RenderTiles(std::span<const PoseCoefficients> poses, double scale, const TileLayout& layout);
  // The observed depth the tiles are scored against (paper section 4, the data term): a CV_16UC1
  // (mm, 0 = no reading) or CV_32FC1 image of the camera's size, uploaded once a frame.
  void SetObservedDepth(const cv::Mat& depth);
  // Delta_k = sum over the pixels of tile k of min(|observed - rendered|, clamp_mm), computed and
  // reduced on the GPU after RenderTiles; only one float a tile is read back. A negative observed
  // value -d marks a surface at depth d that is not the hand: there a pixel costs clamp_mm if the
  // model is rendered in front of d and nothing otherwise (hidden behind it). An observed 0 (no
  // reading: shadows, dropouts) costs nothing: it says neither that the hand is there nor that it is not. The observed value of a
  // tile pixel is the observed image's pixel nearest to its centre (tiles coarser than the region
  // skip pixels rather than average them: depth averages across edges are not depths).
  std::vector<float> ScoreTiles(float clamp_mm);

  // The skinning and scoring paths in use (kGpu or kCpu).
  SkinningPath skinning() const;
  ScoringPath scoring() const;

  // Waits until the GPU has finished the last RenderTiles (for timing; reading back waits anyway).
  void Finish() const;
  // The same, into scores (resized to the poses of the last RenderTiles): no allocation once it
  // has the size.
  void ScoreTiles(float clamp_mm, std::vector<float>& scores);

  // The framebuffer of the last RenderTiles: CV_32FC1, tiles_per_row * tile_width wide; image rows
  // top-down. For tests and pictures; the fitting stage reduces on the GPU instead.
  cv::Mat ReadTiles() const;
  // The tile of pose k of the last RenderTiles in a ReadTiles result.
  cv::Mat Tile(const cv::Mat& tiles, int k) const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace handpose
