// Studio UI tests' common start: options whose session lives in a test's own folder.
#pragma once

#include "blendmetric/studio/studio_app.h"
#include "support/cli_runner.h"

namespace blendmetric::testing {

// Options for a Studio whose session is `dir`/session.json (nothing else set).
inline studio::StudioOptions studio_options_in(const TempDir& dir) {
  studio::StudioOptions o;
  o.session_path = dir / "session.json";
  return o;
}

}  // namespace blendmetric::testing
