#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole test suite: the release build
# and the AddressSanitizer + UndefinedBehaviorSanitizer build, both through CTest.
set -euo pipefail
cd "$(dirname "$0")/.."
./packaging/install-deps.sh
jobs=$(nproc)
for preset in release asan; do
  echo "== $preset: configure and build"
  cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset" -j "$jobs"
  echo "== $preset: tests"
  ctest --preset "$preset" -j "$jobs"
done
