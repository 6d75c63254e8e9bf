#include "blendmetric/studio/weight_editor.h"

#include <gtest/gtest.h>

#include "blendmetric/rig/sample_face.h"

namespace blendmetric::studio {
namespace {

Rig named_rig(const std::vector<std::string>& names, WeightConstraint c) {
  Rig rig;
  rig.neutral.vertices = Positions::Zero(3, 3);
  rig.target_names = names;
  rig.deltas = Eigen::MatrixXd::Zero(9, static_cast<Eigen::Index>(names.size()));
  rig.constraint = c;
  return rig;
}

TEST(WeightEditor, DraggedSliderStaysWhereTheUserPutItUnderTheSimplex) {
  const Rig rig = make_sample_face();
  WeightEditor e(rig);
  e.set(0, 0.6);
  e.set(1, 0.3);
  e.set(2, 0.5);  // 0.6 + 0.3 + 0.5 > 1: the others give way
  EXPECT_DOUBLE_EQ(e.values()[2], 0.5);
  EXPECT_NEAR(e.values().sum(), 1.0, 1e-12);
  // Euclidean projection of (0.6, 0.3) onto sum <= 0.5: subtract 0.2 from each.
  EXPECT_NEAR(e.values()[0], 0.4, 1e-9);
  EXPECT_NEAR(e.values()[1], 0.1, 1e-9);
  e.set(3, 1.7);  // clamped to 1, everything else to 0
  EXPECT_DOUBLE_EQ(e.values()[3], 1.0);
  EXPECT_NEAR(e.values().sum(), 1.0, 1e-12);
}

TEST(WeightEditor, MuteSoloUndoRedo) {
  const Rig rig = make_sample_face();
  WeightEditor e(rig);
  e.set(0, 0.2);
  e.set(1, 0.3);
  e.set_muted(0, true);
  EXPECT_EQ(e.effective()[0], 0.0);
  EXPECT_EQ(e.effective()[1], 0.3);
  e.set_muted(0, false);
  e.set_solo(0, true);
  EXPECT_EQ(e.effective()[0], 0.2);
  EXPECT_EQ(e.effective()[1], 0.0);
  EXPECT_EQ(e.values()[1], 0.3);  // solo hides, it does not change the slider
  e.undo();
  EXPECT_EQ(e.values()[1], 0.0);
  e.redo();
  EXPECT_EQ(e.values()[1], 0.3);
  // A drag is one undo step.
  e.begin_edit();
  for (double v : {0.31, 0.35, 0.4}) e.set(1, v, false, false);
  e.undo();
  EXPECT_EQ(e.values()[1], 0.3);
}

TEST(WeightEditor, AnEditThatChangesNothingAddsNoUndoStep) {
  const Rig rig = make_sample_face();
  WeightEditor e(rig);
  EXPECT_FALSE(e.can_undo());  // nothing to undo at start
  e.set_all(Eigen::VectorXd::Zero(5));
  e.reset_all();
  e.set(0, -0.4);  // typed into a slider at 0: clamped to 0
  EXPECT_FALSE(e.can_undo());
  // A continuous edit that ends where it began (Escape while typing) is no step either.
  e.begin_edit();
  e.set(0, 0.6, false, false);
  e.set(0, 0.0, false, false);
  e.end_edit();
  EXPECT_FALSE(e.can_undo());
  // One that changes something is one step, and an empty one after it keeps redo.
  e.begin_edit();
  e.set(0, 0.6, false, false);
  e.end_edit();
  ASSERT_TRUE(e.can_undo());
  e.undo();
  EXPECT_EQ(e.values()[0], 0.0);
  EXPECT_FALSE(e.can_undo());
  ASSERT_TRUE(e.can_redo());
  e.set(1, -1.0);  // changes nothing
  EXPECT_TRUE(e.can_redo());
  e.redo();
  EXPECT_EQ(e.values()[0], 0.6);
}

TEST(WeightEditor, GroupsAndMirrorPairsFromArkitNames) {
  EXPECT_EQ(target_group("browInnerUp"), "brow");
  EXPECT_EQ(target_group("mouthSmileLeft"), "mouth");
  EXPECT_EQ(target_group("jaw_open"), "jaw");
  EXPECT_EQ(target_group("browDown_L"), "brow");  // ICT-FaceKit's spelling
  EXPECT_EQ(target_group("happy"), "happy");
  // One group per region in every spelling: Apple's, ICT's and plurals.
  EXPECT_EQ(target_group("eyeBlinkLeft"), "eye");
  EXPECT_EQ(target_group("eyeBlink_L"), "eye");
  EXPECT_EQ(target_group("eyes_closed"), "eye");
  EXPECT_EQ(target_group("cheekPuff"), "cheek");
  const Rig rig = named_rig({"eyeBlinkLeft", "eyeBlinkRight", "jawOpen", "brow_L", "brow_R"},
                            WeightConstraint::kBox);
  EXPECT_EQ(mirror_partner(rig, 0), 1);
  EXPECT_EQ(mirror_partner(rig, 1), 0);
  EXPECT_EQ(mirror_partner(rig, 2), -1);
  EXPECT_EQ(mirror_partner(rig, 3), 4);
  WeightEditor e(rig);
  e.set(0, 0.7, true);
  EXPECT_EQ(e.values()[1], 0.7);
  EXPECT_EQ(e.values()[2], 0.0);
}

}  // namespace
}  // namespace blendmetric::studio
