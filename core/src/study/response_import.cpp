// Mechanical Turk batch results and jsPsych data into responses (see response_import.h).
#include "blendmetric/study/response_import.h"

#include <limits>
#include <utility>

#include "blendmetric/io/csv.h"
#include "blendmetric/io/input_error.h"

namespace blendmetric {
namespace {

// A cell shown in an error: bounded and on one line (the cell is untrusted).
std::string shown(const std::string& cell) {
  std::string s = cell.substr(0, 40);
  for (char& ch : s)
    if (static_cast<unsigned char>(ch) < 0x20) ch = ' ';
  return "'" + s + (cell.size() > 40 ? "...'" : "'");
}

// Reads cells of one table with errors "<file>:<line>: column '<name>': ...".
struct CellReader {
  const CsvTable& t;

  [[noreturn]] void fail(size_t row, int col, const std::string& what) const {
    throw InputError(t.file, t.row_lines[row],
                     "column '" + t.header[static_cast<size_t>(col)] + "': " + what);
  }
  const std::string& cell(size_t row, int col) const {
    return t.rows[row][static_cast<size_t>(col)];
  }
  const std::string& id(size_t row, int col) const {
    const std::string& s = cell(row, col);
    if (s.empty()) fail(row, col, "empty");
    return s;
  }
  char choice(size_t row, int col) const {
    const std::string& s = cell(row, col);
    if (s == "a" || s == "A") return 'a';
    if (s == "c" || s == "C") return 'c';
    fail(row, col, (s.empty() ? std::string("empty") : shown(s)) + " is not 'a' or 'c'");
  }
  // 0/1 (and jsPsych's true/false); empty is 0.
  bool flag(size_t row, int col) const {
    const std::string& s = cell(row, col);
    if (s.empty() || s == "0" || s == "false") return false;
    if (s == "1" || s == "true") return true;
    fail(row, col, shown(s) + " is not 0 or 1");
  }
  // A finite number >= 0, or NaN for an empty cell.
  double duration(size_t row, int col) const {
    const std::string& s = cell(row, col);
    double v = std::numeric_limits<double>::quiet_NaN();
    if (s.empty()) return v;
    if (!parse_finite_double(s, v)) fail(row, col, shown(s) + " is not a finite number");
    if (v < 0) fail(row, col, "negative time");
    return v;
  }
};

// The rows checked across (check_responses) with their file lines.
std::vector<Response> checked(std::vector<Response> out, const std::vector<long>& lines,
                              const CsvTable& t, const std::string& what) {
  if (out.empty()) throw InputError(t.file, 0, "no " + what);
  check_responses(out, t.file, &lines);
  return out;
}

std::vector<Response> from_mturk(const CsvTable& t) {
  const CellReader in{t};
  const int worker = t.require_column("WorkerId");
  const int assignment = t.require_column("AssignmentId");
  const int work_time = t.require_column("WorkTimeInSeconds");
  struct Question {
    int triplet, ref, a, c, choice, control;
  };
  std::vector<Question> qs;
  for (int k = 1; t.column("Input.triplet_" + std::to_string(k)) >= 0; ++k) {
    const std::string n = "_" + std::to_string(k);
    qs.push_back({t.require_column("Input.triplet" + n), t.require_column("Input.ref" + n),
                  t.require_column("Input.a" + n), t.require_column("Input.c" + n),
                  t.require_column("Answer.choice" + n), t.column("Input.control" + n)});
  }
  if (qs.empty()) t.require_column("Input.triplet_1");  // names the first missing column
  // A numbering gap would silently drop the questions after it.
  for (const std::string& h : t.header) {
    const std::string prefix = "Input.triplet_";
    if (h.rfind(prefix, 0) != 0) continue;
    const std::string k = h.substr(prefix.size());
    if (k.empty() || k.size() > 4 || k.find_first_not_of("0123456789") != std::string::npos ||
        std::stoi(k) > static_cast<int>(qs.size())) {
      throw InputError(t.file, 1,
                       "column '" + h + "': questions must be numbered 1.." +
                           std::to_string(qs.size()) + " without gaps");
    }
  }
  std::vector<Response> out;
  std::vector<long> lines;
  out.reserve(t.rows.size() * qs.size());
  for (size_t row = 0; row < t.rows.size(); ++row) {
    in.duration(row, work_time);  // checked, but per assignment: not an rt per question
    for (size_t k = 0; k < qs.size(); ++k) {
      const Question& q = qs[k];
      Response r;
      r.worker = in.id(row, worker);
      r.hit = in.id(row, assignment);
      r.question = static_cast<int>(k) + 1;
      r.triplet = in.id(row, q.triplet);
      r.ref = in.id(row, q.ref);
      r.a = in.id(row, q.a);
      r.c = in.id(row, q.c);
      r.choice = in.choice(row, q.choice);
      r.control = q.control >= 0 && in.flag(row, q.control);
      out.push_back(std::move(r));
      lines.push_back(t.row_lines[row]);
    }
  }
  return checked(std::move(out), lines, t, "assignments");
}

constexpr const char* kTripletTrialType = "blendmetric-triplet";  // app/web/src/plugin-triplet.js

std::vector<Response> from_jspsych(const CsvTable& t) {
  const CellReader in{t};
  const int type = t.require_column("trial_type");
  const int worker = t.require_column("worker"), hit = t.require_column("hit");
  const int question = t.require_column("question"), triplet = t.require_column("triplet");
  const int ref = t.require_column("ref"), a = t.require_column("a"), c = t.require_column("c");
  const int choice = t.require_column("choice"), rt = t.require_column("rt");
  const int control = t.require_column("control"), phase = t.require_column("phase");
  std::vector<Response> out;
  std::vector<long> lines;
  for (size_t row = 0; row < t.rows.size(); ++row) {
    if (in.cell(row, type) != kTripletTrialType) continue;
    Response r;
    r.worker = in.id(row, worker);
    r.hit = in.id(row, hit);
    const long number = t.integer(row, question);
    if (number < 0 || number > 1000000) in.fail(row, question, "question number out of range");
    r.question = static_cast<int>(number);
    r.triplet = in.id(row, triplet);
    r.ref = in.id(row, ref);
    r.a = in.id(row, a);
    r.c = in.id(row, c);
    r.choice = in.choice(row, choice);
    r.rt_ms = in.duration(row, rt);
    r.control = in.flag(row, control);
    const std::string& p = in.cell(row, phase);
    if (p != "hit" && p != "qualification")
      in.fail(row, phase, shown(p) + " is not 'hit' or 'qualification'");
    r.qualification = p == "qualification";
    out.push_back(std::move(r));
    lines.push_back(t.row_lines[row]);
  }
  return checked(std::move(out), lines, t,
                 std::string("trials of type '") + kTripletTrialType + "'");
}

}  // namespace

std::vector<Response> import_mturk_results(const std::filesystem::path& path) {
  return from_mturk(read_csv(path));
}
std::vector<Response> parse_mturk_results(const std::string& text, const std::string& file_name) {
  return from_mturk(parse_csv(text, file_name));
}
std::vector<Response> import_jspsych_data(const std::filesystem::path& path) {
  return from_jspsych(read_csv(path));
}
std::vector<Response> parse_jspsych_data(const std::string& text, const std::string& file_name) {
  return from_jspsych(parse_csv(text, file_name));
}

}  // namespace blendmetric
