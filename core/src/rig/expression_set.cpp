#include "blendmetric/rig/expression_set.h"

#include <algorithm>
#include <cctype>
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
    if (!seen.insert(id).second)
      throw InputError(file, table.row_lines[r], "duplicate frame id '" + id + "'");
    set.ids.push_back(id);
    for (size_t c = 0; c < maps.size(); ++c) {
      if (maps[c].empty()) continue;
      const double v = table.number(r, static_cast<int>(c));
      for (const auto& [k, share] : maps[c])
        set.weights(static_cast<Eigen::Index>(r), k) += share * v;
    }
    for (size_t e = 0; e < extra_cols.size(); ++e) {
      double v;
      set.extra(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(e)) =
          parse_finite_double(table.rows[r][static_cast<size_t>(extra_cols[e])], v) ? v
                                                                                    : std::nan("");
    }
    // Capture values are in [0, 1]; a sum of two halves or rounding may pass 1 slightly.
    Eigen::VectorXd w = set.weights.row(static_cast<Eigen::Index>(r)).transpose();
    w = project_weights(rig, w);
    set.weights.row(static_cast<Eigen::Index>(r)) = w.transpose();
  }
  int used = 0;
  for (char c : mapped) used += c;
  set.notes.push_back(file + ": capture take, " + std::to_string(m) + " frames; " +
                      std::to_string(used) + " of the rig's " + std::to_string(rig.num_targets()) +
                      " targets driven");
  if (!unmapped.empty())
    set.notes.push_back(file + ": columns matching no target (kept as data): " + unmapped);
  return set;
}

}  // namespace

bool is_capture_take(const CsvTable& table) {
  return table.column("id") < 0 && table.column("Timecode") >= 0 &&
         table.column("BlendShapeCount") >= 0;
}

int expression_in_cell(const ExpressionSet& set, const CsvTable& table, size_t row, int col) {
  const std::string& id = table.rows[row][static_cast<size_t>(col)];
  const int i = set.index_of(id);
  if (i < 0) {
    throw InputError(table.file, table.row_lines[row],
                     "column '" + table.header[static_cast<size_t>(col)] +
                         "': unknown expression id '" + id + "'");
  }
  return i;
}

namespace {

// Levenshtein distance of a and b, stopping early: > 1 is reported as 2.
int edits_up_to_one(const std::string& a, const std::string& b) {
  if (a == b) return 0;
  const size_t n = a.size(), m = b.size();
  if (n > m + 1 || m > n + 1) return 2;
  size_t i = 0;
  while (i < n && i < m && a[i] == b[i]) ++i;
  // After the first difference the rest must match for one substitution, insertion or deletion.
  if (n == m) return a.compare(i + 1, std::string::npos, b, i + 1, std::string::npos) == 0 ? 1 : 2;
  if (n > m) return a.compare(i + 1, std::string::npos, b, i, std::string::npos) == 0 ? 1 : 2;
  return a.compare(i, std::string::npos, b, i + 1, std::string::npos) == 0 ? 1 : 2;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// The target a non-target column name was probably meant to be, or -1: equal but for
// case, or (for names of 5 characters or more) one edit away from a target that has no
// column of its own.
int misspelt_target(const Rig& rig, const std::string& name, const std::vector<char>& has_column) {
  for (int k = 0; k < rig.num_targets(); ++k) {
    const std::string& t = rig.target_names[static_cast<size_t>(k)];
    if (lower(t) == lower(name)) return k;
    if (!has_column[static_cast<size_t>(k)] && name.size() >= 5 && edits_up_to_one(t, name) == 1)
      return k;
  }
  return -1;
}

}  // namespace

ExpressionSet ExpressionSet::subset(const std::vector<int>& rows) const {
  ExpressionSet out;
  out.extra_names = extra_names;
  out.text_names = text_names;
  out.notes = notes;
  out.weights.resize(static_cast<Eigen::Index>(rows.size()), weights.cols());
  out.extra.resize(static_cast<Eigen::Index>(rows.size()), extra.cols());
  for (size_t i = 0; i < rows.size(); ++i) {
    const Eigen::Index r = rows[i];
    out.ids.push_back(ids[static_cast<size_t>(r)]);
    out.weights.row(static_cast<Eigen::Index>(i)) = weights.row(r);
    if (extra.cols() > 0) out.extra.row(static_cast<Eigen::Index>(i)) = extra.row(r);
    if (!text_names.empty()) out.text.push_back(text[static_cast<size_t>(r)]);
  }
  return out;
}

ExtraColumns extra_columns(const ExpressionSet& set, const std::vector<std::string>& patterns) {
  ExtraColumns out;
  std::vector<Eigen::Index> cols;
  auto matches = [&](const std::string& name) {
    for (const auto& p : patterns) {
      if (glob_match(p, name)) return true;
    }
    return false;
  };
  for (size_t c = 0; c < set.extra_names.size(); ++c) {
    if (!matches(set.extra_names[c])) continue;
    out.names.push_back(set.extra_names[c]);
    cols.push_back(static_cast<Eigen::Index>(c));
  }
  for (const auto& name : set.text_names) {
    if (matches(name)) throw InputError("column '" + name + "': holds text, not numbers");
  }
  if (cols.empty()) {
    std::string list;
    for (const auto& p : patterns) list += (list.empty() ? "" : ", ") + p;
    throw InputError("no numeric column of the expressions matches " + list);
  }
  out.values.resize(set.size(), static_cast<Eigen::Index>(cols.size()));
  for (size_t j = 0; j < cols.size(); ++j)
    out.values.col(static_cast<Eigen::Index>(j)) = set.extra.col(cols[j]);
  return out;
}

ExpressionSet read_expression_set(const std::filesystem::path& path, const Rig& rig) {
  const CsvTable table = read_csv(path);
  const std::string file = path.string();
  if (is_capture_take(table)) return read_capture_take(table, rig);
  const int id_col = table.require_column("id");
  std::vector<int> target_of(table.header.size(), -1);
  std::vector<char> has_column(static_cast<size_t>(rig.num_targets()), 0);
  for (size_t c = 0; c < table.header.size(); ++c) {
    if (static_cast<int>(c) == id_col) continue;
    const std::string& name = table.header[c];
    const int k = rig.target_index(name);
    if (k < 0) continue;
    if (has_column[static_cast<size_t>(k)])
      throw InputError(file, 1, "column '" + name + "' appears twice");
    target_of[c] = k;
    has_column[static_cast<size_t>(k)] = 1;
  }
  // Every other column is data, numeric when each of its non-empty cells is a number.
  std::vector<int> extra_cols, text_cols;
  ExpressionSet set;
  for (size_t c = 0; c < table.header.size(); ++c) {
    if (static_cast<int>(c) == id_col || target_of[c] >= 0) continue;
    const std::string& name = table.header[c];
    const int meant = misspelt_target(rig, name, has_column);
    if (meant >= 0) {
      throw InputError(file, 1,
                       "column '" + name + "' is not a target of rig '" + rig.name +
                           "'; did you mean '" + rig.target_names[static_cast<size_t>(meant)] +
                           "'?");
    }
    bool numeric = true;
    for (const auto& row : table.rows) {
      double v;
      const std::string& cell = row[c];
      numeric = numeric && (cell.empty() || parse_finite_double(cell, v));
    }
    (numeric ? extra_cols : text_cols).push_back(static_cast<int>(c));
    (numeric ? set.extra_names : set.text_names).push_back(name);
  }
  if (table.rows.empty()) throw InputError(file, 0, "no expressions");
  const Eigen::Index m = static_cast<Eigen::Index>(table.rows.size());
  set.weights = Eigen::MatrixXd::Zero(m, rig.num_targets());
  set.extra.resize(m, static_cast<Eigen::Index>(extra_cols.size()));
  std::set<std::string> seen;
  for (size_t r = 0; r < table.rows.size(); ++r) {
    const std::string& id = table.rows[r][id_col];
    if (id.empty()) throw InputError(file, table.row_lines[r], "empty id");
    if (!seen.insert(id).second)
      throw InputError(file, table.row_lines[r], "duplicate id '" + id + "'");
    set.ids.push_back(id);
    for (size_t c = 0; c < table.header.size(); ++c) {
      if (target_of[c] >= 0)
        set.weights(static_cast<Eigen::Index>(r), target_of[c]) =
            table.number(r, static_cast<int>(c));
    }
    // An empty extra cell is unknown (NaN): an expression appended without that column's
    // value (append_expression) keeps the file readable.
    for (size_t e = 0; e < extra_cols.size(); ++e) {
      set.extra(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(e)) =
          table.rows[r][static_cast<size_t>(extra_cols[e])].empty()
              ? std::nan("")
              : table.number(r, extra_cols[e]);
    }
    if (!text_cols.empty()) {
      std::vector<std::string> cells;
      for (int c : text_cols) cells.push_back(table.rows[r][static_cast<size_t>(c)]);
      set.text.push_back(std::move(cells));
    }
    try {
      check_weights(rig, set.weights.row(static_cast<Eigen::Index>(r)).transpose(),
                    "weights of '" + id + "'");
    } catch (const InputError& e) {
      throw InputError(file, table.row_lines[r], e.what());
    }
  }
  std::vector<std::string> data = set.extra_names;
  data.insert(data.end(), set.text_names.begin(), set.text_names.end());
  if (!data.empty()) {
    std::string list;
    for (const auto& d : data) list += (list.empty() ? "" : ", ") + d;
    set.notes.push_back(file + ": " + std::to_string(data.size()) + " column" +
                        (data.size() == 1 ? "" : "s") + " not targets of rig '" + rig.name +
                        "', kept as data: " + list);
  }
  return set;
}

void write_expression_set(const std::filesystem::path& path, const Rig& rig,
                          const ExpressionSet& set) {
  write_file_atomically(path, [&](std::ostream& out) {
    out << "id";
    for (const auto& n : rig.target_names) out << ',' << csv_escape(n);
    for (const auto& n : set.extra_names) out << ',' << csv_escape(n);
    for (const auto& n : set.text_names) out << ',' << csv_escape(n);
    out << '\n';
    char buf[32];
    for (int i = 0; i < set.size(); ++i) {
      out << csv_escape(set.ids[i]);
      for (int k = 0; k < rig.num_targets(); ++k) {
        std::snprintf(buf, sizeof buf, ",%.10g", set.weights(i, k));
        out << buf;
      }
      for (Eigen::Index e = 0; e < set.extra.cols(); ++e) {
        out << ',';
        if (std::isfinite(set.extra(i, e))) {
          std::snprintf(buf, sizeof buf, "%.10g", set.extra(i, e));
          out << buf;
        }
      }
      for (size_t t = 0; t < set.text_names.size(); ++t)
        out << ',' << csv_escape(set.text[static_cast<size_t>(i)][t]);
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
  if (t.header.empty() || t.header[0] != "id")
    throw InputError(path.string(), 1, "the first column must be 'id'");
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
    throw InputError(
        path.string(), 1,
        "no column is a target of rig '" + rig.name + "': an expression set of another rig");
  }
  for (int k = 0; k < rig.num_targets(); ++k) {
    if (weights[k] != 0 && std::find(target_of.begin(), target_of.end(), k) == target_of.end()) {
      throw InputError(path.string(), 1,
                       "has no column for target '" + rig.target_names[static_cast<size_t>(k)] +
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
