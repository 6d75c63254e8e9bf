#include "blendmetric/rig/weight_list.h"

#include <sstream>
#include <vector>

#include "blendmetric/io/csv.h"
#include "blendmetric/io/input_error.h"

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

Eigen::VectorXd parse_weights(const std::string& text, const Rig& rig, const std::string& field) {
  if (text.empty()) throw InputError(field + ": no weights given");
  std::vector<double> values = parse_number_list(text, field);
  Eigen::VectorXd w =
      Eigen::Map<Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
  check_weights(rig, w, field);
  return w;
}

}  // namespace blendmetric
