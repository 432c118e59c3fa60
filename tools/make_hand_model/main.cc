// make-hand-model: generates handpose's own default hand (LibHand's skeleton, an original mesh) and
// writes it as a .hand file; data/default_hand.hand in the repository is its output.
//   make-hand-model --out data/default_hand.hand [--voxel-mm 0.8] [--triangles 3381] [--ply preview.ply]
#include <cstdio>

#include "common/option_checks.h"
#include "common/output_checks.h"
#include "common/run_tool.h"
#include "handpose/model/generate_default_hand.h"
#include "handpose/model/hand_model_file.h"
#include "handpose/model/write_ply.h"

int main(int argc, char** argv) {
  CLI::App app{"Generates handpose's default hand model (LibHand's skeleton and keypoints, an original mesh).",
               "make-hand-model"};
  std::string out_path, ply_path;
  handpose::DefaultHandOptions options;
  app.add_option("--out", out_path, "Output hand model (.hand)")->required();
  app.add_option("--voxel-mm", options.voxel_mm, "Grid step of the distance field (mm)")
      ->check(handpose::FiniteRange(0.3, 5))
      ->capture_default_str();
  app.add_option("--triangles", options.target_triangles, "Triangles after decimation")
      ->check(handpose::Count(500, 10000000))
      ->capture_default_str();
  app.add_option("--ply", ply_path, "Also write the rest mesh as PLY, for looking at");
  return handpose::RunTool(app, argc, argv, [&] {
    handpose::CheckOutputs({{"--out", out_path}, {"--ply", ply_path}}, {});
    const handpose::HandModel model = handpose::GenerateDefaultHand(options);
    handpose::WriteHandModelFile(out_path, model);
    if (!ply_path.empty()) handpose::WritePly(ply_path, handpose::RestPositions(model.mesh()), handpose::Triangles(model.mesh()));
    std::printf("%s: %d vertices, %d triangles, %d joints, %zu keypoints, up to %d influences a vertex\n", out_path.c_str(),
                model.mesh().vertex_count(), model.mesh().triangle_count(), model.mesh().skeleton.size(),
                model.keypoints().size(), model.mesh().MaxInfluences());
  });
}
