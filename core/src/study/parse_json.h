// JSON text of a study file parsed into one InputError on failure. Private to core/src/study.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "blendmetric/io/input_error.h"

namespace blendmetric::detail {

inline nlohmann::json parse_json(const std::string& text, const std::string& source) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(source + ": not valid JSON (" + std::string(e.what()) + ")");
  }
}

}  // namespace blendmetric::detail
