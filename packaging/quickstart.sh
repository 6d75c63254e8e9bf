#!/usr/bin/env bash
# Installs what is missing, builds, and runs the main job on the bundled sample face:
# Blendmetric Studio when a display is present; otherwise (a server, CI) the headless
# perception study, `blendmetric experiment` on simulated observers, and where its
# report is.
set -euo pipefail
cd "$(dirname "$0")/.."
./packaging/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release --target blendmetric blendmetric-studio -j "$(nproc)"
bin=build/release/app/cli/blendmetric
studio=build/release/app/studio/blendmetric-studio
out=${BLENDMETRIC_OUT:-out/quickstart}
mkdir -p "$out"
"$bin" info
if [ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ] && [ -z "${BLENDMETRIC_HEADLESS:-}" ]; then
  echo "opening Blendmetric Studio on the sample face (BLENDMETRIC_HEADLESS=1 for the report instead)"
  exec "$studio" sample-face
fi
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
"$studio" --screenshot "$out/studio.png" --expressions "$out/expressions.csv" --weights 0.6,0,0,0.3,0 --overlay saliency
echo "no display: the report is $out/report/index.html, a Studio frame is $out/studio.png"
