// CSV files, and responses.csv on top of them.
#include "blendmetric/experiment/responses.h"
#include "blendmetric/io/csv.h"
#include "blendmetric/io/input_error.h"
#include "fuzz_target.h"

BLENDMETRIC_FUZZ_TARGET({
  try {
    blendmetric::parse_csv(text, "fuzz.csv");
  } catch (const blendmetric::InputError&) {
  }
  try {
    blendmetric::parse_responses(text, "fuzz.csv");
  } catch (const blendmetric::InputError&) {
  }
})
