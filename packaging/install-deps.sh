#!/usr/bin/env bash
# Installs Blendmetric's build and test dependencies from Debian 12 packages.
# Idempotent: packages already present are skipped, and apt-get runs only when
# something is missing.
set -euo pipefail

PACKAGES=(
  build-essential clang libclang-rt-14-dev cmake ninja-build pkg-config
  libopenmesh-dev libeigen3-dev libceres-dev libglm-dev
  libglfw3-dev libimgui-dev libosmesa6-dev libgl-dev
  nlohmann-json3-dev libcli11-dev libgtest-dev libgmock-dev googletest libbenchmark-dev
  libstb-dev libtinygltf-dev libcpp-httplib-dev libsqlite3-dev
  chromium
)
# The web experiment is built with npm (jsPsych, pinned by app/web/package-lock.json);
# Debian's nodejs and npm unless a Node.js with npm is already installed.
if ! command -v npm >/dev/null 2>&1; then PACKAGES+=(nodejs npm); fi

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
