#!/usr/bin/env bash
# Formats every C++ source and header of the repository with clang-format (the root's .clang-format: Google
# style, 120 columns). With --check it changes nothing and fails, listing the files clang-format would
# change; scripts/test.sh (what CI runs) runs that check before building.
set -euo pipefail
cd "$(dirname "$0")/.."
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  mapfile -t files < <(git ls-files '*.cpp' '*.hpp')
else  # (an unpacked source archive)
  mapfile -t files < <(find . -name build -prune -o -name 'build-*' -prune -o \( -name '*.cpp' -o -name '*.hpp' \) -print | sort)
fi
if [ "${1:-}" = "--check" ]; then
  unformatted=()
  for f in "${files[@]}"; do
    clang-format --dry-run --Werror "$f" >/dev/null 2>&1 || unformatted+=("$f")
  done
  if [ ${#unformatted[@]} -gt 0 ]; then
    echo "format: ${#unformatted[@]} file(s) not as clang-format writes them (bash scripts/format.sh formats them):" >&2
    printf '  %s\n' "${unformatted[@]}" >&2
    exit 1
  fi
  echo "format: all ${#files[@]} C++ files as clang-format writes them"
else
  clang-format -i "${files[@]}"
fi
