#include "blendmetric/rig/rig_io.h"

#include <gtest/gtest.h>

#include "blendmetric/geometry/mesh_io.h"
#include "blendmetric/io/input_error.h"
#include "blendmetric/io/read_file.h"
#include "blendmetric/rig/derived_targets.h"
#include "blendmetric/rig/sample_face.h"
#include "support/cli_runner.h"
#include "support/test_rigs.h"

namespace blendmetric {
namespace {

std::string load_error(const std::filesystem::path& p) {
  try {
    load_rig(p);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(RigIo, SaveLoadRoundTrip) {
  testing::TempDir dir;
  Rig rig = testing::sphere_rig(2);
  rig.feature_region = {0, 1, 2, 5, 6, 7, 8};
  save_rig(rig, dir / "rig");
  const Rig back = load_rig(dir / "rig");
  EXPECT_EQ(back.target_names, rig.target_names);
  EXPECT_EQ(back.constraint, rig.constraint);
  EXPECT_EQ(back.feature_region, rig.feature_region);
  EXPECT_LT((back.deltas - rig.deltas).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_EQ(load_rig(dir / "rig" / "rig.json").num_targets(), 3);
  // A second save into the now non-empty folder is refused, leaving it intact.
  EXPECT_THROW(save_rig(rig, dir / "rig"), InputError);
  EXPECT_EQ(load_rig(dir / "rig").num_targets(), 3);
}

TEST(RigIo, BadRigsNameTheFileOrField) {
  testing::TempDir dir;
  save_rig(testing::sphere_rig(1), dir / "rig");
  const auto json = dir / "rig" / "rig.json";
  // A target with a different vertex count.
  write_obj(dir / "rig" / "push_x.obj", testing::sphere_rig(0).neutral);
  EXPECT_NE(load_error(dir / "rig")
                .find("push_x.obj: target 'push_x' has 12 vertices, the neutral has 42"),
            std::string::npos);
  testing::write_text(
      json, "{\"format\": \"blendmetric-rig\", \"neutral\": \"neutral.obj\", \"targets\": 3}");
  EXPECT_EQ(load_error(dir / "rig"),
            json.string() + ": field 'targets': must be an array of {name, file}");
  testing::write_text(json, "{not json");
  EXPECT_NE(load_error(dir / "rig").find(json.string() + ": invalid JSON"), std::string::npos);
  testing::write_text(
      json,
      "{\"format\": \"blendmetric-rig\", \"neutral\": \"neutral.obj\", \"targets\": [],"
      " \"feature_region\": [[0, 99]]}");
  EXPECT_NE(load_error(dir / "rig").find("field 'feature_region': range [0, 99] outside"),
            std::string::npos);
  testing::write_text(
      json,
      "{\"format\": \"blendmetric-rig\", \"neutral\": \"neutral.obj\", \"targets\": [],"
      " \"constraint\": \"cube\"}");
  EXPECT_NE(load_error(dir / "rig").find("constraint must be 'simplex' or 'box'"),
            std::string::npos);
  EXPECT_NE(load_error(dir / "missing").find("no such rig folder"), std::string::npos);
}

// The target files are read on several threads; with two bad files the error names the
// first in the rig's order, even when a later one fails sooner (here: a short file that
// is bad from its first line, after a long one that is bad only at its end).
TEST(RigIo, OfTwoBadTargetsTheFirstIsNamed) {
  testing::TempDir dir;
  const Rig rig = testing::sphere_rig(3);
  save_rig(rig, dir / "rig");
  ASSERT_EQ(rig.num_targets(), 3);
  const std::string second = rig.target_names[1], third = rig.target_names[2];
  std::string text = read_file(dir / "rig" / (second + ".obj"));
  for (int i = 0; i < 20; ++i) text += text.substr(0, text.find("\nf "));
  testing::write_text(dir / "rig" / (second + ".obj"), text + "v 1 2 three\n");
  testing::write_text(dir / "rig" / (third + ".obj"), "v 1 2 three\n");
  for (int run = 0; run < 10; ++run) {
    const std::string error = load_error(dir / "rig");
    EXPECT_NE(error.find(second + ".obj"), std::string::npos) << error;
    EXPECT_EQ(error.find(third + ".obj"), std::string::npos) << error;
  }
}

TEST(RigIo, BasesThatFormACycleAreRefusedNotFollowed) {
  testing::TempDir dir;
  save_rig(testing::sphere_rig(1), dir / "rig");
  const std::string base = "{\"format\": \"blendmetric-rig\", \"base\": ";
  std::filesystem::create_directories(dir / "self");
  testing::write_text(dir / "self" / "rig.json", base + "\"rig.json\"}");
  EXPECT_NE(load_error(dir / "self").find("bases form a cycle"), std::string::npos)
      << load_error(dir / "self");
  testing::write_text(dir / "self" / "rig.json", base + "\".\"}");
  EXPECT_NE(load_error(dir / "self").find("bases form a cycle"), std::string::npos);
  std::filesystem::create_directories(dir / "a");
  std::filesystem::create_directories(dir / "b");
  testing::write_text(dir / "a" / "rig.json", base + "\"../b\"}");
  testing::write_text(dir / "b" / "rig.json", base + "\"../a\"}");
  EXPECT_NE(load_error(dir / "a").find("bases form a cycle"), std::string::npos);
  // A chain without a cycle still loads, and a base that is the real rig works.
  testing::write_text(dir / "a" / "rig.json", base + "\"../rig\"}");
  testing::write_text(dir / "b" / "rig.json", base + "\"../a\"}");
  EXPECT_EQ(load_rig(dir / "b").num_targets(), 3);
}

TEST(RigIo, RegionsRoundTripThroughRigJson) {
  testing::TempDir dir;
  const Rig rig = make_sample_face();
  ASSERT_EQ(static_cast<int>(rig.regions.size()), rig.num_vertices());
  save_rig(rig, dir / "face");
  EXPECT_EQ(load_rig(dir / "face").regions, rig.regions);
  const auto json = dir / "face" / "rig.json";
  std::string text = testing::read_text(json);
  text.replace(text.find("\"regions\""), 9, "\"regions\": {\"ears\": [[0, 1]]}, \"unused\"");
  testing::write_text(json, text);
  EXPECT_NE(load_error(dir / "face").find("unknown region 'ears'"), std::string::npos)
      << load_error(dir / "face");
}

TEST(DerivedTargets, DeltasAreTheWeightedSums) {
  const Rig base = testing::sphere_rig(2);
  const auto preset = parse_derived_preset(
      R"({"format": "blendmetric-derived-targets", "version": 1, "name": "p", "constraint": "box",
          "targets": [{"name": "both", "mix": {"push_x": 0.5, "pull_y": 2.0}},
                      {"name": "lift", "mix": {"lift_z": 1.0}}]})",
      "p.json");
  const Rig rig = derive_targets(base, preset);
  ASSERT_EQ(rig.target_names, (std::vector<std::string>{"both", "lift"}));
  EXPECT_EQ(rig.constraint, WeightConstraint::kBox);
  const Eigen::VectorXd expected = 0.5 * base.deltas.col(0) + 2.0 * base.deltas.col(1);
  EXPECT_LT((rig.deltas.col(0) - expected).cwiseAbs().maxCoeff(), 1e-15);
  const auto bad = parse_derived_preset(
      R"({"format": "blendmetric-derived-targets", "targets": [{"name": "x", "mix": {"smile": 1}}]})",
      "bad.json");
  EXPECT_THROW(derive_targets(base, bad), InputError);
}

TEST(DerivedTargets, ShippedFacsPresetNamesArkitTargets) {
  const auto preset = load_derived_preset("facs-emotions");
  EXPECT_EQ(preset.target_names,
            (std::vector<std::string>{"happy", "angry", "sad", "surprised", "bored"}));
  EXPECT_EQ(preset.constraint, WeightConstraint::kSimplex);
}

TEST(IctFaceKit, LoadsAsRigWith53TargetsAndFaceRegion) {
  const auto ict = testing::ict_facekit_path();
  if (ict.empty())
    GTEST_SKIP()
        << "ICT-FaceKit not found (set BLENDMETRIC_ICT_FACEKIT or place ../shared/ict-facekit)";
  const Rig rig = load_rig(ict);
  EXPECT_EQ(rig.num_targets(), 53);
  EXPECT_EQ(rig.num_vertices(), 26719);
  EXPECT_EQ(rig.constraint, WeightConstraint::kBox);
  EXPECT_EQ(rig.feature_region.size(), 9409u);
  EXPECT_GE(rig.target_index("mouthSmile_L"), 0);
  // Every ARKit name the FACS preset mixes exists in ICT-FaceKit.
  const Rig emotions = derive_targets(rig, load_derived_preset("facs-emotions"));
  EXPECT_EQ(emotions.num_targets(), 5);
  EXPECT_GT(emotions.deltas.col(0).norm(), 0.0);
}

// Another person: the neutral is ICT-FaceKit's rule, neutral + sum_i c_i (identity_i -
// neutral), checked against the identity files read here; the expression deltas stay.
TEST(IctFaceKit, IdentityCoefficientsMakeAnotherPersonWithTheSameDeltas) {
  const auto ict = testing::ict_facekit_path();
  if (ict.empty()) GTEST_SKIP() << "ICT-FaceKit not found";
  const Rig generic = load_rig(ict);
  RigLoadOptions o;
  o.identity = {1.5, -0.75, 0.0, 2.0};
  const Rig person = load_rig(ict, o);
  const std::filesystem::path dir = ict / "FaceXModel";
  const Mesh neutral = read_mesh(dir / "generic_neutral_mesh.obj");
  Positions expected = neutral.vertices;
  const char* files[] = {"identity000.obj", "identity001.obj", "identity002.obj",
                         "identity003.obj"};
  for (int i = 0; i < 4; ++i)
    expected += o.identity[static_cast<size_t>(i)] *
                (read_mesh(dir / files[i]).vertices - neutral.vertices);
  EXPECT_LT((person.neutral.vertices - expected).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT((person.neutral.vertices - generic.neutral.vertices).cwiseAbs().maxCoeff(), 1e-3)
      << "a different face";
  EXPECT_EQ(person.deltas, generic.deltas);
  EXPECT_EQ(person.feature_region, generic.feature_region);
  EXPECT_EQ(person.name, "ict-facekit (identity 1.5,-0.75,0,2)");

  o.identity.assign(11, 0.5);  // ICT-FaceKit ships 10 modes
  try {
    load_rig(ict, o);
    ADD_FAILURE() << "11 coefficients accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("identity010.obj"), std::string::npos) << e.what();
  }
}

TEST(RigIo, IdentityCoefficientsAreRefusedForARigWithoutIdentityModes) {
  RigLoadOptions o;
  o.identity = {1.0};
  try {
    load_rig("sample-face", o);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("ICT-FaceKit"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace blendmetric
