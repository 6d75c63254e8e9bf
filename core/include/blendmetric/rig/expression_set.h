// An expression set: named weight vectors of a rig, one per row of a CSV file with the
// header `id,<target names>`. Target columns may come in any order; a target without a
// column has weight 0.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "blendmetric/rig/rig.h"

namespace blendmetric {

struct ExpressionSet {
  std::vector<std::string> ids;
  Eigen::MatrixXd weights;  // one row per expression, one column per rig target
  // Columns that are not rig targets, kept as data: numeric ones (every non-empty cell a
  // finite number; an empty cell is NaN, unknown) in `extra`, one row per expression,
  // and the others as text, text[row][column].
  std::vector<std::string> extra_names;
  Eigen::MatrixXd extra;
  std::vector<std::string> text_names;
  std::vector<std::vector<std::string>> text;

  // What reading decided that a user should know (columns kept as data, a capture
  // take's unmapped columns).
  std::vector<std::string> notes;

  int size() const { return static_cast<int>(ids.size()); }
  int index_of(const std::string& id) const;  // -1 if absent
  // The expressions `rows` (indices into this set, in that order), with their extra
  // columns.
  ExpressionSet subset(const std::vector<int>& rows) const;
};

// The numeric extra columns of `set` whose names match one of `patterns` (globs with '*'
// and '?', e.g. "emo_*"): their names and an M x k matrix. InputError naming the patterns
// when none matches, or naming the column when a matching column holds text.
struct ExtraColumns {
  std::vector<std::string> names;
  Eigen::MatrixXd values;
};
ExtraColumns extra_columns(const ExpressionSet& set, const std::vector<std::string>& patterns);

// Reads an expression set for `rig`: an expressions CSV (id,<targets>,<other columns>) or
// a take recorded by an ARKit face-capture app (Live Link Face's
// Timecode,BlendShapeCount,EyeBlinkLeft,... columns; capitalised Apple names mapped onto
// the rig's targets in either spelling, one expression per frame named by its timecode,
// unmapped columns kept in `extra` and named in `notes`). In an expressions CSV a column
// that is not a rig target is kept as data (named in `notes`), unless its name looks like
// a misspelt target (equal to one but for case, or one edit away from a target the file
// has no column for): then an error naming the column and the target meant, since the
// weights of a misspelt target would silently read as 0. Missing target columns are 0.
// Every weight row must satisfy the rig's constraint; ids must be unique and non-empty.
// Errors name file, line, column.
ExpressionSet read_expression_set(const std::filesystem::path& path, const Rig& rig);

struct CsvTable;
// True for a capture app's take (no id column; Timecode and BlendShapeCount columns).
bool is_capture_take(const CsvTable& table);

// The index in `set` of the expression id in cell (row, col) of `table` (a triplets,
// labels or qualification CSV). Throws InputError naming the file, line and column when
// the id is not in the set.
int expression_in_cell(const ExpressionSet& set, const CsvTable& table, size_t row, int col);

// Writes `id,<target names>,<extra columns>,<text columns>` rows atomically (an unknown
// extra value as an empty cell).
void write_expression_set(const std::filesystem::path& path, const Rig& rig,
                          const ExpressionSet& set);

// Appends one expression to an expressions CSV, keeping every byte already there: the
// row follows the file's own header (its target columns in its order, its other
// columns empty). A new file gets `id,<target names>`. Refused (InputError naming the
// file) when `id` is already there, when no column of the header is a target of `rig`
// (another rig's file), or when a target with a non-zero weight has no column. Written
// atomically.
void append_expression(const std::filesystem::path& path, const Rig& rig, const std::string& id,
                       const Eigen::VectorXd& weights);

// Glob match with '*' (any run) and '?' (one character).
bool glob_match(const std::string& pattern, const std::string& text);

}  // namespace blendmetric
