#!/usr/bin/env bash
# The Table III-style tracking table of docs/TRACKING.md: `ncslam track --no-trfe` on every
# preset x seed (300 frames, 640x480), scored with `ncslam eval` (first-frame alignment).
#   scripts/tracking_table.sh [NCSLAM_BINARY] [WORK_DIR] [extra `track` flags...]
# Sequences are generated once into WORK_DIR/seq/PRESET_sSEED and reused; runs go to
# WORK_DIR/run/PRESET_sSEED. Prints one line per run (E_R deg, E_P, frame rate, lost frames) and
# the mean E_R / E_P per seed.
set -euo pipefail
NCSLAM=${1:-build/apps/ncslam}
WORK=${2:-/tmp/ncslam_table}
shift $(( $# >= 2 ? 2 : $# ))
PRESETS=${PRESETS:-"hubble_large_motion gaofen_specular cubesat_symmetric gaofen_partial gaofen_approach"}
SEEDS=${SEEDS:-"1 2 3"}
mkdir -p "$WORK/seq" "$WORK/run"
printf '%-22s %4s %8s %8s %7s %5s\n' preset seed E_R_deg E_P Hz lost
for seed in $SEEDS; do
  for preset in $PRESETS; do
    seq="$WORK/seq/${preset}_s$seed"
    run="$WORK/run/${preset}_s$seed"
    [[ -f $seq/meta.yaml ]] || "$NCSLAM" generate --preset "$preset" --seed "$seed" --out "$seq" >/dev/null
    rm -rf "$run"
    "$NCSLAM" track --data "$seq" --out "$run" --no-trfe --no-plot "$@" >/dev/null
    json=$("$NCSLAM" eval --gt "$seq" --est "$run" --json)
    python3 - "$preset" "$seed" "$run/run.yaml" "$json" <<'PY'
import json, re, sys
preset, seed, run_yaml, js = sys.argv[1:]
j = json.loads(js)
def find(d, k):
    if isinstance(d, dict):
        if k in d: return d[k]
        for v in d.values():
            r = find(v, k)
            if r is not None: return r
    return None
text = open(run_yaml).read()
hz = re.search(r'frame_rate_hz:\s*([0-9.eE+-]+)', text)
lost = re.search(r'\blost:\s*([0-9]+)', text)
print(f"{preset:<22} {seed:>4} {find(j,'E_R_deg'):8.3f} {find(j,'E_P'):8.4f} "
      f"{float(hz.group(1)) if hz else float('nan'):7.1f} {lost.group(1) if lost else '0':>5}")
PY
  done
done | tee "$WORK/table.txt"
python3 - "$WORK/table.txt" <<'PY'
import sys, collections
rows = [l.split() for l in open(sys.argv[1]) if l.strip()]
by = collections.defaultdict(list)
for r in rows: by[r[1]].append((float(r[2]), float(r[3]), float(r[4])))
for s, v in sorted(by.items()):
    n = len(v)
    print(f"seed {s}: mean E_R {sum(x[0] for x in v)/n:.3f} deg, mean E_P {sum(x[1] for x in v)/n:.4f}, "
          f"median Hz {sorted(x[2] for x in v)[n//2]:.1f}")
PY
