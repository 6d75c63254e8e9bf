#include "blendmetric/rig/expression_set.h"

#include <cstdio>
#include <set>

#include "blendmetric/io/atomic_file.h"
#include "blendmetric/io/csv.h"
#include "blendmetric/io/input_error.h"

namespace blendmetric {

int ExpressionSet::index_of(const std::string& id) const {
  for (size_t i = 0; i < ids.size(); ++i) {
    if (ids[i] == id) return static_cast<int>(i);
  }
  return -1;
}

bool glob_match(const std::string& pattern, const std::string& text) {
  size_t p = 0, t = 0, star = std::string::npos, mark = 0;
  while (t < text.size()) {
    if (p < pattern.size() && (pattern[p] == '?' || pattern[p] == text[t])) {
      ++p;
      ++t;
    } else if (p < pattern.size() && pattern[p] == '*') {
      star = p++;
      mark = t;
    } else if (star != std::string::npos) {
      p = star + 1;
      t = ++mark;
    } else {
      return false;
    }
  }
  while (p < pattern.size() && pattern[p] == '*') ++p;
  return p == pattern.size();
}

ExpressionSet read_expression_set(const std::filesystem::path& path, const Rig& rig,
                                  const std::vector<std::string>& extra_patterns) {
  const CsvTable table = read_csv(path);
  const std::string file = path.string();
  const int id_col = table.require_column("id");
  std::vector<int> target_of(table.header.size(), -1);
  std::vector<int> extra_cols;
  ExpressionSet set;
  for (size_t c = 0; c < table.header.size(); ++c) {
    if (static_cast<int>(c) == id_col) continue;
    const std::string& name = table.header[c];
    const int k = rig.target_index(name);
    if (k >= 0) {
      for (size_t d = 0; d < c; ++d) {
        if (target_of[d] == k) throw InputError(file, 1, "column '" + name + "' appears twice");
      }
      target_of[c] = k;
      continue;
    }
    bool extra = false;
    for (const auto& pat : extra_patterns) extra = extra || glob_match(pat, name);
    if (!extra) {
      throw InputError(file, 1, "column '" + name + "' is not a target of rig '" + rig.name + "'");
    }
    extra_cols.push_back(static_cast<int>(c));
    set.extra_names.push_back(name);
  }
  if (table.rows.empty()) throw InputError(file, 0, "no expressions");
  const Eigen::Index m = static_cast<Eigen::Index>(table.rows.size());
  set.weights = Eigen::MatrixXd::Zero(m, rig.num_targets());
  set.extra.resize(m, static_cast<Eigen::Index>(extra_cols.size()));
  std::set<std::string> seen;
  for (size_t r = 0; r < table.rows.size(); ++r) {
    const std::string& id = table.rows[r][id_col];
    if (id.empty()) throw InputError(file, table.row_lines[r], "empty id");
    if (!seen.insert(id).second) throw InputError(file, table.row_lines[r], "duplicate id '" + id + "'");
    set.ids.push_back(id);
    for (size_t c = 0; c < table.header.size(); ++c) {
      if (target_of[c] >= 0) set.weights(static_cast<Eigen::Index>(r), target_of[c]) = table.number(r, static_cast<int>(c));
    }
    for (size_t e = 0; e < extra_cols.size(); ++e) {
      set.extra(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(e)) = table.number(r, extra_cols[e]);
    }
    try {
      check_weights(rig, set.weights.row(static_cast<Eigen::Index>(r)).transpose(), "weights of '" + id + "'");
    } catch (const InputError& e) {
      throw InputError(file, table.row_lines[r], e.what());
    }
  }
  return set;
}

void write_expression_set(const std::filesystem::path& path, const Rig& rig, const ExpressionSet& set) {
  write_file_atomically(path, [&](std::ostream& out) {
    out << "id";
    for (const auto& n : rig.target_names) out << ',' << csv_escape(n);
    out << '\n';
    char buf[32];
    for (int i = 0; i < set.size(); ++i) {
      out << csv_escape(set.ids[i]);
      for (int k = 0; k < rig.num_targets(); ++k) {
        std::snprintf(buf, sizeof buf, ",%.10g", set.weights(i, k));
        out << buf;
      }
      out << '\n';
    }
  });
}

}  // namespace blendmetric
