#include "blendmetric/rig/weight_list.h"

#include <gtest/gtest.h>

#include <string>

#include "blendmetric/io/input_error.h"

namespace blendmetric {
namespace {

Rig arkit_like(WeightConstraint c = WeightConstraint::kBox) {
  Rig rig;
  rig.name = "little";
  rig.target_names = {"jawOpen", "mouthSmile_L", "mouthSmile_R", "eyeBlink_L", "browDown_L"};
  rig.constraint = c;
  return rig;
}

std::string error_of(const std::string& text, const Rig& rig) {
  try {
    parse_weights(text, rig, "--weights");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

Eigen::VectorXd vec(std::initializer_list<double> v) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double x : v) out[i++] = x;
  return out;
}

TEST(WeightList, OneNumberPerTargetInTheRigsOrder) {
  EXPECT_EQ(parse_weights("0.4,0.6,0.6,0,0.25", arkit_like(), "--weights"),
            vec({0.4, 0.6, 0.6, 0, 0.25}));
  EXPECT_NE(error_of("0.4,0.6", arkit_like()).find("--weights: expected 5 weights, got 2"),
            std::string::npos);
}

TEST(WeightList, NamedWeightsLeaveTheOthersAtZero) {
  const Rig rig = arkit_like();
  EXPECT_EQ(parse_weights("jawOpen=0.4,browDown_L=0.25", rig, "--weights"),
            vec({0.4, 0, 0, 0, 0.25}));
  // A glob and a region name several targets; spaces around names and values are dropped.
  EXPECT_EQ(parse_weights("mouthSmile_*=0.6, jaw = 0.4", rig, "--weights"),
            vec({0.4, 0.6, 0.6, 0, 0}));
  // Later items win: everything at 0.1, then the left smile at 0.9.
  EXPECT_EQ(parse_weights("*=0.1,mouthSmile_L=0.9", rig, "--weights"),
            vec({0.1, 0.9, 0.1, 0.1, 0.1}));
  EXPECT_EQ(parse_weights("neutral", rig, "--weights"), Eigen::VectorXd::Zero(5));
  // ARKit shapes in Apple's spelling, and an unsided shape for both of the rig's halves.
  EXPECT_EQ(parse_weights("eyeBlinkLeft=1,jawOpen=0.2", rig, "--weights"), vec({0.2, 0, 0, 1, 0}));
  EXPECT_EQ(parse_weights("mouthSmile=0.6", rig, "--weights"), vec({0, 0.6, 0.6, 0, 0}));
}

TEST(WeightList, ABadNamedItemIsNamed) {
  const Rig rig = arkit_like();
  EXPECT_NE(error_of("jawOpen=0.4,noseSneer_L=0.2", rig)
                .find("--weights: 'noseSneer_L' matches "
                      "no target of rig 'little'"),
            std::string::npos);
  EXPECT_NE(error_of("jawOpen=0.4,0.2", rig).find("--weights: '0.2' is not NAMES=VALUE"),
            std::string::npos);
  EXPECT_NE(error_of("jawOpen=wide", rig)
                .find("--weights: 'jawOpen=wide': 'wide' is not a "
                      "finite number"),
            std::string::npos);
  EXPECT_NE(error_of(" =0.3", rig).find("--weights: ' =0.3' names no target before '='"),
            std::string::npos);
  EXPECT_NE(error_of("jawOpen=0.4,", rig).find("ends with a comma"), std::string::npos);
  // The rig's limits hold for named weights too.
  EXPECT_NE(error_of("jawOpen=1.5", rig).find("--weights: weight 'jawOpen' = 1.5"),
            std::string::npos);
  EXPECT_NE(error_of("*=0.3", arkit_like(WeightConstraint::kSimplex)).find("above 1"),
            std::string::npos);
}

}  // namespace
}  // namespace blendmetric
