#!/usr/bin/env bash
# Runs every test (unit, end-to-end over real DDS on loopback, fault tests) with CTest.
# Usage: scripts/test.sh [extra ctest arguments]   (after scripts/setup.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
ctest --test-dir build -j2 --output-on-failure --timeout 300 "$@"
