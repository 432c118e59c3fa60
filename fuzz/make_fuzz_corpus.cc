// Writes the seed corpora of fuzz/corpus/ with the project's own writers: one or two small, valid
// files a harness, so that fuzzing starts from what the readers accept. The hand model's seed comes
// from make-hand-model (scripts/make-fuzz-corpus.sh). Usage: make_fuzz_corpus CORPUS_DIR
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "handpose/convnet/convnet_model_file.h"
#include "handpose/convnet/network_parameters.h"
#include "handpose/core/camera_file.h"
#include "handpose/core/depth_png.h"
#include "handpose/core/error.h"
#include "handpose/core/file_io.h"
#include "handpose/core/joints_text.h"
#include "handpose/core/nyu_mat_files.h"
#include "handpose/forest/decision_forest.h"
#include "handpose/ik/pose_record.h"
#include "handpose/model/hand_keypoints.h"
#include "handpose/model/hand_shape_file.h"
#include "handpose/model/pose_file.h"

namespace handpose {
namespace {

JointFrames SampleFrames(int frames, int joints) {
  JointFrames out;
  for (int f = 0; f < frames; ++f) {
    JointFrame frame(joints, 3);
    for (int j = 0; j < joints; ++j) frame.row(j) << 300 + 4 * j + f, 200 + 3 * j, 700 + j;
    out.push_back(frame);
  }
  return out;
}

Camera SampleCamera(const std::string& name, double x_mm) {
  Camera camera;
  camera.name = name;
  camera.intrinsics = {588.0, 587.0, 320.0, 240.0, 640, 480, 1.0};
  camera.camera_to_reference.translation() << x_mm, 0, 0;
  return camera;
}

std::string Base64(const std::vector<unsigned char>& bytes) {
  static const char* kDigits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const unsigned n = (bytes[i] << 16) | ((i + 1 < bytes.size() ? bytes[i + 1] : 0) << 8) |
                       (i + 2 < bytes.size() ? bytes[i + 2] : 0);
    out += kDigits[(n >> 18) & 63];
    out += kDigits[(n >> 12) & 63];
    out += i + 1 < bytes.size() ? kDigits[(n >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? kDigits[n & 63] : '=';
  }
  return out;
}

template <typename T>
void Append(std::vector<unsigned char>& buffer, const std::vector<T>& values) {
  const auto* bytes = reinterpret_cast<const unsigned char*>(values.data());
  buffer.insert(buffer.end(), bytes, bytes + values.size() * sizeof(T));
}

// A closed tetrahedron skinned to one joint, as an embedded glTF: the smallest scene the mesh loader
// reads through every step.
std::string TetrahedronGltf() {
  std::vector<unsigned char> buffer;
  Append<float>(buffer, {0, 0, 0, 0.05f, 0, 0, 0, 0.05f, 0, 0, 0, 0.05f});  // 48 bytes
  Append<std::uint16_t>(buffer, {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3});         // 24
  Append<std::uint8_t>(buffer, std::vector<std::uint8_t>(16, 0));              // 16: joint 0
  Append<float>(buffer, {1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0});      // 64: weights
  Append<float>(buffer, {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1});      // 64: inverse bind
  const nlohmann::json gltf = {
      {"asset", {{"version", "2.0"}}},
      {"scene", 0},
      {"scenes", {{{"nodes", {0, 1}}}}},
      {"nodes", {{{"mesh", 0}, {"skin", 0}, {"name", "hand"}}, {{"name", "wrist"}}}},
      {"skins", {{{"joints", {1}}, {"inverseBindMatrices", 4}}}},
      {"meshes", {{{"primitives", {{{"attributes", {{"POSITION", 0}, {"JOINTS_0", 2}, {"WEIGHTS_0", 3}}}, {"indices", 1}}}}}}},
      {"buffers", {{{"byteLength", buffer.size()}, {"uri", "data:application/octet-stream;base64," + Base64(buffer)}}}},
      {"bufferViews", {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 48}},
                       {{"buffer", 0}, {"byteOffset", 48}, {"byteLength", 24}},
                       {{"buffer", 0}, {"byteOffset", 72}, {"byteLength", 16}},
                       {{"buffer", 0}, {"byteOffset", 88}, {"byteLength", 64}},
                       {{"buffer", 0}, {"byteOffset", 152}, {"byteLength", 64}}}},
      {"accessors", {{{"bufferView", 0}, {"componentType", 5126}, {"count", 4}, {"type", "VEC3"},
                      {"min", {0, 0, 0}}, {"max", {0.05, 0.05, 0.05}}},
                     {{"bufferView", 1}, {"componentType", 5123}, {"count", 12}, {"type", "SCALAR"}},
                     {{"bufferView", 2}, {"componentType", 5121}, {"count", 4}, {"type", "VEC4"}},
                     {{"bufferView", 3}, {"componentType", 5126}, {"count", 4}, {"type", "VEC4"}},
                     {{"bufferView", 4}, {"componentType", 5126}, {"count", 1}, {"type", "MAT4"}}}}};
  return gltf.dump() + "\n";
}

void WriteCorpus(const std::filesystem::path& root) {
  const auto dir = [&](const char* harness) {
    std::filesystem::create_directories(root / harness);
    return root / harness;
  };
  cv::Mat depth(12, 16, CV_16UC1);
  for (int v = 0; v < depth.rows; ++v)
    for (int u = 0; u < depth.cols; ++u) depth.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>((u + v) % 5 ? 600 + 9 * u : 0);
  WriteDepthPng(dir("depth_png_fuzzer") / "grey16.png", depth, DepthPngEncoding::kGrey16);
  WriteDepthPng(dir("depth_png_fuzzer") / "nyu_packed.png", depth, DepthPngEncoding::kNyuPacked);
  cv::Mat rgb(12, 16, CV_8UC3, cv::Scalar(30, 90, 200));
  WriteColorPng(dir("color_png_fuzzer") / "rgb.png", rgb);

  NyuJointData joint_data;
  for (int j = 0; j < 36; ++j) joint_data.joint_names.push_back(NyuKeypointDefinitions()[static_cast<std::size_t>(j)].name);
  joint_data.joint_uvd = {SampleFrames(2, 36)};
  joint_data.joint_xyz = {SampleFrames(2, 36)};
  WriteNyuJointData(dir("joint_data_mat_fuzzer") / "joint_data.mat", joint_data);
  NyuPredictions predictions;
  predictions.joint_names = joint_data.joint_names;
  predictions.uvconf = SampleFrames(2, 36);
  WriteNyuPredictions(dir("test_predictions_mat_fuzzer") / "test_predictions.mat", predictions);
  WriteJointsText(dir("joints_text_fuzzer") / "joints.txt", SampleFrames(3, 14));

  WriteCameraFile(dir("camera_file_fuzzer") / "camera.json", SampleCamera("nyu", 0));
  WriteCameraRigFile(dir("camera_file_fuzzer") / "cameras.json", {SampleCamera("camera1", 0), SampleCamera("camera2", 250)});
  WriteFileAtomically(dir("frame_list_fuzzer") / "frames.txt",
                      "test/depth_1_0000001.png\ntest/depth_1_0000002.png\ntest/depth_2_0000001.png\n");

  PoseRecord record;
  record.frame = 1;
  record.coefficients.setConstant(0.1);
  record.coefficients.head<3>() << 10, -20, 650;
  for (int k = 0; k < kPoseRecordKeypointCount; ++k) {
    PoseRecordKeypoint keypoint;
    keypoint.name = NyuKeypointDefinitions()[static_cast<std::size_t>(k)].name;
    keypoint.uvd << 300 + k, 240 - k, 650;
    keypoint.xyz << -20 + k, 0, 650;
    record.keypoints.push_back(keypoint);
  }
  record.timings_ms = {{"targets", 1.5}, {"total", 4.0}};
  PoseRecord lost;
  lost.frame = 2;
  lost.has_pose = false;
  lost.note = "no hand";
  WritePoseRecords(dir("pose_records_fuzzer") / "poses.jsonl", {record, lost});
  WritePoseFile(dir("pose_file_fuzzer") / "poses.txt", {record.coefficients, PoseCoefficients::Zero()});

  std::string csv = "index,name,group,bone,offset_x,offset_y,offset_z,radius\n";
  for (int k = 0; k < 3; ++k) {
    const KeypointDefinition& d = NyuKeypointDefinitions()[static_cast<std::size_t>(k)];
    char line[256];
    std::snprintf(line, sizeof(line), "%d,%s,%s,%s,%g,%g,%g,%g\n", k, d.name.c_str(), d.group.c_str(), d.bone.c_str(),
                  d.offset.x(), d.offset.y(), d.offset.z(), d.radius);
    csv += line;
  }
  WriteFileAtomically(dir("keypoint_definitions_fuzzer") / "keypoints.csv", csv);
  WriteFileAtomically(dir("libhand_pose_fuzzer") / "pose.yml",
                      "%YAML:1.0\nrotation: [ 1., 0., 0., 0., 1., 0., 0., 0., 1. ]\nhand_joints:\n"
                      "   finger1joint1: [ 0.1, 0., 0. ]\n   finger5joint2: [ 0., -0.2, 0.3 ]\n");
  WriteFileAtomically(dir("skinned_mesh_fuzzer") / "tetrahedron.gltf", TetrahedronGltf());
  const nlohmann::json manifest = {
      {"format", "handpose-synth"},
      {"frames", 6},
      {"users", {{{"first_frame", 1}, {"last_frame", 3}, {"scale", 0.93}, {"finger_lengths", {0.95, 1.0, 1.02, 1.07, 0.98}},
                  {"thickness_offset_mm", 1.5}},
                 {{"first_frame", 4}, {"last_frame", 6}, {"scale", 1.08}, {"finger_lengths", {1, 1, 1, 1, 1}}}}}};
  WriteFileAtomically(dir("dataset_users_fuzzer") / "manifest.json", manifest.dump(2) + "\n");
  HandShape shape;
  shape.scale = 0.93;
  shape.finger_lengths.factor = {0.95, 1.0, 1.02, 1.07, 0.98};
  shape.thickness_offset_mm = 1.5;
  WriteHandShapeFile(dir("hand_shape_file_fuzzer") / "shape.json", shape);

  DecisionTree tree;
  tree.nodes.resize(3);
  tree.nodes[0].feature.du1 = 4000;
  tree.nodes[0].feature.dv1 = -2500;
  tree.nodes[0].feature.threshold = 30;
  tree.nodes[0].left = 1;
  tree.nodes[0].right = 2;
  tree.nodes[0].hand_probability = 0.5f;
  tree.nodes[1].hand_probability = 0.9f;
  tree.nodes[2].hand_probability = 0.1f;
  WriteForestFile(dir("forest_file_fuzzer") / "forest.bin", DecisionForest({tree, tree}), {{"trees", 2}, {"seed", 1}});

  ConvNetModel network;
  network.architecture = SmallArchitecture();
  network.preprocessing.input_size = 16;
  network.parameters = InitializeParameters<float>(network.architecture, 5);
  network.training = {{"seed", 5}};
  WriteConvNetFile(dir("convnet_file_fuzzer") / "float32.bin", network, WeightPrecision::kFloat32);
  WriteConvNetFile(dir("convnet_file_fuzzer") / "int8.bin", network, WeightPrecision::kInt8);
  WriteFileAtomically(dir("network_architecture_fuzzer") / "small.json", SmallArchitecture().ToJson().dump(1) + "\n");
  WriteFileAtomically(dir("network_architecture_fuzzer") / "small_head.json",
                      SmallWithHeadArchitecture().ToJson().dump(1) + "\n");
}

}  // namespace
}  // namespace handpose

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_fuzz_corpus CORPUS_DIR\n");
    return 2;
  }
  try {
    handpose::WriteCorpus(argv[1]);
  } catch (const handpose::Error& e) {
    std::fprintf(stderr, "make_fuzz_corpus: %s\n", e.what());
    return 1;
  }
  return 0;
}
