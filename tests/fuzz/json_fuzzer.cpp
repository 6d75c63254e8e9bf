// metric.json, derived-target presets and the workers of a labels quality report.
#include "blendmetric/experiment/aggregation.h"
#include "blendmetric/io/input_error.h"
#include "blendmetric/metric/learned_metric.h"
#include "blendmetric/rig/derived_targets.h"
#include "fuzz_target.h"

BLENDMETRIC_FUZZ_TARGET({
  try {
    blendmetric::parse_metric(text, "fuzz.json");
  } catch (const blendmetric::InputError&) {
  }
  try {
    blendmetric::parse_derived_preset(text, "fuzz.json");
  } catch (const blendmetric::InputError&) {
  }
  try {
    blendmetric::reported_workers(text, "fuzz.json");
  } catch (const blendmetric::InputError&) {
  }
})
