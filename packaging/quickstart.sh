#!/usr/bin/env bash
# Installs what is missing, builds, and runs the main job on the bundled sample face:
# `blendmetric info`, the features of the neutral and each emotion, and the whole
# perception study (`blendmetric experiment`, simulated observers) with its report.
set -euo pipefail
cd "$(dirname "$0")/.."
./packaging/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release --target blendmetric -j "$(nproc)"
bin=build/release/app/cli/blendmetric
out=${BLENDMETRIC_OUT:-out/quickstart}
mkdir -p "$out"
"$bin" info
cat > "$out/expressions.csv" <<CSV
id,happy,angry,sad,surprised,bored
neutral,0,0,0,0,0
happy,1,0,0,0,0
angry,0,1,0,0,0
sad,0,0,1,0,0
surprised,0,0,0,1,0
bored,0,0,0,0,1
half-happy-half-surprised,0.5,0,0,0.5,0
CSV
"$bin" features --expressions "$out/expressions.csv" -o "$out/features.csv"
echo "features of every expression: $out/features.csv"
"$bin" experiment -o "$out/report"
