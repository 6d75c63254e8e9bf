#include "blendmetric/features/feature_table.h"

#include <cstdio>
#include <set>

#include "blendmetric/io/atomic_file.h"
#include "blendmetric/io/csv.h"
#include "blendmetric/io/input_error.h"

namespace blendmetric {

int FeatureTable::index_of(const std::string& id) const {
  for (size_t i = 0; i < ids.size(); ++i) {
    if (ids[i] == id) return static_cast<int>(i);
  }
  return -1;
}

FeatureTable read_feature_table(const std::filesystem::path& path,
                                const std::vector<std::string>& required) {
  const CsvTable t = read_csv(path);
  const int id_col = t.require_column("id");
  std::vector<int> cols;
  FeatureTable out;
  if (required.empty()) {
    for (size_t c = 0; c < t.header.size(); ++c) {
      if (static_cast<int>(c) == id_col) continue;
      cols.push_back(static_cast<int>(c));
      out.names.push_back(t.header[c]);
    }
  } else {
    for (const auto& name : required) cols.push_back(t.require_column(name));
    out.names = required;
  }
  if (t.rows.empty()) throw InputError(t.file, 0, "no rows");
  out.values.resize(static_cast<Eigen::Index>(t.rows.size()),
                    static_cast<Eigen::Index>(cols.size()));
  std::set<std::string> seen;
  for (size_t r = 0; r < t.rows.size(); ++r) {
    const std::string& id = t.rows[r][id_col];
    if (!seen.insert(id).second)
      throw InputError(t.file, t.row_lines[r], "duplicate id '" + id + "'");
    out.ids.push_back(id);
    for (size_t c = 0; c < cols.size(); ++c) {
      out.values(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = t.number(r, cols[c]);
    }
  }
  return out;
}

void write_feature_table(const std::filesystem::path& path, const std::string& id_header,
                         const FeatureTable& t) {
  write_file_atomically(path, [&](std::ostream& out) {
    out << id_header;
    for (const auto& n : t.names) out << ',' << csv_escape(n);
    out << '\n';
    char buf[40];
    for (Eigen::Index i = 0; i < t.values.rows(); ++i) {
      out << csv_escape(t.ids[static_cast<size_t>(i)]);
      for (Eigen::Index j = 0; j < t.values.cols(); ++j) {
        std::snprintf(buf, sizeof buf, ",%.12g", t.values(i, j));
        out << buf;
      }
      out << '\n';
    }
  });
}

}  // namespace blendmetric
