#!/usr/bin/env bash
# Does scaleup reproduce the paper (issue 18)? Each quantitative claim of Shen et al. as a row:
# the claim, the paper's figure, scaleup's (with its band where it has one), whether they agree,
# the fidelity, the command and its wall time. Printed, and written to OUT/paper.json and
# OUT/paper.txt with the commit it was measured at.
#
#   bench/paper.sh [--quick] [--build DIR] [--out OUT] [--only ROW,ROW]
#
# Rows (the commands are verify's and sweep's, at their default fidelity; --quick coarse-grains
# every run to D/d 16, one filling each, and sweeps fewer points, so it runs in minutes and its
# numbers say only that the pipeline works):
#   table2_collapse   Fig. 9B: Table 2's scale-up collapses in revolutions
#   table2_full_rsd   Sec. 4.1: RSD at the end of spray 0.09-0.109 in the full drums, five samples
#   table3_medium     Fig. 12: Table 3's slices collapse, 10 -> 20 cm, RSD 0.1 at the end of spray
#   table3_large      Fig. 12: the same, 10 -> 30 cm
#   froude_optimum    Fig. 14: optimal Fr 0.009 from a 2nd-order fit against log10 Fr
#   regimes           Fig. 13: slipping at 1 rpm, rolling at 10-25 rpm, cascading at 50 rpm
#                     (bench/regimes.sh on the same slice, mechanics only, at the particles'
#                     wall friction 0.8 and at 0.45; --quick: 10 and 50 rpm at 0.8)
#   particle_size     Fig. 15A: smaller particles start at a larger RSD, as uniform after the same
#                     revolutions (each D/d's curves against the next's, by verify's criteria)
# --only runs the rows named (the others keep their last result in OUT, if any).
set -euo pipefail
cd "$(dirname "$0")/.."

build=build
out=
quick=0
only=
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) quick=1; shift ;;
    --build) build=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --only) only=$2; shift 2 ;;
    *) echo "bench/paper.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
out=${out:-$build/paper}
scaleup=$build/tools/scaleup
[ -x "$scaleup" ] || { echo "bench/paper.sh: no $scaleup (build first)" >&2; exit 2; }
mkdir -p "$out"
data=data/experiments

if [ "$quick" = 1 ]; then
  coarse=(--diameter-ratio 16)
  fillings=(--replicates 1)
  rpm=1,10,25,50
  regime_rpm="10 50"
  regime_walls="0.8"
  ratios=10,16
  size_replicates=2
else
  coarse=()
  fillings=()
  rpm=1,5,10,15,20,25,50
  regime_rpm="1 5 10 15 20 25 50"
  regime_walls="0.8 0.45"
  ratios=10,16,24
  size_replicates=3
fi
froude_cmd="sweep froude $data/fig14_froude_slice_lab.json --rpm $rpm ${coarse[*]}"
rows=("table2_collapse|verify $data/table2_lab.json --scale 2 ${coarse[*]} ${fillings[*]}"
      "table2_full_rsd|verify $data/table2_lab.json --scale 2 --geometry full --replicates 1 ${coarse[*]}"
      "table3_medium|verify $data/table3_small_to_medium.json ${coarse[*]} ${fillings[*]}"
      "table3_large|verify $data/table3_small_to_large.json ${coarse[*]} ${fillings[*]}"
      "froude_optimum|$froude_cmd"
      "regimes|bench/regimes.sh --rpm \"$regime_rpm\" --wall-friction \"$regime_walls\""
      "particle_size|sweep size $data/table3_small_slice_lab.json --diameter-ratios $ratios --scales 1 --replicates $size_replicates")

for r in "${rows[@]}"; do
  IFS='|' read -r name cmd <<<"$r"
  if [ -n "$only" ] && [[ ",$only," != *",$name,"* ]]; then continue; fi
  echo "== $name: $cmd (load $(cut -d' ' -f1-3 /proc/loadavg))" >&2
  rm -rf "${out:?}/$name"
  start=$(date +%s)
  if [[ $cmd == bench/* ]]; then
    # A bench script's row: its command as recorded, quotes and all, on this build.
    eval "bash $cmd --build \"\$build\" --out \"\$out/\$name\"" >"$out/$name.stdout"
  else
    # shellcheck disable=SC2086
    "$scaleup" $cmd --out "$out/$name" >"$out/$name.stdout"
  fi
  echo $(($(date +%s) - start)) >"$out/$name.wall"
  echo "$cmd" >"$out/$name.command"
done

commit=$(git rev-parse --short HEAD 2>/dev/null || echo unknown)
python3 bench/paper_table.py "$out" "$commit" "$quick" | tee "$out/paper.txt"
