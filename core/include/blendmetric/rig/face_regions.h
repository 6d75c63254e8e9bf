// Regions of a face (brow, eye, cheek, nose, jaw, mouth), so a distance can see where on
// the face a change happens. Each region is split into the rig's left and right halves.
//
// Where they come from, in order:
//   1. the rig's own regions (Rig::regions: rig.json "regions", the sample face);
//   2. the targets' names: ARKit names, Apple's (eyeBlinkLeft) or ICT's (eyeBlink_L),
//      give each target a group by its prefix (brow*, eye*, cheek*, nose*, jaw*,
//      mouth*); a vertex belongs to the group whose targets move it most, if any target
//      moves it by at least kRegionMotionShare of the rig's large motions;
//   3. otherwise none: region features are then 0 and only the whole-face terms remain.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "blendmetric/rig/rig.h"

namespace blendmetric {

inline constexpr int kNumRegionGroups = 6;
// The region vocabulary, in feature order.
const std::array<std::string, kNumRegionGroups>& region_group_names();

// The group index of an ARKit-style target name (by its prefix, case-sensitive as
// ARKit writes it: "browDown_L", "browDownLeft", "mouthSmile_L", "jawOpen"), or -1
// (e.g. "PupilDilate_L", "tongueOut", "happy").
int arkit_region_group(const std::string& target_name);

// A vertex counts as moved when its largest displacement is at least this share of the
// 99th percentile of the largest displacements over the feature region.
inline constexpr double kRegionMotionShare = 0.05;

struct FaceRegions {
  // Per vertex of the mesh: the group index, or -1 (in no region).
  std::vector<int> group;
  // Per vertex: 0 for the side with x at or below the middle of the feature region's
  // bounding box, 1 above.
  std::vector<int> side;
  std::string source;  // "rig", "target names" or "none"
};

// Assigns each of `vertices` to the group whose fields move it most. `fields`: one
// displacement field per column (3N rows, row 3i+c as Rig::deltas, which can be passed
// as it is); field_group[f]: the group of column f, or -1 to skip it. Vertices outside
// `vertices`, or moved less than kRegionMotionShare of the 99th percentile, get -1.
std::vector<int> regions_from_motion(const Eigen::MatrixXd& fields,
                                     const std::vector<int>& field_group,
                                     const std::vector<int>& vertices, int num_vertices);

// The rig's regions by the rules above; sides split at the middle of the feature region's
// x extent.
FaceRegions face_regions(const Rig& rig);

}  // namespace blendmetric
