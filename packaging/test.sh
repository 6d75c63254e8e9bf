#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole test suite: the release build
# and the AddressSanitizer + UndefinedBehaviorSanitizer build, both through CTest, then
# the libFuzzer targets for a bounded time.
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
# Coverage-guided fuzzing of the parsers (libFuzzer, clang, ASan + UBSan): a bounded run
# of each target from its corpus in tests/fuzz/corpus.
echo "== fuzz: configure, build and run (each target ${BLENDMETRIC_FUZZ_SECONDS:-20} s)"
cmake --preset fuzz -DBLENDMETRIC_FUZZ_SECONDS="${BLENDMETRIC_FUZZ_SECONDS:-20}" >/dev/null
cmake --build --preset fuzz -j "$jobs"
ctest --preset fuzz -j "$jobs"
