#!/usr/bin/env bash
# The flow regimes of the paper's Fig. 13 slice (issue 18): data/experiments/scenes/
# fig13_regime_slice.json run by `scaleup simulate` at each speed and wall friction, the regime
# and what decided it (wall slip, angle swing against the fits' scatter, mean bend against its
# standard error) in one table, printed and written to OUT/regimes.txt. Mechanics only: the
# regime is the bed's, the spray does not enter it.
#
#   bench/regimes.sh [--rpm "1 5 10 15 20 25 50"] [--wall-friction "0.8 0.45"] [--build DIR] [--out OUT]
#
# Each run turns 3 revolutions (1.5 at speeds below 2 rpm) and is judged on its last revolution's
# 20 samples. About 10 minutes on two cores for the defaults, a third of it at 1 rpm. The
# paper gives no wall friction: 0.8 is the particles' own (scaleup's default wall), 0.45 the one at
# which this slice shows every regime of Fig. 13 (README, "Regimes the kernel shows").
set -euo pipefail
cd "$(dirname "$0")/.."

rpms="1 5 10 15 20 25 50"
walls="0.8 0.45"
build=build
out=
while [ $# -gt 0 ]; do
  case "$1" in
    --rpm) rpms=$2; shift 2 ;;
    --wall-friction) walls=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    *) echo "bench/regimes.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
out=${out:-$build/regimes}
scaleup=$build/tools/scaleup
[ -x "$scaleup" ] || { echo "bench/regimes.sh: no $scaleup (build first)" >&2; exit 2; }
mkdir -p "$out"
scene=data/experiments/scenes/fig13_regime_slice.json

for wall in $walls; do
  for rpm in $rpms; do
    run=$out/rpm${rpm}_wall${wall}
    python3 - "$scene" "$rpm" "$wall" "$run.json" <<'PY'
import json, sys
scene, rpm, wall, path = sys.argv[1:]
s = json.load(open(scene))
s["speed"] = f"{rpm} rpm"
s["wall"]["static_friction"] = float(wall)
s["run"]["revolutions"] = 1.5 if float(rpm) < 2 else 3
json.dump(s, open(path, "w"), indent=1)
PY
    start=$(date +%s.%N)
    "$scaleup" simulate "$run.json" --out "$run" > "$run.log" 2>&1 || { cat "$run.log" >&2; exit 1; }
    awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.0f\n", b - a }' > "$run/wall_s"
  done
done

PYTHONPATH=bench python3 - "$out" $walls -- $rpms <<'PY' | tee "$out/regimes.txt"
import json, sys, os
from fig13 import paper_regime
out = sys.argv[1]
split = sys.argv.index("--")
walls, rpms = sys.argv[2:split], sys.argv[split + 1:]
print("Fig. 13 slice, D = 20 cm, W = 8 cm, 6.2 mm (D/d 32), type A mu_r 0.1; last revolution's samples")
print("%-6s %-5s %-9s %-10s %-11s %6s %14s %16s %6s %6s" % ("rpm", "mu_w", "Fr", "paper", "scaleup", "angle",
      "swing/fit deg", "bend/fit deg", "slip", "wall s"))
for wall in walls:
    for rpm in rpms:
        run = os.path.join(out, f"rpm{rpm}_wall{wall}")
        d = json.load(open(os.path.join(run, "summary.json")))
        wall_s = open(os.path.join(run, "wall_s")).read().strip()
        print("%-6s %-5s %-9.2g %-10s %-11s %6.1f %6.2f / %5.2f %+7.1f / %5.1f %6.3f %6s" % (
            rpm, wall, d["froude"], paper_regime(rpm) or "-", d["regime"], d["angle_of_repose_deg"],
            d["angle_of_repose_std_deg"], d["angle_fit_error_deg"], d["surface_bend_deg"], d["bend_fit_error_deg"],
            d["wall_slip_ratio"], wall_s))
PY
