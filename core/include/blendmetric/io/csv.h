// Defensive CSV reading (RFC 4180 quoting, a header row) and number parsing that
// reports the file, line and column of any bad cell.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace blendmetric {

struct CsvTable {
  std::string file;  // for error messages
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<long> row_lines;  // 1-based line number of each row in the file

  // Index of a header column, or -1.
  int column(const std::string& name) const;
  // Index of a header column; throws InputError naming the file and column if absent.
  int require_column(const std::string& name) const;
  // Cell parsed as a finite double; throws InputError "<file>:<line>: column 'x': ...".
  double number(size_t row, int col) const;
  long integer(size_t row, int col) const;
};

// Reads a CSV file with a header. Every row must have as many cells as the header.
// Empty lines are skipped. Throws InputError on unreadable files, ragged rows, bad
// quoting, an empty file or cells over 1 MiB.
CsvTable read_csv(const std::filesystem::path& path);
CsvTable parse_csv(const std::string& text, const std::string& file_name);

// Parses a whole string as a finite double; false if it is not one.
bool parse_finite_double(const std::string& text, double& value);

// Quotes a cell if it contains a comma, quote or newline.
std::string csv_escape(const std::string& cell);

}  // namespace blendmetric
