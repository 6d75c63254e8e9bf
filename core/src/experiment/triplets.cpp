#include "blendmetric/experiment/triplets.h"

#include <cstdio>
#include <set>

#include "blendmetric/io/atomic_file.h"
#include "blendmetric/io/csv.h"
#include "blendmetric/io/input_error.h"
#include "blendmetric/metric/vertex_distance.h"

namespace blendmetric {

std::vector<Triplet> all_triplets(const Rig& rig, const ExpressionSet& e, double min_distance) {
  const int m = e.size();
  const VertexDistance dist(rig);
  Eigen::MatrixXd d(m, m);
  for (int i = 0; i < m; ++i) {
    d(i, i) = 0;
    for (int j = i + 1; j < m; ++j) {
      d(i, j) = d(j, i) = dist(e.weights.row(i).transpose(), e.weights.row(j).transpose());
    }
  }
  std::vector<Triplet> out;
  for (int r = 0; r < m; ++r) {
    for (int a = 0; a < m; ++a) {
      if (a == r || d(r, a) < min_distance) continue;
      for (int c = a + 1; c < m; ++c) {
        if (c == r || d(r, c) < min_distance || d(a, c) < min_distance) continue;
        out.push_back({r, a, c});
      }
    }
  }
  return out;
}

void write_triplets(const std::filesystem::path& path, const ExpressionSet& e,
                    const std::vector<Triplet>& triplets) {
  write_file_atomically(path, [&](std::ostream& out) {
    out << "triplet,ref,a,c\n";
    const int digits = std::max<int>(4, static_cast<int>(std::to_string(triplets.size()).size()));
    char id[64];
    for (size_t t = 0; t < triplets.size(); ++t) {
      std::snprintf(id, sizeof id, "q%0*zu", std::min(digits, 20), t + 1);
      out << id << ',' << csv_escape(e.ids[triplets[t].ref]) << ','
          << csv_escape(e.ids[triplets[t].a]) << ',' << csv_escape(e.ids[triplets[t].c]) << '\n';
    }
  });
}

std::vector<Triplet> read_triplets(const std::filesystem::path& path, const ExpressionSet& e,
                                   std::vector<std::string>* triplet_ids) {
  const CsvTable t = read_csv(path);
  const int ct = t.require_column("triplet"), cr = t.require_column("ref"),
            ca = t.require_column("a"), cc = t.require_column("c");
  std::vector<Triplet> out;
  std::set<std::string> seen;
  auto lookup = [&](size_t row, int col) { return expression_in_cell(e, t, row, col); };
  for (size_t r = 0; r < t.rows.size(); ++r) {
    Triplet q{lookup(r, cr), lookup(r, ca), lookup(r, cc)};
    if (q.ref == q.a || q.ref == q.c || q.a == q.c) {
      throw InputError(t.file, t.row_lines[r], "a triplet needs three different expressions");
    }
    if (!seen.insert(t.rows[r][ct]).second) {
      throw InputError(t.file, t.row_lines[r], "duplicate triplet id '" + t.rows[r][ct] + "'");
    }
    out.push_back(q);
    if (triplet_ids) triplet_ids->push_back(t.rows[r][ct]);
  }
  if (out.empty()) throw InputError(t.file, 0, "no triplets");
  return out;
}

}  // namespace blendmetric
