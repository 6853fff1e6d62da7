#!/usr/bin/env bash
# Installs what is missing, builds certnav with warnings as errors and runs the whole test suite.
# This is the README's test command; .ci/run calls it verbatim.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DCERTNAV_WERROR=ON
cmake --build build -j2
ctest --test-dir build --output-on-failure -j2
