#!/usr/bin/env bash
# Runs the libFuzzer targets of tests/fuzz: the scene parser, the ROS map importer, the certificate
# reader and the run-directory readers (events, trace, runs.jsonl, manifest), each for SECONDS
# (default 600 = 10 CPU-minutes), built with clang, ASan and UBSan into build-fuzz/. New inputs go to build-fuzz/corpus-TARGET (seeded from tests/fuzz/corpus/TARGET);
# crashes, leaks and time-outs to build-fuzz/findings-TARGET/. Turn each finding into a regression
# test by copying it into tests/fuzz/corpus/TARGET/ (ctest replays that folder) and fixing the cause.
# Inputs up to MAX_LEN bytes from the start (default 1 MiB, -len_control=0: deep nesting needs room;
# libFuzzer's own default is 4 kB, and its length control grows the limit only to ~20 kB in 10 minutes).
# Usage: [MAX_LEN=N] bash scripts/fuzz.sh [SECONDS] [TARGET...]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-600}
shift || true
targets=("${@:-scene certificate ros_map run_record}")
read -r -a targets <<< "${targets[*]}"
command -v clang++ > /dev/null || { echo "fuzz: clang++ is missing (apt-get install clang)" >&2; exit 2; }
CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCERTNAV_FUZZ=ON > /dev/null
# A target that finds something does not stop the others; the script fails at the end if any did.
found=0
for t in "${targets[@]}"; do
  cmake --build build-fuzz -j2 --target "certnav_fuzz_$t"
  mkdir -p "build-fuzz/corpus-$t" "build-fuzz/findings-$t"
  echo "fuzz: $t for $seconds s" >&2
  status=0
  ./build-fuzz/tests/fuzz/"certnav_fuzz_$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len="${MAX_LEN:-1048576}" -len_control=0 -print_final_stats=1 \
    -artifact_prefix="build-fuzz/findings-$t/" "build-fuzz/corpus-$t" "tests/fuzz/corpus/$t" > "build-fuzz/fuzz-$t.log" 2>&1 || status=$?
  tail -n 12 "build-fuzz/fuzz-$t.log"
  if [ "$status" -ne 0 ]; then
    echo "fuzz: $t FOUND an input that fails (exit $status): see build-fuzz/fuzz-$t.log and build-fuzz/findings-$t/" >&2
    found=1
  fi
done
exit "$found"
