#include "blendmetric/experiment/hit_design.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <set>

#include "blendmetric/io/atomic_file.h"
#include "blendmetric/io/csv.h"
#include "blendmetric/io/input_error.h"
#include "seeded_random.h"

namespace blendmetric {
namespace {

using detail::SeededRandom;

void check_design(int num_triplets, const HitDesignOptions& o) {
  const int originals = o.questions_per_hit - o.controls_per_hit;
  auto bad = [](const std::string& what) { throw InputError("HIT design: " + what); };
  if (num_triplets <= 0) bad("no triplets");
  if (o.questions_per_hit < 1) bad("questions_per_hit must be at least 1");
  if (o.controls_per_hit < 0) bad("controls_per_hit must not be negative");
  if (originals < 1) bad("no room for original questions (controls_per_hit >= questions_per_hit)");
  if (o.controls_per_hit > originals) bad("more control questions than originals to repeat");
  if (o.votes_per_triplet < 1) bad("votes_per_triplet must be at least 1");
  if (o.min_control_gap < 1) bad("min_control_gap must be at least 1");
  if (o.controls_per_hit > 0 && originals < o.min_control_gap) {
    bad("min_control_gap " + std::to_string(o.min_control_gap) + " does not fit " +
        std::to_string(originals) + " original questions");
  }
  if (num_triplets < originals) {
    // One HIT only and nothing to fill it with: the HIT would show a triplet twice.
    bad(std::to_string(num_triplets) + " triplets cannot fill one HIT of " +
        std::to_string(originals) + " original questions");
  }
}

// Control positions (sorted) such that the i-th control has at least i + 1 originals at
// least `gap` positions before it.
std::vector<int> control_positions(int questions, int controls, int gap, SeededRandom& rng) {
  // Hall's condition for nested prefixes: the i-th control needs i + 1 originals at
  // positions <= pos[i] - gap, where the earlier controls also take positions.
  auto feasible = [&](const std::vector<int>& pos) {
    for (int i = 0; i < controls; ++i) {
      const int last = pos[i] - gap;
      if (last < 0) return false;
      int controls_in_prefix = 0;
      for (int j = 0; j < i; ++j) controls_in_prefix += pos[j] <= last;
      if (last + 1 - controls_in_prefix < i + 1) return false;
    }
    return true;
  };
  std::vector<int> all(questions);
  for (int q = 0; q < questions; ++q) all[q] = q;
  for (int attempt = 0; attempt < 1000; ++attempt) {
    rng.shuffle(all);
    std::vector<int> pos(all.begin(), all.begin() + controls);
    std::sort(pos.begin(), pos.end());
    if (feasible(pos)) return pos;
  }
  std::vector<int> pos(controls);  // all at the end: feasible whenever originals >= gap
  for (int i = 0; i < controls; ++i) pos[i] = questions - controls + i;
  return pos;
}

Hit make_hit(const std::vector<int>& originals, const HitDesignOptions& o, SeededRandom& rng) {
  Hit hit;
  hit.questions.resize(o.questions_per_hit);
  const std::vector<int> cpos =
      control_positions(o.questions_per_hit, o.controls_per_hit, o.min_control_gap, rng);
  std::vector<char> is_control(o.questions_per_hit, 0);
  for (int p : cpos) is_control[p] = 1;
  size_t next = 0;
  for (int p = 0; p < o.questions_per_hit; ++p) {
    if (is_control[p]) continue;
    hit.questions[p].triplet = originals[next++];
    hit.questions[p].swapped = rng.bernoulli(0.5);
  }
  std::vector<char> repeated(o.questions_per_hit, 0);
  for (int p : cpos) {
    std::vector<int> eligible;
    for (int q = 0; q + o.min_control_gap <= p; ++q) {
      if (!is_control[q] && !repeated[q]) eligible.push_back(q);
    }
    // Non-empty by construction of control_positions (nested prefixes, greedy is exact).
    const int q = eligible[rng.index(static_cast<int>(eligible.size()))];
    repeated[q] = 1;
    HitQuestion& c = hit.questions[p];
    c.triplet = hit.questions[q].triplet;
    c.swapped = !hit.questions[q].swapped;
    c.control = true;
    c.repeats = q;
  }
  return hit;
}

}  // namespace

HitPlan plan_hits(int num_triplets, const HitDesignOptions& o) {
  check_design(num_triplets, o);
  SeededRandom rng(o.seed);
  const int per_hit = o.questions_per_hit - o.controls_per_hit;
  std::vector<int> order(num_triplets);
  for (int t = 0; t < num_triplets; ++t) order[t] = t;
  rng.shuffle(order);
  const int num_hits = (num_triplets + per_hit - 1) / per_hit;
  HitPlan plan;
  plan.votes_per_triplet = o.votes_per_triplet;
  plan.hits.reserve(num_hits);
  char id[32];
  for (int h = 0; h < num_hits; ++h) {
    const int begin = h * per_hit, end = std::min(num_triplets, begin + per_hit);
    std::vector<int> originals(order.begin() + begin, order.begin() + end);
    if (end - begin < per_hit) {
      // Fill from one other HIT's originals (distinct, none already in this HIT), so
      // the two HITs are the only pair sharing triplets.
      const int source = rng.index(h);
      std::vector<int> others(order.begin() + source * per_hit,
                              order.begin() + (source + 1) * per_hit);
      rng.shuffle(others);
      others.resize(per_hit - (end - begin));
      originals.insert(originals.end(), others.begin(), others.end());
      rng.shuffle(originals);
    }
    Hit hit = make_hit(originals, o, rng);
    std::snprintf(id, sizeof id, "h%04d", h + 1);
    hit.id = id;
    plan.hits.push_back(std::move(hit));
  }
  return plan;
}

Hit compose_hit(const std::vector<int>& originals, const HitDesignOptions& o, std::uint64_t seed) {
  const int per_hit = o.questions_per_hit - o.controls_per_hit;
  check_design(std::max(per_hit, 1), o);
  if (static_cast<int>(originals.size()) != per_hit) {
    throw InputError("HIT design: a HIT needs " + std::to_string(per_hit) +
                     " original questions, " + std::to_string(originals.size()) + " given");
  }
  SeededRandom rng(seed);
  return make_hit(originals, o, rng);
}

std::vector<HitAssignment> assign_workers(const HitPlan& plan, const std::vector<double>& activity,
                                          std::uint64_t seed) {
  const int workers = static_cast<int>(activity.size());
  const int k = plan.votes_per_triplet;
  for (double a : activity) {
    if (!(a > 0) || !std::isfinite(a)) throw InputError("worker activity must be positive");
  }
  if (k < 1) throw InputError("HIT plan: votes_per_triplet must be at least 1");
  int num_triplets = 0;
  for (const Hit& h : plan.hits) {
    for (const HitQuestion& q : h.questions) num_triplets = std::max(num_triplets, q.triplet + 1);
  }
  SeededRandom rng(seed);
  // HITs sharing triplets with others (the filler HIT and its source) go first, while
  // the whole pool is still free for them.
  std::vector<int> shows(num_triplets, 0), shared(plan.hits.size(), 0);
  for (const Hit& h : plan.hits) {
    std::set<int> ts;
    for (const HitQuestion& q : h.questions) ts.insert(q.triplet);
    for (int t : ts) ++shows[t];
  }
  for (size_t h = 0; h < plan.hits.size(); ++h) {
    for (const HitQuestion& q : plan.hits[h].questions)
      shared[h] += !q.control && shows[q.triplet] > 1;
  }
  std::vector<int> hit_order(plan.hits.size());
  for (size_t h = 0; h < hit_order.size(); ++h) hit_order[h] = static_cast<int>(h);
  std::stable_sort(hit_order.begin(), hit_order.end(),
                   [&](int x, int y) { return shared[x] > shared[y]; });
  std::vector<std::vector<int>> seen_by(num_triplets);
  std::vector<int> blocked(workers, -1);  // HIT index that last blocked the worker
  std::vector<std::pair<double, int>> keys;
  std::vector<std::vector<int>> chosen(plan.hits.size());
  for (const int h : hit_order) {
    for (const HitQuestion& q : plan.hits[h].questions) {
      for (int w : seen_by[q.triplet]) blocked[w] = h;
    }
    // Weighted sampling without replacement (Efraimidis-Spirakis): the k largest
    // log(u) / activity among eligible workers.
    keys.clear();
    for (int w = 0; w < workers; ++w) {
      double u = rng.uniform();
      if (blocked[w] == h) continue;
      while (u <= 0) u = rng.uniform();
      keys.emplace_back(std::log(u) / activity[w], w);
    }
    if (static_cast<int>(keys.size()) < k) {
      throw InputError("HIT plan: " + std::to_string(workers) + " workers cannot give HIT " +
                       plan.hits[h].id + " " + std::to_string(k) +
                       " distinct workers who have not seen its triplets");
    }
    std::partial_sort(keys.begin(), keys.begin() + k, keys.end(), [](const auto& x, const auto& y) {
      return x.first > y.first || (x.first == y.first && x.second < y.second);
    });
    std::set<int> triplets;
    for (const HitQuestion& q : plan.hits[h].questions) triplets.insert(q.triplet);
    for (int i = 0; i < k; ++i) {
      const int w = keys[i].second;
      chosen[h].push_back(w);
      for (int t : triplets) seen_by[t].push_back(w);
    }
  }
  std::vector<HitAssignment> out;
  out.reserve(plan.hits.size() * k);
  for (size_t h = 0; h < plan.hits.size(); ++h) {
    for (int w : chosen[h]) out.push_back({static_cast<int>(h), w});
  }
  return out;
}

void write_hit_plan(const std::filesystem::path& path, const HitPlan& plan, const ExpressionSet& e,
                    const std::vector<Triplet>& triplets,
                    const std::vector<std::string>& triplet_ids) {
  if (triplet_ids.size() != triplets.size()) {
    throw std::invalid_argument("write_hit_plan: one id per triplet expected");
  }
  write_file_atomically(path, [&](std::ostream& out) {
    out << "hit,question,triplet,ref,a,c,control,repeats\n";
    for (const Hit& h : plan.hits) {
      for (size_t p = 0; p < h.questions.size(); ++p) {
        const HitQuestion& q = h.questions[p];
        const Triplet& t = triplets.at(q.triplet);
        const int a = q.swapped ? t.c : t.a, c = q.swapped ? t.a : t.c;
        out << csv_escape(h.id) << ',' << p + 1 << ',' << csv_escape(triplet_ids[q.triplet]) << ','
            << csv_escape(e.ids[t.ref]) << ',' << csv_escape(e.ids[a]) << ','
            << csv_escape(e.ids[c]) << ',' << (q.control ? 1 : 0) << ',';
        if (q.control) out << q.repeats + 1;
        out << '\n';
      }
    }
  });
}

std::vector<QualificationItem> qualification_test(const Eigen::MatrixXd& d,
                                                  const QualificationOptions& o) {
  const int m = static_cast<int>(d.rows());
  if (d.cols() != m) throw InputError("qualification test: the distance matrix is not square");
  if (!d.allFinite() || (m > 0 && d.minCoeff() < 0)) {
    throw InputError("qualification test: distances must be finite and non-negative");
  }
  if (o.items < 1) throw InputError("qualification test: items must be at least 1");
  if (!(o.max_ratio > 0 && o.max_ratio < 1)) {
    throw InputError("qualification test: max_ratio must be in (0, 1)");
  }
  SeededRandom rng(o.seed);
  std::vector<int> refs(m);
  for (int r = 0; r < m; ++r) refs[r] = r;
  rng.shuffle(refs);
  std::set<std::array<int, 3>> used;
  std::vector<QualificationItem> out;
  auto distance = [&](int i, int j) { return 0.5 * (d(i, j) + d(j, i)); };
  bool added = true;
  while (static_cast<int>(out.size()) < o.items && added) {
    added = false;
    for (int r : refs) {
      if (static_cast<int>(out.size()) >= o.items) break;
      std::vector<std::array<int, 2>> easy;  // (closer, farther)
      for (int x = 0; x < m; ++x) {
        for (int y = x + 1; y < m; ++y) {
          if (x == r || y == r || used.count({r, x, y})) continue;
          const double dx = distance(r, x), dy = distance(r, y);
          if (dx <= 0 || dy <= 0 || distance(x, y) <= 0) continue;
          if (std::min(dx, dy) <= o.max_ratio * std::max(dx, dy)) {
            easy.push_back(dx < dy ? std::array<int, 2>{x, y} : std::array<int, 2>{y, x});
          }
        }
      }
      if (easy.empty()) continue;
      const auto [closer, farther] = easy[rng.index(static_cast<int>(easy.size()))];
      used.insert({r, std::min(closer, farther), std::max(closer, farther)});
      QualificationItem item;
      char id[32];
      std::snprintf(id, sizeof id, "qual%02d", static_cast<int>(out.size()) + 1);
      item.id = id;
      item.ref = r;
      const bool closer_first = rng.bernoulli(0.5);
      item.a = closer_first ? closer : farther;
      item.c = closer_first ? farther : closer;
      item.answer = closer_first ? 'a' : 'c';
      item.ratio = distance(r, closer) / distance(r, farther);
      out.push_back(item);
      added = true;
    }
  }
  if (static_cast<int>(out.size()) < o.items) {
    throw InputError("qualification test: only " + std::to_string(out.size()) +
                     " triplets are easy enough (ratio <= " + std::to_string(o.max_ratio) + "), " +
                     std::to_string(o.items) + " needed");
  }
  return out;
}

void write_qualification(const std::filesystem::path& path, const ExpressionSet& e,
                         const std::vector<QualificationItem>& items) {
  write_file_atomically(path, [&](std::ostream& out) {
    out << "item,ref,a,c,answer\n";
    for (const QualificationItem& q : items) {
      out << csv_escape(q.id) << ',' << csv_escape(e.ids[q.ref]) << ',' << csv_escape(e.ids[q.a])
          << ',' << csv_escape(e.ids[q.c]) << ',' << q.answer << '\n';
    }
  });
}

std::vector<QualificationItem> read_qualification(const std::filesystem::path& path,
                                                  const ExpressionSet& e) {
  const CsvTable t = read_csv(path);
  const int ci = t.require_column("item"), cr = t.require_column("ref"), ca = t.require_column("a"),
            cc = t.require_column("c"), cans = t.require_column("answer");
  std::vector<QualificationItem> out;
  std::set<std::string> ids;
  for (size_t row = 0; row < t.rows.size(); ++row) {
    auto fail = [&](int col, const std::string& what) {
      throw InputError(t.file, t.row_lines[row], "column '" + t.header[col] + "': " + what);
    };
    auto lookup = [&](int col) { return expression_in_cell(e, t, row, col); };
    QualificationItem q;
    q.id = t.rows[row][ci];
    if (q.id.empty()) fail(ci, "empty");
    if (!ids.insert(q.id).second) fail(ci, "duplicate item '" + q.id + "'");
    q.ref = lookup(cr);
    q.a = lookup(ca);
    q.c = lookup(cc);
    if (q.ref == q.a || q.ref == q.c || q.a == q.c) {
      throw InputError(t.file, t.row_lines[row], "an item needs three different expressions");
    }
    const std::string& ans = t.rows[row][cans];
    if (ans != "a" && ans != "c") fail(cans, "'" + ans + "' is not 'a' or 'c'");
    q.answer = ans[0];
    out.push_back(q);
  }
  if (out.empty()) throw InputError(t.file, 0, "no qualification items");
  return out;
}

}  // namespace blendmetric
