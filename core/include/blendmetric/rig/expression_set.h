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
  // Extra numeric columns kept by name (e.g. "emo_happy"), one row per expression.
  std::vector<std::string> extra_names;
  Eigen::MatrixXd extra;

  // What reading decided that a user should know (a capture take's unmapped columns).
  std::vector<std::string> notes;

  int size() const { return static_cast<int>(ids.size()); }
  int index_of(const std::string& id) const;  // -1 if absent
};

// Reads an expression set for `rig`: an expressions CSV (id,<targets>) or a take recorded
// by an ARKit face-capture app (Live Link Face's Timecode,BlendShapeCount,EyeBlinkLeft,...
// columns; capitalised Apple names mapped onto the rig's targets in either spelling, one
// expression per frame named by its timecode, unmapped columns kept in `extra` and named
// in `notes`). In an expressions CSV, columns that are not rig targets are an error
// naming the column, unless they match one of `extra_patterns` (globs with '*', e.g.
// "emo_*"), in which case they are kept in `extra` (an empty cell there is NaN,
// unknown). Every weight row must satisfy the
// rig's constraint; ids must be unique and non-empty. Errors name file, line, column.
ExpressionSet read_expression_set(const std::filesystem::path& path, const Rig& rig,
                                  const std::vector<std::string>& extra_patterns = {});

struct CsvTable;
// True for a capture app's take (no id column; Timecode and BlendShapeCount columns).
bool is_capture_take(const CsvTable& table);

// Writes `id,<target names>` rows atomically.
void write_expression_set(const std::filesystem::path& path, const Rig& rig, const ExpressionSet& set);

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
