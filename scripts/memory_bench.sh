#!/usr/bin/env bash
# Bounded memory over long runs (docs/RELIABILITY.md "Memory"): `ncslam track` on the first 300
# frames and on all N frames of one generated `demo` sequence, in separate processes (a peak
# only grows within one), and the ratio of their peak resident memory (run.yaml peak_rss_mb).
#   scripts/memory_bench.sh [NCSLAM_BINARY] [WORK_DIR] [N] [extra `track` flags...]
# The sequence is generated once into WORK_DIR/demo_N (N = 3000: about 1.5 GB, 2 minutes).
set -euo pipefail
NCSLAM=${1:-build/apps/ncslam}
WORK=${2:-/tmp/ncslam_memory}
FRAMES=${3:-3000}
shift $(( $# >= 3 ? 3 : $# ))
seq="$WORK/demo_$FRAMES"
mkdir -p "$WORK"
[[ -f $seq/meta.yaml ]] || "$NCSLAM" generate --preset demo --frames "$FRAMES" --out "$seq" >/dev/null
peak() { sed -n 's/^peak_rss_mb: \([0-9.]*\).*/\1/p' "$1/run.yaml"; }
field() { sed -n "s/^  $2: \([0-9.]*\).*/\1/p" "$1/run.yaml" | head -1; }
printf '%7s %9s %10s %10s %12s %8s\n' frames keyframes peak_rss_mb images_mb base_field_mb lrun
for n in 300 "$FRAMES"; do
  run="$WORK/run_$n"
  rm -rf "$run"
  "$NCSLAM" track --data "$seq" --out "$run" --max-frames "$n" --no-trfe --no-plot "$@" >/dev/null
  printf '%7s %9s %10s %10s %12s %8s\n' "$n" "$(sed -n 's/^keyframes: //p' "$run/run.yaml")" \
    "$(peak "$run")" "$(field "$run" peak_images_mb)" "$(field "$run" peak_base_field_mb)" \
    "$(field "$run" longest_lost_run)"
done
python3 -c "import sys; a, b = map(float, sys.argv[1:]); print(f'peak RSS {b:.0f} MB at $FRAMES frames vs {a:.0f} MB at 300: {100 * (b / a - 1):+.0f}%')" \
  "$(peak "$WORK/run_300")" "$(peak "$WORK/run_$FRAMES")"
