// One ARKit vocabulary under Apple's, capture apps' and ICT-FaceKit's spellings: the same
// preset derives the same targets on either, and a capture take drives either rig.
#include "blendmetric/rig/arkit_names.h"

#include <gtest/gtest.h>

#include <random>

#include "blendmetric/rig/derived_targets.h"
#include "blendmetric/rig/expression_set.h"
#include "support/cli_runner.h"
#include "support/test_rigs.h"

namespace blendmetric {
namespace {

const std::vector<std::string> kIctNames = {
    "browDown_L",       "browDown_R",       "browInnerUp_L",  "browInnerUp_R",   "browOuterUp_L",
    "browOuterUp_R",    "cheekPuff_L",      "cheekPuff_R",    "cheekSquint_L",   "cheekSquint_R",
    "eyeBlink_L",       "eyeBlink_R",       "eyeLookDown_L",  "eyeLookDown_R",   "eyeLookIn_L",
    "eyeLookIn_R",      "eyeLookOut_L",     "eyeLookOut_R",   "eyeLookUp_L",     "eyeLookUp_R",
    "eyeSquint_L",      "eyeSquint_R",      "eyeWide_L",      "eyeWide_R",       "jawForward",
    "jawLeft",          "jawOpen",          "jawRight",       "mouthClose",      "mouthDimple_L",
    "mouthDimple_R",    "mouthFrown_L",     "mouthFrown_R",   "mouthFunnel",     "mouthLeft",
    "mouthLowerDown_L", "mouthLowerDown_R", "mouthPress_L",   "mouthPress_R",    "mouthPucker",
    "mouthRight",       "mouthRollLower",   "mouthRollUpper", "mouthShrugLower", "mouthShrugUpper",
    "mouthSmile_L",     "mouthSmile_R",     "mouthStretch_L", "mouthStretch_R",  "mouthUpperUp_L",
    "mouthUpperUp_R",   "noseSneer_L",      "noseSneer_R"};

// ICT-FaceKit's 53 names on a small mesh with random deltas.
Rig ict_named_rig() {
  Rig rig = testing::sphere_rig(1);
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0, 0.01);
  rig.target_names = kIctNames;
  rig.deltas.resize(3 * rig.num_vertices(), static_cast<Eigen::Index>(kIctNames.size()));
  for (Eigen::Index i = 0; i < rig.deltas.size(); ++i) rig.deltas.data()[i] = g(rng);
  rig.constraint = WeightConstraint::kBox;
  return rig;
}

// The same rig under Apple's 52 names: the split halves of browInnerUp and cheekPuff one
// target (their sum, as both halves at full weight).
Rig apple_named(const Rig& ict) {
  Rig rig = ict;
  rig.target_names.clear();
  std::vector<Eigen::VectorXd> cols;
  for (int k = 0; k < ict.num_targets(); ++k) {
    const auto shape = parse_arkit_name(ict.target_names[static_cast<size_t>(k)]);
    const std::string apple = apple_name(*shape);
    const int at =
        static_cast<int>(std::find(rig.target_names.begin(), rig.target_names.end(), apple) -
                         rig.target_names.begin());
    if (at < static_cast<int>(rig.target_names.size())) {
      cols[static_cast<size_t>(at)] += ict.deltas.col(k);
    } else {
      rig.target_names.push_back(apple);
      cols.push_back(ict.deltas.col(k));
    }
  }
  rig.deltas.resize(ict.deltas.rows(), static_cast<Eigen::Index>(cols.size()));
  for (size_t k = 0; k < cols.size(); ++k) rig.deltas.col(static_cast<Eigen::Index>(k)) = cols[k];
  return rig;
}

TEST(ArkitNames, EverySpellingNamesOneShape) {
  EXPECT_EQ(parse_arkit_name("eyeBlinkLeft"), (ArkitShape{"eyeBlink", 'L'}));
  EXPECT_EQ(parse_arkit_name("EyeBlinkLeft"), (ArkitShape{"eyeBlink", 'L'}));
  EXPECT_EQ(parse_arkit_name("eyeBlink_L"), (ArkitShape{"eyeBlink", 'L'}));
  EXPECT_EQ(parse_arkit_name("browInnerUp"), (ArkitShape{"browInnerUp", 0}));
  EXPECT_EQ(parse_arkit_name("browInnerUp_R"), (ArkitShape{"browInnerUp", 'R'}));
  EXPECT_EQ(parse_arkit_name("mouthLeft"), (ArkitShape{"mouthLeft", 0})) << "a shape, not a side";
  EXPECT_EQ(parse_arkit_name("JawOpen"), (ArkitShape{"jawOpen", 0}));
  EXPECT_FALSE(parse_arkit_name("happy"));
  EXPECT_FALSE(parse_arkit_name("HeadYaw"));
  EXPECT_EQ(arkit_shape_names().size(), 52u);
  for (const auto& n : arkit_shape_names()) EXPECT_EQ(apple_name(*parse_arkit_name(n)), n);
  for (const auto& n : kIctNames) EXPECT_TRUE(parse_arkit_name(n)) << n;
  EXPECT_EQ(arkit_region("eyeBlinkLeft"), "eye");
  EXPECT_EQ(arkit_region("eyeBlink_L"), "eye");
  EXPECT_EQ(arkit_region("cheekPuff"), "cheek");
  EXPECT_EQ(arkit_region("tongueOut"), "tongue");
}

TEST(ArkitNames, TargetsResolveAcrossSpellingsWithHalvesAddingUp) {
  const Rig ict = ict_named_rig();
  const Rig apple = apple_named(ict);
  ASSERT_EQ(apple.num_targets(), 51);  // ICT has no tongueOut; two split pairs merged
  using Pairs = std::vector<std::pair<int, double>>;
  EXPECT_EQ(resolve_arkit_target(ict, "eyeBlinkLeft"),
            (Pairs{{ict.target_index("eyeBlink_L"), 1.0}}));
  EXPECT_EQ(resolve_arkit_target(apple, "eyeBlink_L"),
            (Pairs{{apple.target_index("eyeBlinkLeft"), 1.0}}));
  EXPECT_EQ(
      resolve_arkit_target(ict, "BrowInnerUp"),
      (Pairs{{ict.target_index("browInnerUp_L"), 1.0}, {ict.target_index("browInnerUp_R"), 1.0}}));
  EXPECT_EQ(resolve_arkit_target(apple, "browInnerUp_L"),
            (Pairs{{apple.target_index("browInnerUp"), 0.5}}));
  EXPECT_TRUE(resolve_arkit_target(ict, "tongueOut").empty());
}

TEST(ArkitNames, FacsEmotionsDeriveTheSameTargetsOnAppleAndIctNames) {
  const Rig ict = ict_named_rig();
  const Rig apple = apple_named(ict);
  const DerivedTargetPreset preset = load_derived_preset("facs-emotions");
  const Rig a = derive_targets(ict, preset), b = derive_targets(apple, preset);
  EXPECT_EQ(a.target_names, b.target_names);
  EXPECT_LT((a.deltas - b.deltas).cwiseAbs().maxCoeff(), 1e-12);
  ASSERT_FALSE(b.notes.empty());
  EXPECT_NE(b.notes.back().find("mouthSmileLeft"), std::string::npos) << b.notes.back();
}

TEST(ArkitNames, ACaptureTakeDrivesARigByShapeAndReportsTheRest) {
  testing::TempDir dir;
  testing::write_text(
      dir / "take.csv",
      "Timecode,BlendShapeCount,EyeBlinkLeft,BrowInnerUp,JawOpen,TongueOut,HeadYaw\n"
      "17:35:58:02.845,52,0.8,0.4,0.1,0.0,0.12\n"
      "17:35:58:03.845,52,0.1,0.0,0.6,0.3,-0.05\n");
  const Rig ict = ict_named_rig();
  const ExpressionSet take = read_expression_set(dir / "take.csv", ict);
  ASSERT_EQ(take.size(), 2);
  EXPECT_EQ(take.ids[0], "17:35:58:02.845");
  EXPECT_DOUBLE_EQ(take.weights(0, ict.target_index("eyeBlink_L")), 0.8);
  EXPECT_DOUBLE_EQ(take.weights(0, ict.target_index("browInnerUp_L")), 0.4);
  EXPECT_DOUBLE_EQ(take.weights(0, ict.target_index("browInnerUp_R")), 0.4);
  EXPECT_DOUBLE_EQ(take.weights(1, ict.target_index("jawOpen")), 0.6);
  EXPECT_DOUBLE_EQ(take.weights.row(0).sum(), 0.8 + 0.4 + 0.4 + 0.1);
  // TongueOut (ICT has none) and the head's rotation are kept as data and named.
  EXPECT_EQ(take.extra_names, (std::vector<std::string>{"TongueOut", "HeadYaw"}));
  EXPECT_DOUBLE_EQ(take.extra(1, 1), -0.05);
  ASSERT_EQ(take.notes.size(), 2u);
  EXPECT_NE(take.notes[1].find("TongueOut, HeadYaw"), std::string::npos);
}

}  // namespace
}  // namespace blendmetric
