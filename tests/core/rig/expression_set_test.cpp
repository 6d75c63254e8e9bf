#include "blendmetric/rig/expression_set.h"

#include <gtest/gtest.h>

#include "blendmetric/io/input_error.h"
#include "support/cli_runner.h"
#include "support/test_rigs.h"

namespace blendmetric {
namespace {

TEST(ExpressionSet, ReadsColumnsInAnyOrderAndMissingAsZero) {
  testing::TempDir dir;
  const Rig rig = testing::sphere_rig(1);
  testing::write_text(dir / "e.csv", "id,lift_z,push_x\na,0.1,0.2\nb,0,0.5\n");
  const ExpressionSet s = read_expression_set(dir / "e.csv", rig);
  ASSERT_EQ(s.size(), 2);
  EXPECT_DOUBLE_EQ(s.weights(0, 0), 0.2);
  EXPECT_DOUBLE_EQ(s.weights(0, 1), 0.0);
  EXPECT_DOUBLE_EQ(s.weights(0, 2), 0.1);
  EXPECT_EQ(s.index_of("b"), 1);
}

TEST(ExpressionSet, BadFilesNameLineAndColumn) {
  testing::TempDir dir;
  const Rig rig = testing::sphere_rig(1);
  auto err = [&](const std::string& text, const std::vector<std::string>& extra = {}) {
    testing::write_text(dir / "e.csv", text);
    try {
      read_expression_set(dir / "e.csv", rig, extra);
    } catch (const InputError& e) {
      return std::string(e.what()).substr((dir / "e.csv").string().size());
    }
    return std::string("no error");
  };
  EXPECT_EQ(err("id,push_x,smile\na,0.1,0\n"), ":1: column 'smile' is not a target of rig 'sphere-rig'");
  EXPECT_EQ(err("id,push_x,emo_a\na,0.1,0.3\n", {"emo_*"}), "no error");
  EXPECT_EQ(err("id,push_x,pull_y\na,0.7,0.6\n").substr(0, 3), ":2:");
  EXPECT_EQ(err("id,push_x\na,0.1\na,0.2\n"), ":3: duplicate id 'a'");
  EXPECT_EQ(err("push_x\n0.1\n"), ":1: missing column 'id'");
  EXPECT_EQ(err("id,push_x\na,abc\n"), ":2: column 'push_x': 'abc' is not a finite number");
}

TEST(ExpressionSet, GlobMatch) {
  EXPECT_TRUE(glob_match("emo_*", "emo_happy"));
  EXPECT_TRUE(glob_match("*_L", "browDown_L"));
  EXPECT_FALSE(glob_match("emo_*", "mouthSmile_L"));
  EXPECT_TRUE(glob_match("a?c", "abc"));
}

}  // namespace
}  // namespace blendmetric
