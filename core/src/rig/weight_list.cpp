#include "blendmetric/rig/weight_list.h"

#include <sstream>
#include <vector>

#include "blendmetric/io/csv.h"
#include "blendmetric/io/input_error.h"
#include "blendmetric/rig/weight_limits.h"

namespace blendmetric {

std::vector<double> parse_number_list(const std::string& text, const std::string& field) {
  std::vector<double> values;
  if (text.empty()) throw InputError(field + ": no numbers given");
  if (text.back() == ',')
    throw InputError(field + ": '" + text + "' ends with a comma (an empty number)");
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    double v;
    if (!parse_finite_double(item, v))
      throw InputError(field + ": '" + item + "' is not a finite number");
    values.push_back(v);
  }
  return values;
}

namespace {

// "NAMES=VALUE,...": every target 0 but those named, items applied in order.
Eigen::VectorXd parse_named_weights(const std::string& text, const Rig& rig,
                                    const std::string& field) {
  Eigen::VectorXd w = Eigen::VectorXd::Zero(rig.num_targets());
  if (text.back() == ',')
    throw InputError(field + ": '" + text + "' ends with a comma (an empty item)");
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const size_t eq = item.rfind('=');
    if (eq == std::string::npos) {
      throw InputError(field + ": '" + item +
                       "' is not NAMES=VALUE (named weights give each item a target, glob or "
                       "region and its value; the targets not named are 0)");
    }
    double v;
    if (!parse_finite_double(item.substr(eq + 1), v))
      throw InputError(field + ": '" + item + "': '" + item.substr(eq + 1) +
                       "' is not a finite number");
    // Spaces around a name are not part of it ("jawOpen=0.4, mouthClose=0.1").
    const size_t b = item.find_first_not_of(" \t"), e = item.find_last_not_of(" \t", eq - 1);
    if (b >= eq) throw InputError(field + ": '" + item + "' names no target before '='");
    for (int k : targets_named(rig, item.substr(b, e - b + 1), field)) w[k] = v;
  }
  return w;
}

}  // namespace

Eigen::VectorXd parse_weights(const std::string& text, const Rig& rig, const std::string& field) {
  if (text.empty()) throw InputError(field + ": no weights given");
  Eigen::VectorXd w;
  if (text == "neutral") {
    w = Eigen::VectorXd::Zero(rig.num_targets());
  } else if (text.find('=') != std::string::npos) {
    w = parse_named_weights(text, rig, field);
  } else {
    std::vector<double> values = parse_number_list(text, field);
    w = Eigen::Map<Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
  }
  check_weights(rig, w, field);
  return w;
}

}  // namespace blendmetric
