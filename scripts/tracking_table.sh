#!/usr/bin/env bash
# The Table III-style tracking table of docs/TRACKING.md: `ncslam track --no-trfe` on every
# preset x seed (300 frames, 640x480), scored with `ncslam eval` (first-frame alignment).
#   scripts/tracking_table.sh [NCSLAM_BINARY] [WORK_DIR] [extra `track` flags...]
# Sequences are generated once into WORK_DIR/seq/PRESET_sSEED and reused; runs go to
# WORK_DIR/run/PRESET_sSEED. Prints one line per run (E_R deg, E_P, frame rate, lost frames, the
# longest run of consecutive lost frames and, when the run wrote model.ply, the chamfer distance
# relative to the true model's diagonal, its accuracy and completeness in cm, and the longest
# reconstruction round in s, the fraction of the true surface the sequence's depth measured and
# the chamfer distance over that part, relative, and the chamfer distance a model of exactly that
# part would score, relative: the floor of a reconstruction of what was measured) and the means
# per seed.
set -euo pipefail
NCSLAM=${1:-build/apps/ncslam}
WORK=${2:-/tmp/ncslam_table}
shift $(( $# >= 2 ? 2 : $# ))
PRESETS=${PRESETS:-"hubble_large_motion gaofen_specular cubesat_symmetric gaofen_partial gaofen_approach"}
SEEDS=${SEEDS:-"1 2 3"}
mkdir -p "$WORK/seq" "$WORK/run"
printf '%-22s %4s %8s %8s %7s %5s %5s %9s %7s %8s %7s %6s %9s %9s\n' preset seed E_R_deg E_P Hz \
  lost lrun chamfer acc_cm compl_cm round_s obs obs_chamf obs_floor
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
lrun = re.search(r'longest_lost_run:\s*([0-9]+)', text)
rnd = re.search(r'longest_round_s:\s*([0-9.eE+-]+)', text)
nan = float('nan')
ch = find(j, 'chamfer_rel')
print(f"{preset:<22} {seed:>4} {find(j,'E_R_deg'):8.3f} {find(j,'E_P'):8.4f} "
      f"{float(hz.group(1)) if hz else nan:7.1f} {lost.group(1) if lost else '0':>5} "
      f"{lrun.group(1) if lrun else '0':>5} "
      f"{ch if ch is not None else nan:9.5f} {find(j,'accuracy_cm') or nan:7.3f} "
      f"{find(j,'completeness_cm') or nan:8.2f} {float(rnd.group(1)) if rnd else nan:7.2f} "
      f"{find(j,'observed_fraction') or nan:6.3f} {find(j,'observed_chamfer_rel') or nan:9.5f} "
      f"{find(j,'observed_floor_rel') or nan:9.5f}")
PY
  done
done | tee "$WORK/table.txt"
python3 - "$WORK/table.txt" <<'PY'
import sys, collections
rows = [l.split() for l in open(sys.argv[1]) if l.strip() and not l.startswith("preset")]
by = collections.defaultdict(list)
for r in rows: by[r[1]].append((float(r[2]), float(r[3]), float(r[4]), float(r[7]), float(r[8]),
                                float(r[12]) if len(r) > 12 else float('nan'),
                                float(r[13]) if len(r) > 13 else float('nan')))
for s, v in sorted(by.items()):
    n = len(v)
    print(f"seed {s}: mean E_R {sum(x[0] for x in v)/n:.3f} deg, mean E_P {sum(x[1] for x in v)/n:.4f}, "
          f"median Hz {sorted(x[2] for x in v)[n//2]:.1f}, mean chamfer {sum(x[3] for x in v)/n:.5f}, "
          f"mean accuracy {sum(x[4] for x in v)/n:.3f} cm, "
          f"mean observed-part chamfer {sum(x[5] for x in v)/n:.5f}, "
          f"mean observed-part floor {sum(x[6] for x in v)/n:.5f}")
PY
