#include "blendmetric/rig/arkit_names.h"

#include <algorithm>
#include <cctype>

namespace blendmetric {
namespace {

// The shapes whose Apple names end in Left/Right, by base name.
const std::vector<std::string>& sided_bases() {
  static const std::vector<std::string> b = {
      "eyeBlink",       "eyeLookDown",  "eyeLookIn",  "eyeLookOut",  "eyeLookUp",    "eyeSquint",
      "eyeWide",        "mouthSmile",   "mouthFrown", "mouthDimple", "mouthStretch", "mouthPress",
      "mouthLowerDown", "mouthUpperUp", "browDown",   "browOuterUp", "cheekSquint",  "noseSneer"};
  return b;
}

// Shapes Apple names once that ICT splits into halves.
const std::vector<std::string>& split_bases() {
  static const std::vector<std::string> b = {"browInnerUp", "cheekPuff"};
  return b;
}

const std::vector<std::string>& unsided_bases() {
  static const std::vector<std::string> b = {
      "jawForward",      "jawLeft",        "jawRight",       "jawOpen",
      "mouthClose",      "mouthFunnel",    "mouthPucker",    "mouthLeft",
      "mouthRight",      "mouthRollLower", "mouthRollUpper", "mouthShrugLower",
      "mouthShrugUpper", "browInnerUp",    "cheekPuff",      "tongueOut"};
  return b;
}

bool contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() > tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

}  // namespace

const std::vector<std::string>& arkit_shape_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& b : sided_bases()) {
      n.push_back(b + "Left");
      n.push_back(b + "Right");
    }
    for (const auto& b : unsided_bases()) n.push_back(b);
    return n;
  }();
  return names;
}

std::optional<ArkitShape> parse_arkit_name(const std::string& raw) {
  if (raw.empty()) return std::nullopt;
  std::string name = raw;
  // Capture apps capitalise the first letter ("EyeBlinkLeft").
  name[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(name[0])));
  std::string base = name;
  char side = 0;
  for (const auto& [suffix, s] : std::vector<std::pair<std::string, char>>{
           {"Left", 'L'}, {"Right", 'R'}, {"_L", 'L'}, {"_R", 'R'}, {"_l", 'L'}, {"_r", 'R'}}) {
    if (ends_with(name, suffix)) {
      base = name.substr(0, name.size() - suffix.size());
      side = s;
      break;
    }
  }
  if (side != 0 && (contains(sided_bases(), base) || contains(split_bases(), base)))
    return ArkitShape{base, side};
  // "mouthLeft", "jawRight" are unsided shapes whose names end in a side word.
  if (contains(unsided_bases(), name)) return ArkitShape{name, 0};
  if (contains(sided_bases(), name)) return ArkitShape{name, 0};  // a sided shape, no side
  return std::nullopt;
}

std::string apple_name(const ArkitShape& shape) {
  if (contains(sided_bases(), shape.base) && shape.side != 0)
    return shape.base + (shape.side == 'L' ? "Left" : "Right");
  return shape.base;
}

std::vector<std::pair<int, double>> resolve_arkit_target(const Rig& rig, const std::string& name) {
  if (const int k = rig.target_index(name); k >= 0) return {{k, 1.0}};
  const auto want = parse_arkit_name(name);
  if (!want) return {};
  int whole = -1, left = -1, right = -1;
  for (int k = 0; k < rig.num_targets(); ++k) {
    const auto have = parse_arkit_name(rig.target_names[static_cast<size_t>(k)]);
    if (!have || have->base != want->base) continue;
    if (have->side == want->side) return {{k, 1.0}};
    if (have->side == 0) whole = k;
    if (have->side == 'L') left = k;
    if (have->side == 'R') right = k;
  }
  if (want->side == 0 && left >= 0 && right >= 0) return {{left, 1.0}, {right, 1.0}};
  if (want->side != 0 && whole >= 0 && contains(split_bases(), want->base)) return {{whole, 0.5}};
  return {};
}

std::string arkit_region(const std::string& name) {
  const auto shape = parse_arkit_name(name);
  if (!shape) return "";
  for (const char* region : {"brow", "eye", "cheek", "nose", "jaw", "mouth", "tongue"}) {
    if (shape->base.rfind(region, 0) == 0) return region;
  }
  return "";
}

}  // namespace blendmetric
