#!/usr/bin/env bash
# Runs every fuzz target of a build (make fuzz): each for the inputs tests/fuzz/CMakeLists.txt
# gives it, on its seed corpus tests/fuzz/corpus/NAME/ with its dictionary tests/fuzz/dict/NAME.dict,
# JOBS targets at a time. Exits non-zero when any target has a finding (a crash, a sanitizer
# report, an undocumented exception, an input taking over 10 s, more than 2 GB), after printing
# the end of its log.
#   tests/fuzz/run-fuzzers.sh BUILD_DIR [JOBS]
# Environment: FUZZ_RUNS (inputs for every target instead), FUZZ_SEED (libFuzzer's seed, 1 by
# default: the same inputs every run; 0 draws one), FUZZ_MAX_SECONDS (a guard per target, 60).
# New inputs a run finds go to BUILD_DIR/fuzz/corpus/NAME/ (the committed corpus stays as it
# is), findings to BUILD_DIR/fuzz/findings/NAME-*, logs to BUILD_DIR/fuzz/NAME.log; reproduce a
# finding with BUILD_DIR/tests/fuzz/ncslam_fuzz_NAME FILE.
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:?usage: tests/fuzz/run-fuzzers.sh BUILD_DIR [JOBS]}
jobs=${2:-1}
list=$build/tests/fuzz/fuzzers.txt
[[ -f $list ]] || { echo "run-fuzzers: no $list (configure with -DNCSLAM_BUILD_FUZZERS=ON)"; exit 1; }
work=$build/fuzz
rm -rf "$work"
mkdir -p "$work/findings"
# The targets write every input to a file: in memory where there is a tmpfs (6 times faster
# than /tmp on disk while another build is writing).
if [[ -z ${TMPDIR:-} && -d /dev/shm && -w /dev/shm ]]; then export TMPDIR=/dev/shm; fi

run_one() {
  local name=$1 runs=${FUZZ_RUNS:-$2}
  local log=$work/$name.log
  mkdir -p "$work/corpus/$name"
  local start=$SECONDS
  if ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
     LSAN_OPTIONS=suppressions=$PWD/tests/sanitize/lsan.supp \
     "$build/tests/fuzz/ncslam_fuzz_$name" -runs="$runs" -seed="${FUZZ_SEED:-1}" \
       -max_total_time="${FUZZ_MAX_SECONDS:-60}" -timeout=10 -rss_limit_mb=2048 \
       -dict="tests/fuzz/dict/$name.dict" -print_final_stats=1 \
       -artifact_prefix="$work/findings/$name-" "$work/corpus/$name" "tests/fuzz/corpus/$name" \
       > "$log" 2>&1; then
    echo "== fuzz $name: $(grep -h '^Done' "$log" || echo "stopped by the time guard"), $((SECONDS - start)) s"
  else
    tail -n 60 "$log"
    echo "== fuzz $name: FINDING in $((SECONDS - start)) s (log: $log; input: $work/findings/)"
    return 1
  fi
}
export -f run_one
export build work

# xargs runs JOBS at a time and exits non-zero when any run does.
xargs -P "$jobs" -L 1 bash -c 'run_one "$@"' _ < "$list"
