#include "blendmetric/rig/expression_set.h"

#include <gtest/gtest.h>

#include <cmath>

#include "blendmetric/experiment/hit_design.h"
#include "blendmetric/experiment/triplets.h"
#include "blendmetric/io/csv.h"
#include "blendmetric/io/input_error.h"
#include "blendmetric/judgments/labels.h"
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
  auto err = [&](const std::string& text) {
    testing::write_text(dir / "e.csv", text);
    try {
      read_expression_set(dir / "e.csv", rig);
    } catch (const InputError& e) {
      return std::string(e.what()).substr((dir / "e.csv").string().size());
    }
    return std::string("no error");
  };
  // A misspelt target would read as weight 0: refused, naming the target meant.
  EXPECT_EQ(err("id,push_x,Lift_Z\na,0.1,0\n"),
            ":1: column 'Lift_Z' is not a target of rig 'sphere-rig'; did you mean 'lift_z'?");
  EXPECT_EQ(err("id,push_x,pul_y\na,0.1,0\n"),
            ":1: column 'pul_y' is not a target of rig 'sphere-rig'; did you mean 'pull_y'?");
  // One edit from a target that has its own column is another column, not a typo.
  EXPECT_EQ(err("id,pull_y,pull_x\na,0.1,0\n"), "no error");
  EXPECT_EQ(err("id,push_x,emo_a\na,0.1,0.3\n"), "no error");
  EXPECT_EQ(err("id,push_x,pull_y\na,0.7,0.6\n").substr(0, 3), ":2:");
  EXPECT_EQ(err("id,push_x\na,0.1\na,0.2\n"), ":3: duplicate id 'a'");
  EXPECT_EQ(err("push_x\n0.1\n"), ":1: missing column 'id'");
  EXPECT_EQ(err("id,push_x\na,abc\n"), ":2: column 'push_x': 'abc' is not a finite number");
}

// Triplet, label and qualification files name their expressions by id: an unknown id is
// refused with the file, the line and the column, by one lookup that all of them share.
TEST(ExpressionSet, AnUnknownIdInATableNamesFileLineAndColumn) {
  testing::TempDir dir;
  const Rig rig = testing::sphere_rig(1);
  testing::write_text(dir / "e.csv", "id,push_x\na,0.1\nb,0.2\nc,0.3\n");
  const ExpressionSet set = read_expression_set(dir / "e.csv", rig);
  testing::write_text(dir / "t.csv", "ref,a,c\na,b,c\nc,a,zed\n");
  const CsvTable table = read_csv(dir / "t.csv");
  EXPECT_EQ(expression_in_cell(set, table, 0, 1), 1);
  EXPECT_EQ(expression_in_cell(set, table, 1, 0), 2);
  const std::string expected =
      (dir / "t.csv").string() + ":3: column 'c': unknown expression id 'zed'";
  auto message = [](auto&& read) {
    try {
      read();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message([&] { expression_in_cell(set, table, 1, 2); }), expected);
  testing::write_text(dir / "t.csv", "triplet,ref,a,c\nt1,a,b,c\nt2,c,a,zed\n");
  EXPECT_EQ(message([&] { read_triplets(dir / "t.csv", set); }),
            (dir / "t.csv").string() + ":3: column 'c': unknown expression id 'zed'");
  testing::write_text(dir / "t.csv", "ref,a,c,r,votes_a,votes_c\na,b,c,1,2,0\nc,a,zed,0,0,2\n");
  EXPECT_EQ(message([&] { read_labels(dir / "t.csv", set); }), expected);
  testing::write_text(dir / "t.csv", "item,ref,a,c,answer\nq1,a,b,c,a\nq2,c,a,zed,a\n");
  EXPECT_EQ(message([&] { read_qualification(dir / "t.csv", set); }), expected);
}

TEST(ExpressionSet, OtherColumnsAreKeptAsDataAndWrittenBack) {
  testing::TempDir dir;
  const Rig rig = testing::sphere_rig(1);  // push_x, pull_y, lift_z
  testing::write_text(dir / "e.csv",
                      "id,emo_happy,push_x,label,emo_sad\n"
                      "a,0.5,0.1,\"smile, wide\",\n"
                      "b,,0.2,neutral,0.25\n");
  const ExpressionSet s = read_expression_set(dir / "e.csv", rig);
  ASSERT_EQ(s.size(), 2);
  EXPECT_EQ(s.extra_names, (std::vector<std::string>{"emo_happy", "emo_sad"}));
  EXPECT_EQ(s.text_names, (std::vector<std::string>{"label"}));
  EXPECT_DOUBLE_EQ(s.extra(0, 0), 0.5);
  EXPECT_TRUE(std::isnan(s.extra(1, 0)));
  EXPECT_DOUBLE_EQ(s.extra(1, 1), 0.25);
  EXPECT_EQ(s.text[0][0], "smile, wide");
  ASSERT_EQ(s.notes.size(), 1u);
  EXPECT_NE(
      s.notes[0].find(
          "3 columns not targets of rig 'sphere-rig', kept as data: emo_happy, emo_sad, label"),
      std::string::npos);

  // A subset (what prune keeps) carries its rows' data; written and read back, equal.
  const ExpressionSet b = s.subset({1});
  write_expression_set(dir / "b.csv", rig, b);
  EXPECT_EQ(testing::read_text(dir / "b.csv"),
            "id,push_x,pull_y,lift_z,emo_happy,emo_sad,label\nb,0.2,0,0,,0.25,neutral\n");

  const ExtraColumns emo = extra_columns(s, {"emo_*"});
  EXPECT_EQ(emo.names, (std::vector<std::string>{"emo_happy", "emo_sad"}));
  EXPECT_DOUBLE_EQ(emo.values(1, 1), 0.25);
  EXPECT_THROW(extra_columns(s, {"lab*"}), InputError);    // text, not numbers
  EXPECT_THROW(extra_columns(s, {"pose_*"}), InputError);  // matches nothing
}

TEST(ExpressionSet, GlobMatch) {
  EXPECT_TRUE(glob_match("emo_*", "emo_happy"));
  EXPECT_TRUE(glob_match("*_L", "browDown_L"));
  EXPECT_FALSE(glob_match("emo_*", "mouthSmile_L"));
  EXPECT_TRUE(glob_match("a?c", "abc"));
}

TEST(ExpressionSet, AppendingKeepsEveryByteAndTheFilesOwnColumns) {
  testing::TempDir dir;
  const Rig rig = testing::sphere_rig(1);  // push_x, pull_y, lift_z
  // Another program's file: extra columns, its own number format, no final newline.
  const std::string original = "id,emo_happy,lift_z,push_x\nt01,0.50,0.1000,2.0e-1\nt02,,0.0,0.50";
  testing::write_text(dir / "e.csv", original);
  Eigen::Vector3d w(0.25, 0.0, 0.125);
  append_expression(dir / "e.csv", rig, "mix1", w);
  const std::string after = testing::read_text(dir / "e.csv");
  EXPECT_EQ(after.substr(0, original.size()), original);
  EXPECT_EQ(after.substr(original.size()), "\nmix1,,0.125,0.25\n");
  const ExpressionSet back = read_expression_set(dir / "e.csv", rig);
  ASSERT_EQ(back.size(), 3);
  EXPECT_DOUBLE_EQ(back.extra(0, 0), 0.5);
  EXPECT_TRUE(std::isnan(back.extra(2, 0)));
  EXPECT_DOUBLE_EQ(back.weights(2, 0), 0.25);
  EXPECT_DOUBLE_EQ(back.weights(2, 2), 0.125);
  auto err = [&](const std::string& id, const Eigen::Vector3d& x) {
    try {
      append_expression(dir / "e.csv", rig, id, x);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string before = testing::read_text(dir / "e.csv");
  EXPECT_NE(err("mix1", w).find("already has an expression 'mix1'"), std::string::npos);
  // pull_y has no column in this file.
  EXPECT_NE(err("mix2", Eigen::Vector3d(0, 0.3, 0)).find("no column for target 'pull_y'"),
            std::string::npos);
  // Another rig's file.
  testing::write_text(dir / "other.csv", "id,happy,sad\na,0.1,0\n");
  try {
    append_expression(dir / "other.csv", rig, "x", w);
    ADD_FAILURE() << "another rig's file was appended to";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("another rig"), std::string::npos) << e.what();
  }
  EXPECT_EQ(testing::read_text(dir / "other.csv"), "id,happy,sad\na,0.1,0\n");
  EXPECT_EQ(testing::read_text(dir / "e.csv"), before);
  // A new file gets the rig's header.
  append_expression(dir / "new.csv", rig, "first", w);
  EXPECT_EQ(read_expression_set(dir / "new.csv", rig).size(), 1);
}

}  // namespace
}  // namespace blendmetric
