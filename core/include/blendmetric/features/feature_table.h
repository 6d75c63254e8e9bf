// features.csv: `id,<feature names>`, one row of numbers per expression.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace blendmetric {

struct FeatureTable {
  std::vector<std::string> ids;
  std::vector<std::string> names;
  Eigen::MatrixXd values;  // ids x names

  int index_of(const std::string& id) const;  // -1 if absent
};

// Reads a features file. With `required` non-empty, those columns must all be present
// (an error names the first missing one) and the table keeps exactly them, in that
// order. Cells must be finite numbers; ids unique. Errors name file, line and column.
FeatureTable read_feature_table(const std::filesystem::path& path,
                                const std::vector<std::string>& required = {});
// Writes atomically with 12 significant digits.
void write_feature_table(const std::filesystem::path& path, const std::string& id_header,
                         const FeatureTable& table);

}  // namespace blendmetric
