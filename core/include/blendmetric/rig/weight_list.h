// Weight vectors written as text, as the command line and the Studio take them: a number
// per target ("0.3,0,0.25"), named ("jawOpen=0.4,mouthSmile_*=0.6": the targets not named
// are 0), or "neutral".
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "blendmetric/rig/rig.h"

namespace blendmetric {

// The three forms in a few words, for help texts.
inline constexpr char kWeightsSyntax[] =
    "w1,...,wn (one per target), NAMES=V,... (targets, globs or regions; the others 0) or "
    "neutral";

// Parses weights and checks them against the rig (length, finiteness, constraint). Three
// forms: "w1,w2,...,wn", one number per target in the rig's order; "NAMES=V,...", where
// NAMES is a target, a glob or an ARKit region as targets_named() (weight_limits.h) takes
// it, every target it matches gets V, later items override earlier ones and the targets
// never named are 0 (a target whose name holds ',' cannot be named so); and
// "neutral", every weight 0. Throws InputError naming `field` ("--weights: 'x' is not a
// finite number", "... matches no target of rig ...", ...).
Eigen::VectorXd parse_weights(const std::string& text, const Rig& rig, const std::string& field);

// Parses "x1,x2,..." into finite numbers; InputError naming `field` as parse_weights.
std::vector<double> parse_number_list(const std::string& text, const std::string& field);

}  // namespace blendmetric
