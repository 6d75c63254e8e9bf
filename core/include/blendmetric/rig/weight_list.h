// Weight vectors written as text ("w1,w2,..."), as the command line and the Studio take them.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "blendmetric/rig/rig.h"

namespace blendmetric {

// Parses "w1,w2,..." and checks it against the rig (length, finiteness, constraint).
// Throws InputError naming `field` ("--weights: 'x' is not a finite number", ...).
Eigen::VectorXd parse_weights(const std::string& text, const Rig& rig, const std::string& field);

// Parses "x1,x2,..." into finite numbers; InputError naming `field` as parse_weights.
std::vector<double> parse_number_list(const std::string& text, const std::string& field);

}  // namespace blendmetric
