#!/usr/bin/env bash
# Installs what is missing, builds certnav with warnings as errors and runs the whole test suite, then
# the same suite again built with AddressSanitizer + UndefinedBehaviorSanitizer (the CLI tests then run
# the sanitized certnav too). The Release suite includes the installed package's test
# (tests/package/install_test.sh: cmake --install into a fresh prefix, the example consumer built
# against it, the Python module's pytest suite and example from it). This is the README's test command;
# .ci/run calls it verbatim.
# Before building, every C++ file must be as clang-format writes it (scripts/format.sh --check).
# CERTNAV_SANITIZERS=0 skips the sanitizer pass (a quicker local run).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/format.sh --check  # every C++ file as clang-format writes it (.clang-format)
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DCERTNAV_WERROR=ON -DCERTNAV_PYTHON=ON
cmake --build build -j2
ctest --test-dir build --output-on-failure -j2
if [ "${CERTNAV_SANITIZERS:-1}" != "0" ]; then
  # (no -Werror here: GCC 12 reports false -Wmaybe-uninitialized inside std::regex under ASan; the
  # Release build above enforces the warnings)
  cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCERTNAV_SANITIZE=ON -DCERTNAV_WERROR=OFF \
    -DCERTNAV_PYTHON=OFF  # (the interpreter is not sanitized: the Python module is tested in the Release pass)
  cmake --build build-asan -j2
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1 \
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build-asan --output-on-failure -j2
fi
