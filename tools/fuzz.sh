#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz with clang++ (SCALEUP_FUZZ, build-fuzz/) and runs
# each for a bounded time, under ASan and UBSan, on a copy of its committed corpus (the copy
# grows; tests/fuzz/corpus stays as it is). A crash, sanitizer report, leak, uncaught exception,
# timeout or memory blow-up fails, and its reproducer's path is printed. Called by tools/test.sh.
#   FUZZ_SECONDS   time per target (default 30)
#   FUZZ_TARGETS   which targets (default all)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${FUZZ_SECONDS:-30}
targets=(${FUZZ_TARGETS:-lab_case proposal scene quantity checkpoint_header measured_csv})
cmake -S . -B build-fuzz -DSCALEUP_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++ >/dev/null
cmake --build build-fuzz -j"$(nproc)"

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
artifacts=build-fuzz/artifacts
failed=()
for t in "${targets[@]}"; do
  cp -r "tests/fuzz/corpus/$t" "$work/$t"
  rm -rf "$artifacts/$t" && mkdir -p "$artifacts/$t"
  log=build-fuzz/fuzz_$t.log
  if build-fuzz/tests/fuzz/fuzz_"$t" "$work/$t" -dict=tests/fuzz/fuzz.dict \
       -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
       -artifact_prefix="$artifacts/$t/" -print_final_stats=1 >"$log" 2>&1; then
    runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
    rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log")
    echo "fuzz_$t: ${runs:-?} runs in ${seconds} s (${rate:-?} exec/s), corpus $(ls "$work/$t" | wc -l) files"
  else
    failed+=("$t")
    echo "fuzz_$t: FAILED; log $log, last lines:" >&2
    tail -n 40 "$log" >&2
    echo "reproducer(s), to keep as a failing test, copy into tests/fuzz/corpus/$t/:" >&2
    ls -1 "$artifacts/$t"/* >&2 || true
  fi
done
if ((${#failed[@]})); then
  echo "fuzzing found problems in: ${failed[*]}" >&2
  exit 1
fi
