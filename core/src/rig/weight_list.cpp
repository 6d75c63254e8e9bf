#include "blendmetric/rig/weight_list.h"

#include <sstream>
#include <vector>

#include "blendmetric/io/csv.h"
#include "blendmetric/io/input_error.h"

namespace blendmetric {

Eigen::VectorXd parse_weights(const std::string& text, const Rig& rig, const std::string& field) {
  std::vector<double> values;
  if (text.empty()) throw InputError(field + ": no weights given");
  if (text.back() == ',')
    throw InputError(field + ": '" + text + "' ends with a comma (an empty weight)");
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    double v;
    if (!parse_finite_double(item, v))
      throw InputError(field + ": '" + item + "' is not a finite number");
    values.push_back(v);
  }
  Eigen::VectorXd w =
      Eigen::Map<Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
  check_weights(rig, w, field);
  return w;
}

}  // namespace blendmetric
