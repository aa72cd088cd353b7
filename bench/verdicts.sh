#!/usr/bin/env bash
# Does verify tell a right scale-up from a wrong one (issue 17)? `scaleup verify` at its default
# fidelity and band on the paper's scale-ups, which keep the five groups, and on rules engineers
# use that break them; one table of case, expected and given verdict, the two questions, the
# deciding criterion with its numbers, and wall time, printed and written to OUT/verdicts.txt.
#
#   bench/verdicts.sh [--quick] [--build DIR] [--out OUT] [-- extra verify options]
#
# The cases (data/experiments, each file's `source` says what it breaks and what the physics
# predicts):
#   table2            table2_lab.json --scale 2: Table 2's design (Fr, C_Q kept)      collapse
#   table3_large      table3_small_to_large.json: Table 3's slices, 10 -> 30 cm      collapse
#   tip_speed         table2_tip_speed_proposal.json: Fr / 2, C_Q x 2               no collapse
#   constant_rpm      table2_constant_rpm_proposal.json: Fr x 2, C_Q kept           no collapse
#   spray_rate        table2_spray_rate_proposal.json: C_Q x 1.25 (near the edge)   no collapse
# --quick runs the tiny test cases instead (seconds): the design of tiny_verify_lab.json and its
# tip-speed proposal. --build DIR: scaleup's build (default build, Release). Needs python3 for
# reading the reports.
set -euo pipefail
cd "$(dirname "$0")/.."

build=build
out=
quick=0
extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) quick=1; shift ;;
    --build) build=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --) shift; extra=("$@"); break ;;
    *) echo "bench/verdicts.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
out=${out:-$build/verdicts}
scaleup=$build/tools/scaleup
[ -x "$scaleup" ] || { echo "bench/verdicts.sh: no $scaleup (build first)" >&2; exit 2; }
mkdir -p "$out"
data=data/experiments

if [ "$quick" = 1 ]; then
  tiny=(--diameter-ratio 16 --settle "0.3 s" --replicates 2)
  cases=("tiny_right|collapse|$data/tiny_verify_lab.json --scale 2"
         "tiny_tip_speed|no collapse|$data/tiny_verify_tip_speed_proposal.json")
else
  tiny=()
  cases=("table2|collapse|$data/table2_lab.json --scale 2"
         "table3_large|collapse|$data/table3_small_to_large.json"
         "tip_speed|no collapse|$data/table2_tip_speed_proposal.json"
         "constant_rpm|no collapse|$data/table2_constant_rpm_proposal.json"
         "spray_rate|no collapse|$data/table2_spray_rate_proposal.json")
fi

for c in "${cases[@]}"; do
  IFS='|' read -r name expected args <<<"$c"
  echo "== $name: scaleup verify $args ${tiny[*]} ${extra[*]} (load $(cut -d' ' -f1-3 /proc/loadavg))" >&2
  # shellcheck disable=SC2086
  "$scaleup" verify $args "${tiny[@]}" "${extra[@]}" --out "$out/$name" --json >"$out/$name.json"
  echo "$expected" >"$out/$name.expected"
done

python3 - "$out" "${cases[@]}" <<'EOF' | tee "$out/verdicts.txt"
import json, sys
out, cases = sys.argv[1], sys.argv[2:]
print(f"{'case':<14} {'expected':<12} {'verdict':<12} {'scales':<7} {'product':<8} "
      f"{'deciding criterion: lab, plant, difference / tolerance (band)':<64} {'wall':>8}")
for c in cases:
    name, expected, _ = c.split('|', 2)
    r = json.load(open(f"{out}/{name}/report.json"))
    v = r["verdict"]
    crit = v.get("criteria", [])
    failed = [x for x in crit if not x["passed"]]
    def ratio(x):
        return abs(x["difference"]) / x["tolerance"] if x["difference"] is not None else 0.0
    pick = max(failed or crit, key=ratio) if crit else None
    def num(x):
        return "-" if x is None else f"{x:.3g}"
    what = (f"{pick['name']}: {num(pick['lab'])}, {num(pick['plant'])}, "
            f"{num(pick['difference'])} / {num(pick['tolerance'])} ({num(pick['band'])})"
            if pick else v["reason"])
    yes = lambda b: "yes" if b else "no"
    print(f"{name:<14} {expected:<12} {v['words']:<12} {yes(v.get('process_scales')):<7} "
          f"{yes(v.get('product_same')):<8} {what:<64} {r['timings']['wall_time_s']:>7.0f}s")
print(f"band: {v.get('band_source', '-')}")
EOF
