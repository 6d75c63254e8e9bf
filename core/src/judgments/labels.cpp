#include "blendmetric/judgments/labels.h"

#include "blendmetric/io/atomic_file.h"
#include "blendmetric/io/csv.h"
#include "blendmetric/io/input_error.h"

namespace blendmetric {

void write_labels(const std::filesystem::path& path, const ExpressionSet& e,
                  const std::vector<LabeledTriplet>& labels) {
  write_file_atomically(path, [&](std::ostream& out) {
    out << "ref,a,c,r,votes_a,votes_c\n";
    for (const auto& l : labels) {
      out << csv_escape(e.ids[l.ref]) << ',' << csv_escape(e.ids[l.a]) << ','
          << csv_escape(e.ids[l.c]) << ',' << l.r << ',' << l.votes_a << ',' << l.votes_c << '\n';
    }
  });
}

std::vector<LabeledTriplet> read_labels(const std::filesystem::path& path, const ExpressionSet& e) {
  const CsvTable t = read_csv(path);
  const int cr = t.require_column("ref"), ca = t.require_column("a"), cc = t.require_column("c"),
            crr = t.require_column("r");
  const int cva = t.column("votes_a"), cvc = t.column("votes_c");
  std::vector<LabeledTriplet> out;
  for (size_t row = 0; row < t.rows.size(); ++row) {
    auto id = [&](int col) { return expression_in_cell(e, t, row, col); };
    LabeledTriplet l{id(cr), id(ca), id(cc), 0, 0, 0};
    if (l.ref == l.a || l.ref == l.c || l.a == l.c) {
      throw InputError(t.file, t.row_lines[row], "a triplet needs three different expressions");
    }
    const long r = t.integer(row, crr);
    if (r != 0 && r != 1) throw InputError(t.file, t.row_lines[row], "column 'r': must be 0 or 1");
    l.r = static_cast<int>(r);
    if (cva >= 0) l.votes_a = static_cast<int>(t.integer(row, cva));
    if (cvc >= 0) l.votes_c = static_cast<int>(t.integer(row, cvc));
    if (l.votes_a < 0 || l.votes_c < 0)
      throw InputError(t.file, t.row_lines[row], "votes must be non-negative");
    out.push_back(l);
  }
  if (out.empty()) throw InputError(t.file, 0, "no labels");
  return out;
}

ExpressionSet label_expressions(const std::filesystem::path& path) {
  const CsvTable t = read_csv(path);
  ExpressionSet e;
  for (const char* col : {"ref", "a", "c"}) t.require_column(col);
  for (size_t row = 0; row < t.rows.size(); ++row) {
    for (const char* col : {"ref", "a", "c"}) {
      const std::string& id = t.rows[row][t.column(col)];
      if (e.index_of(id) < 0) e.ids.push_back(id);
    }
  }
  e.weights = Eigen::MatrixXd::Zero(e.size(), 0);
  return e;
}

void write_cblearn_triplets(const std::filesystem::path& path,
                            const std::vector<LabeledTriplet>& labels) {
  write_file_atomically(path, [&](std::ostream& out) {
    out << "anchor,near,far\n";
    for (const auto& l : labels) {
      out << l.ref << ',' << (l.r == 1 ? l.a : l.c) << ',' << (l.r == 1 ? l.c : l.a) << '\n';
    }
  });
}

}  // namespace blendmetric
