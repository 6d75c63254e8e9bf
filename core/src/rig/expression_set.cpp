#include "blendmetric/rig/expression_set.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "blendmetric/io/atomic_file.h"
#include "blendmetric/io/csv.h"
#include "blendmetric/io/input_error.h"
#include "blendmetric/io/read_file.h"
#include "blendmetric/rig/arkit_names.h"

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

namespace {

// A take recorded by an ARKit face-capture app (Live Link Face: Timecode,
// BlendShapeCount, EyeBlinkLeft, ...): one expression per frame, columns mapped onto the
// rig's targets by ARKit shape (arkit_names.h); other columns (head and eye rotations)
// kept as extra data and reported.
ExpressionSet read_capture_take(const CsvTable& table, const Rig& rig) {
  const std::string& file = table.file;
  const int time_col = table.require_column("Timecode");
  const int count_col = table.column("BlendShapeCount");
  ExpressionSet set;
  std::vector<std::vector<std::pair<int, double>>> maps(table.header.size());
  std::vector<int> extra_cols;
  std::vector<char> mapped(static_cast<size_t>(rig.num_targets()), 0);
  std::string unmapped;
  for (size_t c = 0; c < table.header.size(); ++c) {
    if (static_cast<int>(c) == time_col || static_cast<int>(c) == count_col) continue;
    maps[c] = resolve_arkit_target(rig, table.header[c]);
    for (const auto& [k, share] : maps[c]) mapped[static_cast<size_t>(k)] = 1;
    if (maps[c].empty()) {
      extra_cols.push_back(static_cast<int>(c));
      set.extra_names.push_back(table.header[c]);
      unmapped += (unmapped.empty() ? "" : ", ") + table.header[c];
    }
  }
  if (table.rows.empty()) throw InputError(file, 0, "no frames");
  const Eigen::Index m = static_cast<Eigen::Index>(table.rows.size());
  set.weights = Eigen::MatrixXd::Zero(m, rig.num_targets());
  set.extra.resize(m, static_cast<Eigen::Index>(extra_cols.size()));
  std::set<std::string> seen;
  for (size_t r = 0; r < table.rows.size(); ++r) {
    // The timecode names the frame; frames sharing one (a dropped timecode) get a number.
    std::string id = table.rows[r][static_cast<size_t>(time_col)];
    if (id.empty() || seen.count(id)) id = "frame_" + std::to_string(r + 1);
    if (!seen.insert(id).second) throw InputError(file, table.row_lines[r], "duplicate frame id '" + id + "'");
    set.ids.push_back(id);
    for (size_t c = 0; c < maps.size(); ++c) {
      if (maps[c].empty()) continue;
      const double v = table.number(r, static_cast<int>(c));
      for (const auto& [k, share] : maps[c]) set.weights(static_cast<Eigen::Index>(r), k) += share * v;
    }
    for (size_t e = 0; e < extra_cols.size(); ++e) {
      double v;
      set.extra(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(e)) =
          parse_finite_double(table.rows[r][static_cast<size_t>(extra_cols[e])], v) ? v : std::nan("");
    }
    // Capture values are in [0, 1]; a sum of two halves or rounding may pass 1 slightly.
    Eigen::VectorXd w = set.weights.row(static_cast<Eigen::Index>(r)).transpose();
    w = project_weights(rig, w);
    set.weights.row(static_cast<Eigen::Index>(r)) = w.transpose();
  }
  int used = 0;
  for (char c : mapped) used += c;
  set.notes.push_back(file + ": capture take, " + std::to_string(m) + " frames; " + std::to_string(used) +
                      " of the rig's " + std::to_string(rig.num_targets()) + " targets driven");
  if (!unmapped.empty()) set.notes.push_back(file + ": columns matching no target (kept as data): " + unmapped);
  return set;
}

}  // namespace

bool is_capture_take(const CsvTable& table) {
  return table.column("id") < 0 && table.column("Timecode") >= 0 && table.column("BlendShapeCount") >= 0;
}

ExpressionSet read_expression_set(const std::filesystem::path& path, const Rig& rig,
                                  const std::vector<std::string>& extra_patterns) {
  const CsvTable table = read_csv(path);
  const std::string file = path.string();
  if (is_capture_take(table)) return read_capture_take(table, rig);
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
    // An empty extra cell is unknown (NaN): an expression appended without that column's
    // value (append_expression) keeps the file readable.
    for (size_t e = 0; e < extra_cols.size(); ++e) {
      set.extra(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(e)) =
          table.rows[r][static_cast<size_t>(extra_cols[e])].empty() ? std::nan("") : table.number(r, extra_cols[e]);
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

void append_expression(const std::filesystem::path& path, const Rig& rig, const std::string& id,
                       const Eigen::VectorXd& weights) {
  check_weights(rig, weights, "weights");
  if (id.empty()) throw InputError(path.string(), 0, "an expression needs an id");
  if (!std::filesystem::exists(path)) {
    ExpressionSet one;
    one.ids = {id};
    one.weights = weights.transpose();
    write_expression_set(path, rig, one);
    return;
  }
  const std::string text = read_file(path);
  const CsvTable t = parse_csv(text, path.string());
  if (t.header.empty() || t.header[0] != "id") throw InputError(path.string(), 1, "the first column must be 'id'");
  for (const auto& row : t.rows) {
    if (row[0] == id) throw InputError(path.string(), 0, "already has an expression '" + id + "'");
  }
  std::vector<int> target_of(t.header.size(), -1);
  bool any = false;
  for (size_t c = 1; c < t.header.size(); ++c) {
    target_of[c] = rig.target_index(t.header[c]);
    any = any || target_of[c] >= 0;
  }
  if (!any) {
    throw InputError(path.string(), 1, "no column is a target of rig '" + rig.name + "': an expression set of another rig");
  }
  for (int k = 0; k < rig.num_targets(); ++k) {
    if (weights[k] != 0 && std::find(target_of.begin(), target_of.end(), k) == target_of.end()) {
      throw InputError(path.string(), 1, "has no column for target '" + rig.target_names[static_cast<size_t>(k)] +
                                             "', which this expression uses");
    }
  }
  write_file_atomically(path, [&](std::ostream& out) {
    out << text;
    if (!text.empty() && text.back() != '\n') out << '\n';
    out << csv_escape(id);
    char buf[32];
    for (size_t c = 1; c < t.header.size(); ++c) {
      out << ',';
      if (target_of[c] >= 0) {
        std::snprintf(buf, sizeof buf, "%.10g", weights[target_of[c]]);
        out << buf;
      }
    }
    out << '\n';
  });
}

}  // namespace blendmetric
