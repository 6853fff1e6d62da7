#!/usr/bin/env bash
# Installs what is missing, builds certnav and runs `certnav demo` (the README's first command).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j2 --target certnav
./build/cli/certnav demo --out certnav-demo "$@"
