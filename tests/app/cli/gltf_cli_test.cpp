// glTF rigs through the executable: a posed file written by `blend`, a fit of a glTF rig
// written back into its own file with the fitted weights, a capture take animated, and a
// malformed file refused with one line.
#include <gtest/gtest.h>

#include <cstring>
#include <nlohmann/json.hpp>

#include "blendmetric/io/read_file.h"
#include "support/cli_runner.h"

namespace blendmetric {
namespace {

using testing::run_cli;
using testing::TempDir;

nlohmann::json glb_json(const std::filesystem::path& p) {
  const std::string b = read_file(p);
  uint32_t n;
  std::memcpy(&n, b.data() + 12, 4);
  return nlohmann::json::parse(b.substr(20, n));
}

TEST(GltfCli, AFitOfAGltfRigIsWrittenBackIntoItsOwnFileWithTheWeights) {
  TempDir dir;
  auto p = [&](const char* n) { return (dir / n).string(); };
  ASSERT_EQ(run_cli("blend --weights 0,0,0,0,0 --write-gltf " + p("face.glb")).exit_code, 0);
  const auto info = run_cli("info " + p("face.glb"));
  ASSERT_EQ(info.exit_code, 0) << info.err;
  EXPECT_NE(info.out.find("glTF meshes    sample-face (5 targets"), std::string::npos) << info.out;
  ASSERT_EQ(run_cli("blend " + p("face.glb") + " --weights 0.3,0.1,0,0.25,0.05 -o " + p("ref.obj"))
                .exit_code,
            0);
  const auto fit =
      run_cli("fit " + p("face.glb") + " --reference " + p("ref.obj") + " --solver geometric -o " +
              p("fit.json") + " --write-gltf " + p("fitted.glb"));
  ASSERT_EQ(fit.exit_code, 0) << fit.err;
  const auto result = nlohmann::json::parse(read_file(dir / "fit.json"));
  const auto weights = glb_json(dir / "fitted.glb")["meshes"][0]["weights"];
  const std::vector<std::string> names = {"happy", "angry", "sad", "surprised", "bored"};
  ASSERT_EQ(weights.size(), names.size());
  for (size_t k = 0; k < names.size(); ++k)
    EXPECT_NEAR(weights[k].get<double>(), result["weights"][names[k]].get<double>(), 1e-12)
        << names[k];
  EXPECT_NEAR(weights[0].get<double>(), 0.3, 1e-4);  // the geometric fit recovers the blend
  // The posed file is an input of a later command: never overwritten by it.
  const auto over =
      run_cli("blend " + p("fitted.glb") + " --weights 0,0,0,0,0 --write-gltf " + p("fitted.glb"));
  EXPECT_EQ(over.exit_code, 2);
}

TEST(GltfCli, ACaptureTakeBecomesAnAnimationAndItsUnmappedColumnsAreNamed) {
  TempDir dir;
  testing::write_text(dir / "take.csv",
                      "Timecode,BlendShapeCount,EyeBlinkLeft,JawOpen,HeadYaw\n"
                      "00:00:00:01.000,52,0.5,0.2,0.1\n00:00:00:02.000,52,0.0,0.7,0.0\n");
  const std::string rig =
      (std::filesystem::path(BLENDMETRIC_SOURCE_DIR) / "tests/fuzz/corpus/gltf/tetra.glb").string();
  const auto r = run_cli("animate " + rig + " " + (dir / "take.csv").string() + " -o " +
                         (dir / "take.glb").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("columns matching no target (kept as data): HeadYaw"), std::string::npos)
      << r.err;
  const auto j = glb_json(dir / "take.glb");
  EXPECT_EQ(j["animations"][0]["channels"][0]["target"]["path"], "weights");
}

TEST(GltfCli, AMalformedFileIsOneLineAndExitTwo) {
  TempDir dir;
  std::string glb =
      read_file(std::filesystem::path(BLENDMETRIC_SOURCE_DIR) / "tests/fuzz/corpus/gltf/tetra.glb");
  const auto at = glb.find("\"count\": 12");
  ASSERT_NE(at, std::string::npos);
  glb.replace(at, 11, "\"count\": 99");  // indices past their buffer view
  testing::write_text(dir / "bad.glb", glb);
  const auto r = run_cli("info " + (dir / "bad.glb").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("bad.glb"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace blendmetric
