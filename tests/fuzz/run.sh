#!/usr/bin/env bash
# Run every libFuzzer harness of a fuzz build for a bounded time under ASan + UBSan,
# seeded from the shipped samples; fails on any finding (crash, leak, timeout, OOM,
# sanitizer report). Usage: tests/fuzz/run.sh BUILD_DIR SECONDS_PER_HARNESS
set -euo pipefail
build=$1
seconds=$2
src="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
work="$build/fuzz-work"
rm -rf "$work"
mkdir -p "$work/seeds/pcd" "$work/seeds/yaml" "$work/seeds/image" "$work/artifacts"
"$build/tests/fuzz/make_pcd_seeds" "$work/seeds/pcd"
cp "$src"/samples/grippers/*.yaml "$src"/samples/cameras/*.yaml "$src"/samples/scenes/*.yaml \
  "$work/seeds/yaml/"
cp "$src"/tests/fuzz/seeds/* "$work/seeds/image/"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:allocator_may_return_null=0
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export LSAN_OPTIONS=suppressions="$src/tests/lsan.supp"
status=0
for h in fuzz_pcd fuzz_frame fuzz_yaml fuzz_image; do
  case $h in
    fuzz_pcd) seeds="$work/seeds/pcd" ;;
    fuzz_yaml) seeds="$work/seeds/yaml" ;;
    fuzz_image) seeds="$work/seeds/image" ;;
    *) seeds="" ;;
  esac
  mkdir -p "$work/corpus/$h"
  echo "--- $h: $seconds s"
  if ! "$build/tests/fuzz/$h" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
      -max_len=65536 -print_final_stats=1 -artifact_prefix="$work/artifacts/$h-" \
      "$work/corpus/$h" $seeds > "$work/$h.log" 2>&1; then
    echo "$h: FINDING (log $work/$h.log, inputs in $work/artifacts)"
    tail -40 "$work/$h.log"
    status=1
  fi
  grep -E "^stat::number_of_executed_units|^stat::peak_rss_mb" "$work/$h.log" || true
done
exit $status
