// A small study folder for server tests: the sample face's 8 (or more) expressions selected
// uniformly from the grid, their triplets, K = 3 workers per HIT, placeholder stimuli
// (the images do not matter to the server) and a placeholder page.
#pragma once

#include <filesystem>

#include "blendmetric/study/study_config.h"
#include "support/cli_runner.h"

namespace blendmetric::testing {

// Creates the study in `dir` (which must not exist) over `expressions` expressions.
void make_test_study(const std::filesystem::path& dir, int votes = 3,
                     StudyType type = StudyType::kTriplet, int expressions = 8);

}  // namespace blendmetric::testing
