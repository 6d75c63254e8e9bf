#include "blendmetric/io/csv.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "blendmetric/io/input_error.h"
#include "blendmetric/io/read_file.h"

namespace blendmetric {
namespace {

constexpr size_t kMaxCell = 1 << 20;

}  // namespace

int CsvTable::column(const std::string& name) const {
  for (size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return static_cast<int>(i);
  }
  return -1;
}

int CsvTable::require_column(const std::string& name) const {
  const int c = column(name);
  if (c < 0) throw InputError(file, 1, "missing column '" + name + "'");
  return c;
}

double CsvTable::number(size_t row, int col) const {
  double v = 0;
  if (!parse_finite_double(rows[row][col], v)) {
    throw InputError(
        file, row_lines[row],
        "column '" + header[col] + "': '" + rows[row][col] + "' is not a finite number");
  }
  return v;
}

long CsvTable::integer(size_t row, int col) const {
  const std::string& s = rows[row][col];
  long v = 0;
  auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || ptr != s.data() + s.size() || s.empty()) {
    throw InputError(file, row_lines[row],
                     "column '" + header[col] + "': '" + s + "' is not an integer");
  }
  return v;
}

bool parse_finite_double(const std::string& text, double& value) {
  size_t b = 0, e = text.size();
  while (b < e && (text[b] == ' ' || text[b] == '\t')) ++b;
  while (e > b && (text[e - 1] == ' ' || text[e - 1] == '\t' || text[e - 1] == '\r')) --e;
  if (b == e) return false;
  const char* first = text.data() + b;
  if (*first == '+') ++first;
  auto [ptr, ec] = std::from_chars(first, text.data() + e, value);
  return ec == std::errc() && ptr == text.data() + e && std::isfinite(value);
}

std::string csv_escape(const std::string& cell) {
  if (cell.find_first_of(",\"\n\r") == std::string::npos) return cell;
  std::string out = "\"";
  for (char ch : cell) {
    if (ch == '"') out += '"';
    out += ch;
  }
  return out + "\"";
}

CsvTable parse_csv(const std::string& text, const std::string& file_name) {
  CsvTable table;
  table.file = file_name;
  std::vector<std::string> record;
  std::string cell;
  long line = 1, record_line = 1;
  bool in_quotes = false, cell_quoted = false, any = false;
  size_t i = 0;
  const size_t n = text.size();
  if (n >= 3 && text.compare(0, 3, "\xEF\xBB\xBF") == 0) i = 3;  // UTF-8 BOM

  auto end_record = [&]() {
    record.push_back(cell);
    cell.clear();
    cell_quoted = false;
    const bool blank = record.size() == 1 && record[0].empty();
    if (!blank) {
      if (table.header.empty()) {
        table.header = record;
      } else {
        if (record.size() != table.header.size()) {
          throw InputError(file_name, record_line,
                           "expected " + std::to_string(table.header.size()) + " cells, found " +
                               std::to_string(record.size()));
        }
        table.rows.push_back(record);
        table.row_lines.push_back(record_line);
      }
    }
    record.clear();
    any = false;
  };

  for (; i < n; ++i) {
    const char ch = text[i];
    if (in_quotes) {
      if (ch == '"') {
        if (i + 1 < n && text[i + 1] == '"') {
          cell += '"';
          ++i;
        } else {
          in_quotes = false;
        }
      } else {
        if (ch == '\n') ++line;
        cell += ch;
      }
    } else if (ch == '"') {
      if (!cell.empty() || cell_quoted) throw InputError(file_name, line, "stray quote in cell");
      in_quotes = cell_quoted = true;
    } else if (ch == ',') {
      record.push_back(cell);
      cell.clear();
      cell_quoted = false;
    } else if (ch == '\n' || ch == '\r') {
      if (ch == '\r' && i + 1 < n && text[i + 1] == '\n') ++i;
      end_record();
      ++line;
      record_line = line;
      continue;
    } else {
      if (cell_quoted) throw InputError(file_name, line, "text after closing quote");
      cell += ch;
    }
    any = true;
    if (cell.size() > kMaxCell) throw InputError(file_name, line, "cell longer than 1 MiB");
  }
  if (in_quotes) throw InputError(file_name, line, "unterminated quoted cell");
  if (any || !record.empty() || !cell.empty()) end_record();
  if (table.header.empty()) throw InputError(file_name, 0, "empty file (no header row)");
  for (auto& h : table.header) {
    while (!h.empty() && (h.back() == ' ' || h.back() == '\r')) h.pop_back();
    while (!h.empty() && h.front() == ' ') h.erase(h.begin());
  }
  return table;
}

CsvTable read_csv(const std::filesystem::path& path) {
  return parse_csv(read_file(path), path.string());
}

}  // namespace blendmetric
