#!/usr/bin/env bash
# Installs evo's Debian 12 packages and builds evo into build/ (Release with debug info).
# Usage: scripts/setup.sh [--no-install]   (--no-install: build only)
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(build-essential cmake pkg-config
          cyclonedds-dev cyclonedds-tools libprotobuf-dev protobuf-compiler
          libode-dev libeigen3-dev libspdlog-dev libgtest-dev libgmock-dev
          iproute2 procps openssl python3 python3-yaml python3-numpy nlohmann-json3-dev
          chromium-headless-shell)  # iproute2 .. chromium: the multi-host, secure-mode, deploy and report tests

if [[ "${1:-}" != "--no-install" ]]; then
  missing=()
  for p in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if ((${#missing[@]})); then
    SUDO=""
    [[ $(id -u) -ne 0 ]] && SUDO="sudo"
    echo "setup: installing ${missing[*]}"
    $SUDO apt-get update -q
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
  fi
fi

cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo
cmake --build build -j"$(nproc)"
echo "setup: built build/cli/evo"
