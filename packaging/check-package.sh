#!/usr/bin/env bash
# Checks the install and the .deb from a build folder: `cmake --install` into a scratch
# prefix puts both executables, shaders, assets, the desktop entry and the icon in place
# and the installed CLI runs; CPack builds a .deb whose Depends come from dpkg-shlibdeps.
# Usage: packaging/check-package.sh BUILD_DIR
set -euo pipefail
build=$(cd "$1" && pwd)
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
cmake --install "$build" --prefix "$scratch/usr" >/dev/null
for f in bin/blendmetric bin/blendmetric-studio share/blendmetric/shaders/mesh.frag \
         share/blendmetric/assets/metrics/ict-panels-v4.json share/applications/blendmetric-studio.desktop \
         share/icons/hicolor/scalable/apps/blendmetric-studio.svg; do
  [ -e "$scratch/usr/$f" ] || { echo "install lacks $f"; exit 1; }
done
"$scratch/usr/bin/blendmetric" --version
"$scratch/usr/bin/blendmetric" render --size 64x64 -o "$scratch/face.png" >/dev/null
(cd "$scratch" && cpack --config "$build/CPackConfig.cmake" -B "$scratch/deb" >/dev/null)
deb=$(ls "$scratch"/deb/*.deb)
dpkg-deb -f "$deb" Depends | tee "$scratch/depends"
grep -q "libglfw3" "$scratch/depends" && grep -q "libosmesa6" "$scratch/depends"
dpkg-deb -c "$deb" > "$scratch/contents"
grep -q "usr/bin/blendmetric-studio" "$scratch/contents"
grep -q "applications/blendmetric-studio.desktop" "$scratch/contents"
echo "package ok: $(basename "$deb")"
