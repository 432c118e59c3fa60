#include "handpose/render/depth_renderer.h"

#include <GLES3/gl32.h>

#include <algorithm>
#include <cmath>

#include <opencv2/core.hpp>

#include "gl_program.h"
#include "handpose/core/error.h"
#include "handpose/core/parallel_for.h"
#include "handpose/model/decimate_skinned_mesh.h"

namespace handpose {
namespace {

constexpr int kInfluences = kRendererInfluences;
// Floats a vertex: position, then the joints and weights of its influences.
constexpr int kVertexFloats = 3 + 2 * kInfluences;

// Window coordinates of a camera-frame point in tile (col, row):
//   window_x = (fx x / z + cx + 0.5 - region.x) * sx + col * tile_width   (pixel centres at integers)
// written in clip space (multiplied by w = z). GL's window y grows upwards and its first row is read
// back first, so window y = image v keeps image rows top-down in the read-back buffer.
const char* kVertexShader = R"(
precision highp float;
precision highp int;
layout(location = 0) in vec3 position;
layout(location = 1) in vec4 joints;
layout(location = 2) in vec4 weights;
uniform highp sampler2D bones;      // texel (4 j + c, pose): column c of joint j's skinning matrix
uniform mat4 camera_from_model;
uniform vec4 intrinsics;            // fx, fy, cx, cy
uniform vec4 region;                // x, y, width, height (pixels of the camera image)
uniform vec2 tile_size;             // pixels
uniform vec2 framebuffer_size;      // pixels
uniform int tiles_per_row;
uniform int first_tile;
uniform vec2 near_far;              // mm
out float depth_mm;
flat out vec4 tile_rectangle;       // window x0, y0, x1, y1 of this pose's tile

mat4 Bone(int pose, int joint) {
  return mat4(texelFetch(bones, ivec2(4 * joint + 0, pose), 0), texelFetch(bones, ivec2(4 * joint + 1, pose), 0),
              texelFetch(bones, ivec2(4 * joint + 2, pose), 0), texelFetch(bones, ivec2(4 * joint + 3, pose), 0));
}

#ifdef CPU_SKINNED
layout(std430, binding = 1) readonly buffer Skinned { float skinned[]; };  // 3 floats a vertex, pose after pose
uniform int vertex_count;
#endif

void main() {
  int pose = gl_InstanceID;
#ifdef CPU_SKINNED
  int base = 3 * (pose * vertex_count + gl_VertexID);
  vec4 p = camera_from_model * vec4(skinned[base], skinned[base + 1], skinned[base + 2], 1.0);
#else
  mat4 skin = weights.x * Bone(pose, int(joints.x)) + weights.y * Bone(pose, int(joints.y)) +
              weights.z * Bone(pose, int(joints.z)) + weights.w * Bone(pose, int(joints.w));
  vec4 p = camera_from_model * (skin * vec4(position, 1.0));
#endif
  float z = p.z;
  vec2 scale = tile_size / region.zw;
  int tile_index = first_tile + pose;
  vec2 tile = vec2(float(tile_index % tiles_per_row), float(tile_index / tiles_per_row)) * tile_size;
  vec2 window_times_z = (vec2(intrinsics.x * p.x, intrinsics.y * p.y) + (intrinsics.zw + 0.5 - region.xy) * z) * scale + tile * z;
  float n = near_far.x, f = near_far.y;
  gl_Position = vec4(2.0 * window_times_z / framebuffer_size - z, ((f + n) * z - 2.0 * f * n) / (f - n), z);
  depth_mm = z;
  tile_rectangle = vec4(tile, tile + tile_size);
}
)";

const char* kFragmentShader = R"(#version 320 es
precision highp float;
in float depth_mm;
flat in vec4 tile_rectangle;
layout(location = 0) out float depth;
void main() {
  // A triangle reaching past its tile's edge must not draw into the neighbour.
  if (gl_FragCoord.x < tile_rectangle.x || gl_FragCoord.y < tile_rectangle.y ||
      gl_FragCoord.x >= tile_rectangle.z || gl_FragCoord.y >= tile_rectangle.w) discard;
  depth = depth_mm;
}
)";

// One work group a tile: each invocation sums a strided share of the tile's pixels, then the group
// reduces in shared memory (a fixed order, so a GPU gives the same sum every time).
const char* kScoreShader = R"(
precision highp float;
precision highp int;
layout(local_size_x = GROUP_SIZE) in;
uniform highp sampler2D rendered;   // the tile framebuffer (window rows = image rows)
uniform highp sampler2D observed;   // the camera image, mm
uniform vec4 region;
uniform vec2 tile_size;
uniform int tiles_per_row;
uniform int first_tile;
uniform float clamp_mm;
layout(std430, binding = 0) writeonly buffer Scores { float score[]; };
shared float partial[GROUP_SIZE];
void main() {
  int tile = first_tile + int(gl_WorkGroupID.x);
  ivec2 origin = ivec2(tile % tiles_per_row, tile / tiles_per_row) * ivec2(tile_size);
  int width = int(tile_size.x), pixels = int(tile_size.x * tile_size.y);
  vec2 to_image = region.zw / tile_size;
  ivec2 image_size = textureSize(observed, 0);
  float sum = 0.0;
  for (int i = int(gl_LocalInvocationID.x); i < pixels; i += GROUP_SIZE) {
    ivec2 p = ivec2(i % width, i / width);
    float r = texelFetch(rendered, origin + p, 0).r;
    ivec2 q = ivec2(floor(region.xy + (vec2(p) + 0.5) * to_image));
    float o = (q.x >= 0 && q.y >= 0 && q.x < image_size.x && q.y < image_size.y) ? texelFetch(observed, q, 0).r : 0.0;
    // o < 0 marks a surface at depth -o that is not the hand: a model behind it is hidden, one in
    // front of it would have been seen there. o == 0: no reading, no evidence either way.
    sum += o < 0.0 ? ((r > 0.0 && r < -o) ? clamp_mm : 0.0) : (o > 0.0 ? min(abs(o - r), clamp_mm) : 0.0);
  }
  partial[gl_LocalInvocationID.x] = sum;
  barrier();
  for (uint stride = uint(GROUP_SIZE / 2); stride > 0u; stride >>= 1u) {
    if (gl_LocalInvocationID.x < stride) partial[gl_LocalInvocationID.x] += partial[gl_LocalInvocationID.x + stride];
    barrier();
  }
  if (gl_LocalInvocationID.x == 0u) score[gl_WorkGroupID.x] = partial[0];
}
)";

// The observed value of every tile pixel: the observed image's pixel nearest to the pixel's centre
// (the score shader's mapping, in the same float arithmetic), 0 outside the image.
void ResampleObservedTile(const cv::Mat& observed, const cv::Rect& region, int tile_width, int tile_height,
                          std::vector<float>& tile) {
  tile.assign(static_cast<std::size_t>(tile_width) * tile_height, 0.0f);
  const float to_image_x = static_cast<float>(region.width) / static_cast<float>(tile_width);
  const float to_image_y = static_cast<float>(region.height) / static_cast<float>(tile_height);
  for (int y = 0; y < tile_height; ++y) {
    const int v = static_cast<int>(std::floor(static_cast<float>(region.y) + (static_cast<float>(y) + 0.5f) * to_image_y));
    if (v < 0 || v >= observed.rows) continue;
    const float* row = observed.ptr<float>(v);
    for (int x = 0; x < tile_width; ++x) {
      const int u = static_cast<int>(std::floor(static_cast<float>(region.x) + (static_cast<float>(x) + 0.5f) * to_image_x));
      if (u >= 0 && u < observed.cols) tile[static_cast<std::size_t>(y) * tile_width + x] = row[u];
    }
  }
}

}  // namespace

DepthRendererOptions FullFrameRendererOptions() {
  DepthRendererOptions options;
  options.max_poses = 1;
  options.near_mm = 50;
  options.far_mm = 10000;
  return options;
}

void DepthRendererOptions::Check() const {
  CheckInput(max_poses >= 1 && max_poses <= 4096, "DepthRendererOptions", "max_poses must lie in [1, 4096]");
  CheckInput(near_mm > 0 && far_mm > near_mm, "DepthRendererOptions", "need 0 < near_mm < far_mm");
  CheckInput(triangles == 0 || triangles >= 100, "DepthRendererOptions", "triangles must be 0 (all) or at least 100");
}

void TileLayout::Check() const {
  camera.Check();
  CheckInput(tiles_per_row >= 1, "TileLayout", "tiles_per_row must be >= 1");
  CheckInput(tile_width >= 0 && tile_height >= 0, "TileLayout", "tile sizes must be >= 0");
  CheckInput(region.width >= 0 && region.height >= 0, "TileLayout", "the region must have a non-negative size");
  CheckInput(first_tile >= 0 && tile_count >= 0, "TileLayout", "first_tile and tile_count must be >= 0");
}

struct DepthRenderer::State {
  const EglContext* context = nullptr;
  const HandModel* model = nullptr;
  DepthRendererOptions options;
  GLuint program = 0;
  GLuint vertex_array = 0;
  GLuint buffers[2] = {0, 0};  // vertices (position, joints, weights), triangle indices
  GLsizei index_count = 0;
  GLuint bone_texture = 0;
  GLuint framebuffer = 0;
  GLuint color = 0;  // R32F texture: the compute shader reads it
  GLuint depth = 0;
  GLuint score_program = 0;
  GLuint observed = 0;
  int observed_width = 0;
  int observed_height = 0;
  GLuint scores = 0;
  cv::Rect region;
  int framebuffer_width = 0;
  int framebuffer_height = 0;
  int joint_count = 0;
  // The last layout, for ReadTiles and Tile.
  int tile_width = 0;
  int tile_height = 0;
  int tiles_per_row = 1;
  int first_tile = 0;
  int tiles_used = 0;  // poses of the last RenderTiles
  std::vector<float> bone_data;
  std::vector<RigidTransform<double>> joints;
  std::vector<SkinningMatrix> skinning;
  // The CPU skinning path: the 4-influence model, per-pose workspaces and the vertex buffer.
  bool cpu_skinning = false;
  std::unique_ptr<HandModel> limited;
  int vertex_count = 0;
  // The triangles drawn (of the 4-influence mesh), and whether they are a decimation of the model's.
  Eigen::Matrix3Xi triangles;
  bool decimated = false;
  std::vector<float> skinned;
  GLuint skinned_buffer = 0;
  // The CPU scoring path: the observed depth, its tile-resolution resampling for the current
  // region and tile size, and the read-back rows of the tile grid.
  bool cpu_scoring = false;
  bool have_observed = false;
  cv::Mat observed_image;
  std::vector<float> observed_tile;
  cv::Rect observed_tile_region;
  cv::Size observed_tile_size;
  std::vector<float> readback;
  bool read_red = false;  // the GL reads float targets back as GL_RED (else RGBA)

  // The vertex buffer (position, joints and weights of the strongest 4 influences a vertex) of
  // `limited`, the 4-influence mesh of `model`, into buffers[0], which must be bound as the array
  // buffer; the CPU skinning path keeps limited as a model of its own.
  void UploadVertices(const SkinnedMesh& limited_mesh, const HandModel& hand) {
    model = &hand;
    limited = std::make_unique<HandModel>(limited_mesh, hand.keypoints(), hand.source(), hand.side());
    const Eigen::Matrix3Xf rest = RestPositions(limited_mesh);
    std::vector<float> vertices;
    vertices.reserve(static_cast<std::size_t>(rest.cols()) * kVertexFloats);
    for (Eigen::Index v = 0; v < rest.cols(); ++v) {
      for (int c = 0; c < 3; ++c) vertices.push_back(rest(c, v));
      const auto& influences = limited_mesh.influences[static_cast<std::size_t>(v)];
      for (int i = 0; i < kInfluences; ++i) {
        vertices.push_back(i < static_cast<int>(influences.size()) ? static_cast<float>(influences[static_cast<std::size_t>(i)].joint) : 0.0f);
      }
      for (int i = 0; i < kInfluences; ++i) {
        vertices.push_back(i < static_cast<int>(influences.size()) ? influences[static_cast<std::size_t>(i)].weight : 0.0f);
      }
    }
    glBindBuffer(GL_ARRAY_BUFFER, buffers[0]);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(float)), vertices.data(), GL_STATIC_DRAW);
  }

  // ScoreTiles on the CPU (ScoringPath::kCpu): the rows of the grid holding the last RenderTiles'
  // tiles read back at once, each tile summed in row order against the resampled observed depth.
  void ScoreOnCpu(float clamp_mm, std::vector<float>& scores) {
    if (observed_tile_size != cv::Size(tile_width, tile_height) || observed_tile_region != region) {
      ResampleObservedTile(observed_image, region, tile_width, tile_height, observed_tile);
      observed_tile_size = cv::Size(tile_width, tile_height);
      observed_tile_region = region;
  }
  // The rows of the grid that hold this call's tiles, read back at once.
  const int first_row = first_tile / tiles_per_row;
  const int last_row = (first_tile + tiles_used - 1) / tiles_per_row;
  const int y0 = first_row * tile_height;
  const int rows = (last_row - first_row + 1) * tile_height;
  const int channels = read_red ? 1 : 4;
  readback.resize(static_cast<std::size_t>(framebuffer_width) * rows * channels);
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glReadPixels(0, y0, framebuffer_width, rows, read_red ? GL_RED : GL_RGBA, GL_FLOAT, readback.data());
  gl::CheckGl("reading the tiles back");
  scores.resize(static_cast<std::size_t>(tiles_used));
  const float* observed = observed_tile.data();
  for (int k = 0; k < tiles_used; ++k) {
    const int tile = first_tile + k;
    const int x0 = (tile % tiles_per_row) * tile_width;
    const int ty = (tile / tiles_per_row - first_row) * tile_height;
    float sum = 0;
    for (int y = 0; y < tile_height; ++y) {
      const float* rendered = readback.data() + (static_cast<std::size_t>(ty + y) * framebuffer_width + x0) * channels;
      const float* o_row = observed + static_cast<std::size_t>(y) * tile_width;
      for (int x = 0; x < tile_width; ++x) {
        const float r = rendered[x * channels];
        const float o = o_row[x];
        sum += o < 0.0f ? ((r > 0.0f && r < -o) ? clamp_mm : 0.0f) : (o > 0.0f ? std::min(std::abs(o - r), clamp_mm) : 0.0f);
      }
    }
    scores[static_cast<std::size_t>(k)] = sum;
  }
  }

  void EnsureFramebuffer(int width, int height) {
    if (width == framebuffer_width && height == framebuffer_height) return;
    GLint max_size = 0;
    glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
    if (width > max_size || height > max_size) {
      throw Error("render: a " + std::to_string(width) + "x" + std::to_string(height) +
                  " tile framebuffer exceeds the GL's limit of " + std::to_string(max_size));
    }
    if (framebuffer == 0) glGenFramebuffers(1, &framebuffer);
    if (color != 0) glDeleteTextures(1, &color);  // immutable storage: a new size needs a new texture
    glGenTextures(1, &color);
    glBindTexture(GL_TEXTURE_2D, color);
    glTexStorage2D(GL_TEXTURE_2D, 1, GL_R32F, width, height);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    if (depth == 0) glGenRenderbuffers(1, &depth);
    glBindRenderbuffer(GL_RENDERBUFFER, depth);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, width, height);
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, color, 0);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      throw Error("render: the GL cannot render to a 32-bit float framebuffer (EXT_color_buffer_float missing?)");
    }
    GLint format = 0, type = 0;
    glGetIntegerv(GL_IMPLEMENTATION_COLOR_READ_FORMAT, &format);
    glGetIntegerv(GL_IMPLEMENTATION_COLOR_READ_TYPE, &type);
    read_red = format == GL_RED && type == GL_FLOAT;
    gl::CheckGl("creating the tile framebuffer");
    framebuffer_width = width;
    framebuffer_height = height;
  }
};

DepthRenderer::DepthRenderer(const EglContext& context, const HandModel& model, const DepthRendererOptions& options)
    : state_(std::make_unique<State>()) {
  options.Check();
  state_->context = &context;
  state_->model = &model;
  state_->options = options;
  context.MakeCurrent();
  // llvmpipe and other software rasterisers run vertex shaders on the CPU: skin there instead.
  const std::string renderer_name = context.renderer();
  const bool software = renderer_name.find("llvmpipe") != std::string::npos ||
                        renderer_name.find("softpipe") != std::string::npos;
  state_->cpu_skinning = options.skinning == SkinningPath::kCpu || (options.skinning == SkinningPath::kAuto && software);
  state_->cpu_scoring = options.scoring == ScoringPath::kCpu || (options.scoring == ScoringPath::kAuto && software);
  const std::string version = "#version 320 es\n";
  state_->program = gl::LinkProgram(version + (state_->cpu_skinning ? "#define CPU_SKINNED\n" : "") + kVertexShader,
                                    kFragmentShader, "skinned depth");
  // 256 invocations a tile: on llvmpipe 8-64 were no faster, and a GPU wants the larger group.
  state_->score_program = gl::LinkComputeProgram(version + "#define GROUP_SIZE 256\n" + kScoreShader, "tile scores");
  glGenBuffers(1, &state_->scores);
  glBindBuffer(GL_SHADER_STORAGE_BUFFER, state_->scores);
  glBufferData(GL_SHADER_STORAGE_BUFFER, static_cast<GLsizeiptr>(options.max_poses * sizeof(float)), nullptr, GL_DYNAMIC_READ);

  SkinnedMesh limited = LimitInfluences(model.mesh(), kInfluences);
  if (options.triangles > 0 && options.triangles < limited.triangle_count()) {
    limited = DecimateSkinnedMesh(limited, {options.triangles, 60});
    state_->decimated = true;
  }
  const Eigen::Matrix3Xi triangles = Triangles(limited);
  std::vector<bool> hidden(static_cast<std::size_t>(limited.skeleton.size()), false);
  for (const std::string& name : options.hidden_joints) {
    hidden[static_cast<std::size_t>(limited.skeleton.Require(name, "DepthRenderer"))] = true;
  }
  const auto vertex_hidden = [&](int v) {
    return hidden[static_cast<std::size_t>(limited.influences[static_cast<std::size_t>(v)].front().joint)];
  };
  std::vector<GLuint> indices;
  indices.reserve(static_cast<std::size_t>(triangles.size()));
  for (Eigen::Index t = 0; t < triangles.cols(); ++t) {
    if (vertex_hidden(triangles(0, t)) && vertex_hidden(triangles(1, t)) && vertex_hidden(triangles(2, t))) continue;
    for (int c = 0; c < 3; ++c) indices.push_back(static_cast<GLuint>(triangles(c, t)));
  }
  CheckInput(!indices.empty(), "DepthRenderer", "hidden_joints leave no triangle to draw");
  state_->index_count = static_cast<GLsizei>(indices.size());
  state_->joint_count = limited.skeleton.size();
  state_->vertex_count = limited.vertex_count();
  state_->triangles = triangles;
  if (state_->cpu_skinning) {
    glGenBuffers(1, &state_->skinned_buffer);
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, state_->skinned_buffer);
    glBufferData(GL_SHADER_STORAGE_BUFFER,
                 static_cast<GLsizeiptr>(sizeof(float)) * 3 * state_->vertex_count * options.max_poses, nullptr, GL_STREAM_DRAW);
  }

  glGenVertexArrays(1, &state_->vertex_array);
  glBindVertexArray(state_->vertex_array);
  glGenBuffers(2, state_->buffers);
  state_->UploadVertices(limited, model);
  constexpr GLsizei kStride = kVertexFloats * sizeof(float);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, kStride, reinterpret_cast<void*>(0));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, kStride, reinterpret_cast<void*>(3 * sizeof(float)));
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 4, GL_FLOAT, GL_FALSE, kStride, reinterpret_cast<void*>(7 * sizeof(float)));
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, state_->buffers[1]);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(indices.size() * sizeof(GLuint)), indices.data(), GL_STATIC_DRAW);
  glBindVertexArray(0);

  glGenTextures(1, &state_->bone_texture);
  glBindTexture(GL_TEXTURE_2D, state_->bone_texture);
  glTexStorage2D(GL_TEXTURE_2D, 1, GL_RGBA32F, 4 * state_->joint_count, options.max_poses);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  gl::CheckGl("uploading the hand model");
}

void DepthRenderer::SetModel(const HandModel& model) {
  State& s = *state_;
  CheckInput(!s.decimated, "DepthRenderer", "SetModel needs a renderer that draws the model's own triangles (triangles 0)");
  SkinnedMesh limited = LimitInfluences(model.mesh(), kInfluences);
  CheckInput(limited.vertex_count() == s.vertex_count && limited.skeleton.size() == s.joint_count &&
                 Triangles(limited) == s.triangles,
             "DepthRenderer", "SetModel takes a model of the same mesh (vertices, triangles and joints) as the renderer's");
  s.context->MakeCurrent();
  s.UploadVertices(limited, model);
  gl::CheckGl("uploading the hand model");
}

DepthRenderer::~DepthRenderer() {
  State& s = *state_;
  if (s.context == nullptr) return;
  s.context->MakeCurrent();
  glDeleteProgram(s.program);
  glDeleteVertexArrays(1, &s.vertex_array);
  glDeleteBuffers(2, s.buffers);
  glDeleteTextures(1, &s.bone_texture);
  if (s.framebuffer != 0) glDeleteFramebuffers(1, &s.framebuffer);
  if (s.color != 0) glDeleteTextures(1, &s.color);
  glDeleteProgram(s.score_program);
  if (s.observed != 0) glDeleteTextures(1, &s.observed);
  if (s.scores != 0) glDeleteBuffers(1, &s.scores);
  if (s.skinned_buffer != 0) glDeleteBuffers(1, &s.skinned_buffer);
  if (s.depth != 0) glDeleteRenderbuffers(1, &s.depth);
}

void DepthRenderer::RenderTiles(std::span<const PoseCoefficients> poses, double scale, const TileLayout& layout) {
  layout.Check();
  State& s = *state_;
  // The messages are built only on failure: this runs once a camera and generation of a swarm.
  if (poses.empty() || static_cast<int>(poses.size()) > s.options.max_poses) {
    throw Error("DepthRenderer: RenderTiles takes 1 to " + std::to_string(s.options.max_poses) + " poses, got " +
                std::to_string(poses.size()));
  }
  CheckInput(std::isfinite(scale) && scale > 0, "DepthRenderer", "the scale must be positive");
  for (std::size_t p = 0; p < poses.size(); ++p) {
    if (!poses[p].allFinite()) CheckPoseCoefficients(poses[p], "DepthRenderer pose " + std::to_string(p));
  }
  const cv::Rect region = layout.region.area() > 0 ? layout.region : cv::Rect(0, 0, layout.camera.width, layout.camera.height);
  s.tile_width = layout.tile_width > 0 ? layout.tile_width : region.width;
  s.tile_height = layout.tile_height > 0 ? layout.tile_height : region.height;
  const int tile_count = layout.tile_count > 0 ? layout.tile_count : layout.first_tile + static_cast<int>(poses.size());
  if (layout.first_tile + static_cast<int>(poses.size()) > tile_count || tile_count > s.options.max_poses) {
    throw Error("DepthRenderer: tiles " + std::to_string(layout.first_tile) + " to " +
                std::to_string(layout.first_tile + static_cast<int>(poses.size()) - 1) + " do not fit a grid of " +
                std::to_string(tile_count) + " tiles (at most " + std::to_string(s.options.max_poses) + ")");
  }
  s.tiles_per_row = std::min<int>(layout.tiles_per_row, tile_count);
  s.first_tile = layout.first_tile;
  s.tiles_used = static_cast<int>(poses.size());
  s.region = region;
  const int rows = (tile_count + s.tiles_per_row - 1) / s.tiles_per_row;
  s.context->MakeCurrent();
  s.EnsureFramebuffer(s.tiles_per_row * s.tile_width, rows * s.tile_height);

  if (s.cpu_skinning) {
    // Every pose skinned on all cores, straight into the vertex buffer's staging copy.
    const std::size_t floats_per_pose = 3 * static_cast<std::size_t>(s.vertex_count);
    s.skinned.resize(poses.size() * floats_per_pose);
    ParallelFor(0, static_cast<std::int64_t>(poses.size()), [&](std::int64_t begin, std::int64_t end) {
      HandModel::PoseWorkspace workspace;
      Eigen::Matrix3Xf positions;
      for (std::int64_t p = begin; p < end; ++p) {
        s.limited->PoseMesh(poses[static_cast<std::size_t>(p)], scale, positions, workspace);
        std::copy(positions.data(), positions.data() + floats_per_pose, s.skinned.begin() + static_cast<std::ptrdiff_t>(p) * static_cast<std::ptrdiff_t>(floats_per_pose));
      }
    });
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, s.skinned_buffer);
    glBufferSubData(GL_SHADER_STORAGE_BUFFER, 0, static_cast<GLsizeiptr>(s.skinned.size() * sizeof(float)), s.skinned.data());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, s.skinned_buffer);
  } else {
    // Skinning matrices of every pose (column-major 4x4, as GLSL reads them), one texture row a pose.
    const std::size_t floats_per_pose = static_cast<std::size_t>(s.joint_count) * 16;
    s.bone_data.resize(poses.size() * floats_per_pose);
    for (std::size_t p = 0; p < poses.size(); ++p) {
      s.model->rig().Pose(poses[p].data(), scale, s.joints);
      ComputeSkinningMatrices(s.model->mesh().skeleton, s.joints, s.skinning);
      for (int j = 0; j < s.joint_count; ++j) {
        const SkinningMatrix& m = s.skinning[static_cast<std::size_t>(j)];
        std::copy(m.data(), m.data() + 16, s.bone_data.begin() + static_cast<std::ptrdiff_t>(p * floats_per_pose + 16 * static_cast<std::size_t>(j)));
      }
    }
    glBindTexture(GL_TEXTURE_2D, s.bone_texture);
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, 4 * s.joint_count, static_cast<GLsizei>(poses.size()), GL_RGBA, GL_FLOAT,
                    s.bone_data.data());
  }

  glBindFramebuffer(GL_FRAMEBUFFER, s.framebuffer);
  glViewport(0, 0, s.framebuffer_width, s.framebuffer_height);
  const GLfloat background[4] = {0, 0, 0, 0};
  glClearBufferfv(GL_COLOR, 0, background);
  glClearBufferfi(GL_DEPTH_STENCIL, 0, 1.0f, 0);
  glClear(GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  // Only the faces towards the camera can be seen: culling the others halves the rasterisation.
  // Meshes face outwards (counter-clockwise from outside), and the projection keeps that winding; a
  // left hand's posing mirrors the mesh (hand_rig.h), which turns its winding clockwise.
  glEnable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  glFrontFace(s.model->side() == HandSide::kLeft ? GL_CW : GL_CCW);
  glUseProgram(s.program);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, s.bone_texture);
  glUniform1i(glGetUniformLocation(s.program, "bones"), 0);
  const Eigen::Matrix4f camera_from_model = layout.camera_from_model.matrix().cast<float>();
  glUniformMatrix4fv(glGetUniformLocation(s.program, "camera_from_model"), 1, GL_FALSE, camera_from_model.data());
  glUniform4f(glGetUniformLocation(s.program, "intrinsics"), static_cast<float>(layout.camera.fx),
              static_cast<float>(layout.camera.fy), static_cast<float>(layout.camera.cx), static_cast<float>(layout.camera.cy));
  glUniform4f(glGetUniformLocation(s.program, "region"), static_cast<float>(region.x), static_cast<float>(region.y),
              static_cast<float>(region.width), static_cast<float>(region.height));
  glUniform2f(glGetUniformLocation(s.program, "tile_size"), static_cast<float>(s.tile_width), static_cast<float>(s.tile_height));
  glUniform2f(glGetUniformLocation(s.program, "framebuffer_size"), static_cast<float>(s.framebuffer_width),
              static_cast<float>(s.framebuffer_height));
  glUniform1i(glGetUniformLocation(s.program, "tiles_per_row"), s.tiles_per_row);
  glUniform1i(glGetUniformLocation(s.program, "first_tile"), s.first_tile);
  glUniform2f(glGetUniformLocation(s.program, "near_far"), s.options.near_mm, s.options.far_mm);
  if (s.cpu_skinning) glUniform1i(glGetUniformLocation(s.program, "vertex_count"), s.vertex_count);
  glBindVertexArray(s.vertex_array);
  glDrawElementsInstanced(GL_TRIANGLES, s.index_count, GL_UNSIGNED_INT, nullptr, static_cast<GLsizei>(poses.size()));
  glBindVertexArray(0);
  gl::CheckGl("rendering the tiles");
}

void DepthRenderer::SetObservedDepth(const cv::Mat& depth) {
  State& s = *state_;
  CheckInput(!depth.empty() && (depth.type() == CV_16UC1 || depth.type() == CV_32FC1), "DepthRenderer",
             "observed depth must be CV_16UC1 or CV_32FC1");
  cv::Mat millimetres;
  depth.convertTo(millimetres, CV_32F);
  if (!millimetres.isContinuous()) millimetres = millimetres.clone();
  s.have_observed = true;
  if (s.cpu_scoring) {
    // Scored on the CPU: the GPU never reads it.
    s.observed_image = millimetres;
    s.observed_tile_size = cv::Size();  // resampled again at the next ScoreTiles
    return;
  }
  s.context->MakeCurrent();
  if (s.observed == 0 || s.observed_width != depth.cols || s.observed_height != depth.rows) {
    if (s.observed != 0) glDeleteTextures(1, &s.observed);
    glGenTextures(1, &s.observed);
    glBindTexture(GL_TEXTURE_2D, s.observed);
    glTexStorage2D(GL_TEXTURE_2D, 1, GL_R32F, depth.cols, depth.rows);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    s.observed_width = depth.cols;
    s.observed_height = depth.rows;
  }
  glBindTexture(GL_TEXTURE_2D, s.observed);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, depth.cols, depth.rows, GL_RED, GL_FLOAT, millimetres.ptr<float>());
  gl::CheckGl("uploading the observed depth");
}

std::vector<float> DepthRenderer::ScoreTiles(float clamp_mm) {
  std::vector<float> scores;
  ScoreTiles(clamp_mm, scores);
  return scores;
}

void DepthRenderer::ScoreTiles(float clamp_mm, std::vector<float>& scores) {
  State& s = *state_;
  CheckInput(s.tiles_used > 0, "DepthRenderer", "ScoreTiles needs a RenderTiles first");
  CheckInput(s.have_observed, "DepthRenderer", "ScoreTiles needs SetObservedDepth first");
  CheckInput(std::isfinite(clamp_mm) && clamp_mm > 0, "DepthRenderer", "clamp_mm must be positive");
  s.context->MakeCurrent();
  if (s.cpu_scoring) {
    s.ScoreOnCpu(clamp_mm, scores);
    return;
  }
  glUseProgram(s.score_program);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, s.color);
  glUniform1i(glGetUniformLocation(s.score_program, "rendered"), 0);
  glActiveTexture(GL_TEXTURE1);
  glBindTexture(GL_TEXTURE_2D, s.observed);
  glUniform1i(glGetUniformLocation(s.score_program, "observed"), 1);
  glUniform4f(glGetUniformLocation(s.score_program, "region"), static_cast<float>(s.region.x), static_cast<float>(s.region.y),
              static_cast<float>(s.region.width), static_cast<float>(s.region.height));
  glUniform2f(glGetUniformLocation(s.score_program, "tile_size"), static_cast<float>(s.tile_width), static_cast<float>(s.tile_height));
  glUniform1i(glGetUniformLocation(s.score_program, "tiles_per_row"), s.tiles_per_row);
  glUniform1i(glGetUniformLocation(s.score_program, "first_tile"), s.first_tile);
  glUniform1f(glGetUniformLocation(s.score_program, "clamp_mm"), clamp_mm);
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, s.scores);
  // The rendering's writes must be visible to the compute shader's texture reads.
  glMemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT | GL_FRAMEBUFFER_BARRIER_BIT);
  glDispatchCompute(static_cast<GLuint>(s.tiles_used), 1, 1);
  glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
  glBindBuffer(GL_SHADER_STORAGE_BUFFER, s.scores);
  const auto* mapped = static_cast<const float*>(
      glMapBufferRange(GL_SHADER_STORAGE_BUFFER, 0, static_cast<GLsizeiptr>(s.tiles_used * sizeof(float)), GL_MAP_READ_BIT));
  if (mapped == nullptr) gl::CheckGl("reading the tile scores");
  scores.assign(mapped, mapped + s.tiles_used);
  glUnmapBuffer(GL_SHADER_STORAGE_BUFFER);
  glActiveTexture(GL_TEXTURE0);
  gl::CheckGl("scoring the tiles");
}

SkinningPath DepthRenderer::skinning() const { return state_->cpu_skinning ? SkinningPath::kCpu : SkinningPath::kGpu; }

ScoringPath DepthRenderer::scoring() const { return state_->cpu_scoring ? ScoringPath::kCpu : ScoringPath::kGpu; }

void DepthRenderer::Finish() const {
  state_->context->MakeCurrent();
  glFinish();
}

cv::Mat DepthRenderer::ReadTiles() const {
  const State& s = *state_;
  CheckInput(s.framebuffer != 0, "DepthRenderer", "nothing rendered yet");
  s.context->MakeCurrent();
  glBindFramebuffer(GL_FRAMEBUFFER, s.framebuffer);
  // GLES guarantees RGBA/float reads of float targets; a single-channel read is used when offered.
  GLint format = 0, type = 0;
  glGetIntegerv(GL_IMPLEMENTATION_COLOR_READ_FORMAT, &format);
  glGetIntegerv(GL_IMPLEMENTATION_COLOR_READ_TYPE, &type);
  cv::Mat depth(s.framebuffer_height, s.framebuffer_width, CV_32FC1);
  if (format == GL_RED && type == GL_FLOAT) {
    glReadPixels(0, 0, s.framebuffer_width, s.framebuffer_height, GL_RED, GL_FLOAT, depth.ptr<float>());
  } else {
    cv::Mat rgba(s.framebuffer_height, s.framebuffer_width, CV_32FC4);
    glReadPixels(0, 0, s.framebuffer_width, s.framebuffer_height, GL_RGBA, GL_FLOAT, rgba.ptr<float>());
    cv::extractChannel(rgba, depth, 0);
  }
  gl::CheckGl("reading the tiles back");
  return depth;
}

cv::Mat DepthRenderer::Tile(const cv::Mat& tiles, int k) const {
  const State& s = *state_;
  CheckInput(k >= 0 && k < s.tiles_used, "DepthRenderer", "tile " + std::to_string(k) + " was not rendered");
  const int tile = s.first_tile + k;
  return tiles(cv::Rect((tile % s.tiles_per_row) * s.tile_width, (tile / s.tiles_per_row) * s.tile_height, s.tile_width, s.tile_height));
}

cv::Mat DepthRenderer::Render(const PoseCoefficients& pose, double scale, const CameraIntrinsics& camera) {
  TileLayout layout;
  layout.camera = camera;
  layout.tiles_per_row = 1;
  RenderTiles(std::span<const PoseCoefficients>(&pose, 1), scale, layout);
  return ReadTiles();
}

}  // namespace handpose
