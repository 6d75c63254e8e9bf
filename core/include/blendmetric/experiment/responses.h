// Crowd responses of the triplet experiment (paper section 3.4): one row per answered
// question, as responses.csv with the header
//   worker,hit,question,triplet,ref,a,c,choice,rt_ms,control,qualification
// `a` and `c` are the candidates in the order they were SHOWN (panel A, panel C), so a
// showing with A and C swapped has the same triplet id and `a`, `c` exchanged; `choice`
// is the shown panel picked. A "HIT" in these rows is one worker's submission of a HIT
// (Mechanical Turk's assignment): rows are grouped by the pair (worker, hit).
#pragma once

#include <filesystem>
#include <limits>
#include <ostream>
#include <string>
#include <vector>

namespace blendmetric {

struct Response {
  std::string worker, hit;
  int question = 0;                // position in the HIT (1-based in files we write)
  std::string triplet, ref, a, c;  // triplet id and expression ids, a and c as shown
  char choice = 'a';               // 'a' or 'c': the shown panel picked as closer to ref
  double rt_ms = std::numeric_limits<double>::quiet_NaN();  // response time; NaN = unknown
  bool control = false;        // repeats an earlier question of the HIT, A/C swapped
  bool qualification = false;  // an item of the qualification test, not a vote

  // The expression id picked as closer to `ref`.
  const std::string& chosen() const { return choice == 'a' ? a : c; }
};

// Simulated observers' worker ids begin so ("simulated-001", ...), unlike Prolific's and
// Mechanical Turk's: aggregation counts them, so labels and the metrics learned from
// them can say they came from simulated observers (only when every worker was one).
inline constexpr const char* kSimulatedWorkerPrefix = "simulated-";

// The exact header written (and the columns required on reading).
extern const char* const kResponsesHeader;

// Writes responses.csv atomically.
//
// Inputs:
//   path       output file
//   responses  rows in the order to write; rt_ms NaN is written as an empty cell
// Throws InputError naming `path` when the file cannot be written.
void write_responses(const std::filesystem::path& path, const std::vector<Response>& responses);
// The same CSV text (header and rows) into a stream, e.g. an HTTP response.
void write_responses(std::ostream& out, const std::vector<Response>& responses);

// Reads responses.csv. All eleven columns are required, in any order; other columns
// are an error (a misspelt column would otherwise be silently missing). Each cell is
// checked: non-empty worker, hit, triplet and ids; question a non-negative integer;
// choice "a" or "c" (either case); rt_ms empty (unknown) or a finite number >= 0, in
// milliseconds; control and qualification 0 or 1. Then the structure is checked with
// check_responses (below).
//
// Inputs:
//   path       the CSV file
// Outputs:
//   the rows in file order
//   line_numbers  optional: the 1-based file line of each returned row
// Throws InputError "<file>:<line>: column '<name>': ..." on the first bad cell.
std::vector<Response> read_responses(const std::filesystem::path& path,
                                     std::vector<long>* line_numbers = nullptr);
// The same for CSV text; `file_name` names it in errors.
std::vector<Response> parse_responses(const std::string& text, const std::string& file_name,
                                      std::vector<long>* line_numbers = nullptr);

// Structural checks across rows, shared by the reader and the aggregation:
//   - (worker, hit, question) is unique;
//   - every row of one triplet id has the same ref and the same {a, c} pair, and ref, a,
//     c differ;
//   - a control row is not a qualification row and repeats an earlier (lower question
//     number) non-control question of the same (worker, hit) with the same triplet id
//     and a, c exchanged.
//
// Inputs:
//   responses     rows to check
//   source        names the rows in errors (a file name, or e.g. "responses")
//   line_numbers  optional file line of each row; without it errors name the row index
// Throws InputError at the first violation.
void check_responses(const std::vector<Response>& responses, const std::string& source,
                     const std::vector<long>* line_numbers = nullptr);

}  // namespace blendmetric
