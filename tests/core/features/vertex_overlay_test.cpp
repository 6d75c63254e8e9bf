#include "blendmetric/features/vertex_overlay.h"

#include <gtest/gtest.h>

namespace blendmetric {
namespace {

TEST(VertexOverlay, ResolutionFollowsTheFieldsUnitsAndTheFaceSize) {
  Positions box(2, 3);
  box << 0, 0, 0, 4, 2, 1;  // largest side 4
  EXPECT_DOUBLE_EQ(overlay_resolution(OverlayField::kDistance, box), 4e-6);
  EXPECT_DOUBLE_EQ(overlay_resolution(OverlayField::kDisplacement, box), 4e-6);
  EXPECT_DOUBLE_EQ(overlay_resolution(OverlayField::kMeanCurvature, box), 1e-6 / 4);
  EXPECT_DOUBLE_EQ(overlay_resolution(OverlayField::kSaliency, box), 1e-6 / 4);
  EXPECT_DOUBLE_EQ(overlay_resolution(OverlayField::kGaussCurvature, box), 1e-6 / 16);
  EXPECT_EQ(overlay_resolution(OverlayField::kNone, box), 0.0);
  EXPECT_DOUBLE_EQ(overlay_resolution(OverlayField::kDistance, Positions()), 1e-6);  // no size: 1
}

}  // namespace
}  // namespace blendmetric
