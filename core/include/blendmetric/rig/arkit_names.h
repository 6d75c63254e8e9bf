// Apple's ARKit blendshape vocabulary under every spelling rigs use, as one vocabulary:
// Apple's own ("eyeBlinkLeft", "browInnerUp"), capture apps' capitalised CSV columns
// ("EyeBlinkLeft"), and ICT-FaceKit's ("eyeBlink_L", with browInnerUp and cheekPuff split
// into _L and _R halves). Presets, mirroring, the Studio's groups and the metrics look
// names up here, so a preset written for one spelling works on a rig using the other.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "blendmetric/rig/rig.h"

namespace blendmetric {

// An ARKit shape: its base name ("eyeBlink", "jawOpen", "browInnerUp") and side
// ('L', 'R', or 0 for a shape that has none, or a sided shape named without its side).
struct ArkitShape {
  std::string base;
  char side = 0;
  bool operator==(const ArkitShape&) const = default;
};

// The 52 shapes of Apple's ARKit (ARFaceAnchor.BlendShapeLocation), Apple spelling.
const std::vector<std::string>& arkit_shape_names();

// The shape `name` spells, in any of the spellings above; nullopt when it is not ARKit.
std::optional<ArkitShape> parse_arkit_name(const std::string& name);
// Apple's spelling of a shape ("eyeBlinkLeft"; "browInnerUp" for either half of ICT's).
std::string apple_name(const ArkitShape& shape);

// The rig's targets that realise `name` (any spelling), with coefficients, so that
// sum(coefficient * target) is the shape: the target of that exact name; else the rig's
// target of the same shape; an unsided shape on a rig that splits it into halves is both
// halves at 1; one half on a rig with a single target is that target at 0.5 (two halves
// at w add up to w). Empty when the rig has no such target.
std::vector<std::pair<int, double>> resolve_arkit_target(const Rig& rig, const std::string& name);

// The region of the face an ARKit name moves ("brow", "eye", "cheek", "nose", "jaw",
// "mouth", "tongue"), or "" when the name is not ARKit.
std::string arkit_region(const std::string& name);

}  // namespace blendmetric
