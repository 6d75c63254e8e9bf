#include "blendmetric/experiment/responses.h"

#include "blendmetric/experiment/response_log.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <unordered_map>

#include "blendmetric/io/atomic_file.h"
#include "blendmetric/io/csv.h"
#include "blendmetric/io/input_error.h"
#include "response_index.h"

namespace blendmetric {

const char* const kResponsesHeader =
    "worker,hit,question,triplet,ref,a,c,choice,rt_ms,control,qualification";

namespace {

const char* const kColumns[] = {"worker", "hit",    "question", "triplet", "ref",          "a",
                                "c",      "choice", "rt_ms",    "control", "qualification"};
constexpr int kNumColumns = 11;

// Throws at row `row` of `source`, by file line when known.
[[noreturn]] void fail(const std::string& source, const std::vector<long>* lines, size_t row,
                       const std::string& what) {
  if (lines) throw InputError(source, (*lines)[row], what);
  throw InputError(source, 0, "row " + std::to_string(row + 1) + ": " + what);
}

}  // namespace

void write_responses(std::ostream& out, const std::vector<Response>& responses) {
  for (const Response& r : responses) {
    if (r.choice != 'a' && r.choice != 'c')
      throw InputError("responses: cannot write a choice other than 'a' or 'c'");
  }
  out << kResponsesHeader << '\n';
  for (const Response& r : responses) out << format_response_row(r) << '\n';
}

void write_responses(const std::filesystem::path& path, const std::vector<Response>& responses) {
  for (const Response& r : responses) {
    if (r.choice != 'a' && r.choice != 'c') {
      throw InputError(path.string(), 0, "cannot write a choice other than 'a' or 'c'");
    }
  }
  write_file_atomically(path, [&](std::ostream& out) { write_responses(out, responses); });
}

std::string format_response_row(const Response& r) {
  char rt[64];
  // Shortest text that reads back as the same double; empty when unknown.
  const auto end = std::isfinite(r.rt_ms) ? std::to_chars(rt, rt + sizeof rt, r.rt_ms).ptr : rt;
  std::ostringstream out;
  out << csv_escape(r.worker) << ',' << csv_escape(r.hit) << ',' << r.question << ','
      << csv_escape(r.triplet) << ',' << csv_escape(r.ref) << ',' << csv_escape(r.a) << ','
      << csv_escape(r.c) << ',' << r.choice << ','
      << std::string_view(rt, static_cast<size_t>(end - rt)) << ',' << (r.control ? 1 : 0) << ','
      << (r.qualification ? 1 : 0);
  return out.str();
}

namespace {

std::vector<Response> from_table(const CsvTable& t, std::vector<long>* line_numbers) {
  int col[kNumColumns];
  std::set<std::string> known;
  for (int k = 0; k < kNumColumns; ++k) {
    col[k] = t.require_column(kColumns[k]);
    known.insert(kColumns[k]);
  }
  std::set<std::string> seen_header;
  for (const std::string& h : t.header) {
    if (!known.count(h)) throw InputError(t.file, 1, "unknown column '" + h + "'");
    if (!seen_header.insert(h).second) throw InputError(t.file, 1, "repeated column '" + h + "'");
  }
  auto bad = [&](size_t row, int k, const std::string& what) {
    throw InputError(t.file, t.row_lines[row],
                     std::string("column '") + kColumns[k] + "': " + what);
  };
  auto text = [&](size_t row, int k) -> const std::string& {
    const std::string& s = t.rows[row][col[k]];
    if (s.empty()) bad(row, k, "empty");
    return s;
  };
  auto flag = [&](size_t row, int k) {
    const std::string& s = t.rows[row][col[k]];
    if (s != "0" && s != "1") bad(row, k, "'" + s + "' is not 0 or 1");
    return s == "1";
  };
  std::vector<Response> out;
  out.reserve(t.rows.size());
  for (size_t row = 0; row < t.rows.size(); ++row) {
    Response r;
    r.worker = text(row, 0);
    r.hit = text(row, 1);
    const long q = t.integer(row, col[2]);
    if (q < 0 || q > 1000000) bad(row, 2, "question number out of range");
    r.question = static_cast<int>(q);
    r.triplet = text(row, 3);
    r.ref = text(row, 4);
    r.a = text(row, 5);
    r.c = text(row, 6);
    const std::string& ch = t.rows[row][col[7]];
    if (ch == "a" || ch == "A") {
      r.choice = 'a';
    } else if (ch == "c" || ch == "C") {
      r.choice = 'c';
    } else {
      bad(row, 7, "'" + ch + "' is not 'a' or 'c'");
    }
    const std::string& rt = t.rows[row][col[8]];
    if (!rt.empty()) {
      if (!parse_finite_double(rt, r.rt_ms)) bad(row, 8, "'" + rt + "' is not a finite number");
      if (r.rt_ms < 0) bad(row, 8, "negative response time");
    }
    r.control = flag(row, 9);
    r.qualification = flag(row, 10);
    out.push_back(std::move(r));
  }
  check_responses(out, t.file, &t.row_lines);
  if (line_numbers) *line_numbers = t.row_lines;
  return out;
}

}  // namespace

std::vector<Response> read_responses(const std::filesystem::path& path,
                                     std::vector<long>* line_numbers) {
  return from_table(read_csv(path), line_numbers);
}

std::vector<Response> parse_responses(const std::string& text, const std::string& file_name,
                                      std::vector<long>* line_numbers) {
  return from_table(parse_csv(text, file_name), line_numbers);
}

void check_responses(const std::vector<Response>& rs, const std::string& source,
                     const std::vector<long>* lines) {
  detail::index_responses(rs, source, lines);
}

namespace detail {

ResponseIndex index_responses(const std::vector<Response>& rs, const std::string& source,
                              const std::vector<long>* lines) {
  if (lines && lines->size() != rs.size()) {
    throw std::invalid_argument("check_responses: one line number per row expected");
  }
  const size_t n = rs.size();
  ResponseIndex ix;
  ix.worker.resize(n);
  ix.triplet.resize(n);
  ix.submission.resize(n);
  ix.original.assign(n, -1);
  std::unordered_map<std::string_view, int> workers, hits, triplets;
  std::unordered_map<std::uint64_t, int> subs;
  workers.reserve(256);
  hits.reserve(n / 8 + 16);
  triplets.reserve(n / 8 + 16);
  subs.reserve(n / 8 + 16);
  auto intern = [](std::unordered_map<std::string_view, int>& m, const std::string& s) {
    return m.try_emplace(s, static_cast<int>(m.size())).first->second;
  };
  std::vector<size_t> first_row;  // per triplet id: the row that fixed its expressions
  std::vector<int> raw_worker(n);
  for (size_t i = 0; i < n; ++i) {
    const Response& r = rs[i];
    if (r.choice != 'a' && r.choice != 'c') fail(source, lines, i, "choice must be 'a' or 'c'");
    if (r.ref == r.a || r.ref == r.c || r.a == r.c) {
      fail(source, lines, i, "triplet '" + r.triplet + "' needs three different expressions");
    }
    if (r.control && r.qualification) {
      fail(source, lines, i, "a qualification item cannot be a control question");
    }
    raw_worker[i] = intern(workers, r.worker);
    const int h = intern(hits, r.hit);
    const int t = intern(triplets, r.triplet);
    ix.triplet[i] = t;
    if (t == static_cast<int>(first_row.size())) {
      first_row.push_back(i);
    } else {
      const Response& f = rs[first_row[t]];
      const bool same =
          f.ref == r.ref && ((f.a == r.a && f.c == r.c) || (f.a == r.c && f.c == r.a));
      if (!same) {
        const std::string where = lines ? "line " + std::to_string((*lines)[first_row[t]])
                                        : "row " + std::to_string(first_row[t] + 1);
        fail(source, lines, i,
             "triplet '" + r.triplet + "' shows other expressions than at " + where);
      }
    }
    const std::uint64_t key =
        (static_cast<std::uint64_t>(raw_worker[i]) << 32) | static_cast<std::uint32_t>(h);
    ix.submission[i] = subs.try_emplace(key, static_cast<int>(subs.size())).first->second;
  }
  ix.submissions = static_cast<int>(subs.size());
  // Workers by sorted id.
  std::vector<std::string_view> raw_ids(workers.size());
  for (const auto& [id, w] : workers) raw_ids[w] = id;
  std::vector<int> order(raw_ids.size());
  for (size_t w = 0; w < order.size(); ++w) order[w] = static_cast<int>(w);
  std::sort(order.begin(), order.end(), [&](int x, int y) { return raw_ids[x] < raw_ids[y]; });
  std::vector<int> rank(order.size());
  for (size_t k = 0; k < order.size(); ++k) {
    rank[order[k]] = static_cast<int>(k);
    ix.worker_ids.push_back(raw_ids[order[k]]);
  }
  for (size_t i = 0; i < n; ++i) ix.worker[i] = rank[raw_worker[i]];
  ix.triplet_ids.resize(triplets.size());
  for (const auto& [id, t] : triplets) ix.triplet_ids[t] = id;

  // (worker, hit, question) unique: sort by (submission, question, row).
  std::vector<int> rows(n);
  for (size_t i = 0; i < n; ++i) rows[i] = static_cast<int>(i);
  std::sort(rows.begin(), rows.end(), [&](int x, int y) {
    if (ix.submission[x] != ix.submission[y]) return ix.submission[x] < ix.submission[y];
    if (rs[x].question != rs[y].question) return rs[x].question < rs[y].question;
    return x < y;
  });
  size_t duplicate = n;
  for (size_t k = 1; k < n; ++k) {
    const int x = rows[k - 1], y = rows[k];
    if (ix.submission[x] == ix.submission[y] && rs[x].question == rs[y].question) {
      duplicate = std::min(duplicate, static_cast<size_t>(y));
    }
  }
  if (duplicate < n) {
    const Response& r = rs[duplicate];
    fail(source, lines, duplicate,
         "worker '" + r.worker + "', HIT '" + r.hit + "': question " + std::to_string(r.question) +
             " answered twice");
  }
  // Controls: group rows by (submission, triplet), ordered by question; a control's
  // original is the latest earlier non-control showing with a and c exchanged.
  std::sort(rows.begin(), rows.end(), [&](int x, int y) {
    if (ix.submission[x] != ix.submission[y]) return ix.submission[x] < ix.submission[y];
    if (ix.triplet[x] != ix.triplet[y]) return ix.triplet[x] < ix.triplet[y];
    return rs[x].question < rs[y].question;
  });
  size_t orphan = n;
  for (size_t k = 0; k < n; ++k) {
    const int i = rows[k];
    const Response& c = rs[i];
    if (!c.control) continue;
    for (size_t j = k; j-- > 0;) {
      const int o = rows[j];
      if (ix.submission[o] != ix.submission[i] || ix.triplet[o] != ix.triplet[i]) break;
      const Response& q = rs[o];
      if (!q.control && q.question < c.question && q.a == c.c && q.c == c.a) {
        ix.original[i] = o;
        break;
      }
    }
    if (ix.original[i] < 0) orphan = std::min(orphan, static_cast<size_t>(i));
  }
  if (orphan < n) {
    const Response& r = rs[orphan];
    fail(source, lines, orphan,
         "control question " + std::to_string(r.question) + " (triplet '" + r.triplet +
             "') repeats no earlier question of HIT '" + r.hit + "' with A and C swapped");
  }
  return ix;
}

}  // namespace detail
}  // namespace blendmetric
