#!/usr/bin/env bash
# scaleup against LIGGGHTS 3.8 on the paper's Table 3 small slice (issue #6, "LIGGGHTS side by
# side"): particle-steps per second at 1 and 2 cores, their ratios, and the dynamic angle of
# repose of each, in one run on this machine. LIGGGHTS gets the deck `scaleup export liggghts`
# writes (same material, contact law, drum, rotation and time step; its header lists where the
# physics differs), with the domain cut along the drum axis on 2 ranks. scaleup runs LIGGGHTS'
# rolling model (rolling_model cdt) for the timings and the cdt angle, and its default EDEM type A
# for a second angle.
#
#   bench/liggghts_compare.sh [--steps N] [--rounds K] [--revolutions R] [--no-angles] [--normal-model M]
#                             [--build DIR] [--work DIR]
#
# --steps N        steps timed after settling and 0.3 s of rotation (default 4000, as bench_slice)
# --rounds K       throughput rounds, each LIGGGHTS on 1 core, on 2 ranks, then scaleup (default 1)
# --revolutions R  of the angle runs (default 2, as the paper); the angle is averaged over the
#                  last revolution, or over the second half of the run when R <= 1
# --no-angles      throughput only; the angle runs take most of the time
# --no-throughput  angles only (a loaded machine may run the two halves side by side)
# --normal-model M hertz_edem (the scene's, default) or hertz_no_tension, in both codes (the deck
#                  carries it as LIGGGHTS' limitForce on, with the restitution that gives its
#                  damping scaleup's)
# --build DIR   scaleup's CMake build directory (default: build; configured Release if missing)
# --work DIR    where the runs go (default: DIR/liggghts_compare, emptied first)
#
# Timings on a shared machine are noisy: each is the best of two or three per round (two timed
# runs in one LIGGGHTS process, three alternating rounds in bench_slice), the best over the
# rounds is compared (other tenants' load comes and goes within minutes here, and each code gets
# its quiet moments only by being run in turn with the other), and the load average is printed
# beside each.
set -euo pipefail
cd "$(dirname "$0")/.."

steps=4000
rounds=1
revolutions=2
angles=1
throughput=1
build=build
work=
normal_model=hertz_edem
while [ $# -gt 0 ]; do
  case "$1" in
    --steps) steps=$2; shift 2 ;;
    --rounds) rounds=$2; shift 2 ;;
    --revolutions) revolutions=$2; shift 2 ;;
    --no-angles) angles=0; shift ;;
    --no-throughput) throughput=0; shift ;;
    --normal-model) normal_model=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    --work) work=$2; shift 2 ;;
    *) echo "usage: $0 [--steps N] [--rounds K] [--revolutions R] [--no-angles] [--no-throughput] [--normal-model M] [--build DIR] [--work DIR]" >&2; exit 2 ;;
  esac
done
case "$normal_model" in hertz_edem | hertz_no_tension) ;; *) echo "--normal-model: expected hertz_edem or hertz_no_tension, got '$normal_model'" >&2; exit 2 ;; esac
# bench_slice runs the scene's hertz_edem; the throughput compares that only.
if [ "$normal_model" != hertz_edem ] && [ "$throughput" = 1 ]; then
  echo "--normal-model $normal_model: angles only (add --no-throughput)" >&2
  exit 2
fi
scene=data/experiments/scenes/table3_small_slice.json
work=${work:-$build/liggghts_compare}

# LIGGGHTS from Debian (it pulls OpenMPI); the package's binary, not whatever is first on PATH.
if ! dpkg -s liggghts >/dev/null 2>&1; then
  apt-get install -y liggghts || { apt-get update && apt-get install -y liggghts; }
fi
liggghts=$(dpkg -L liggghts | grep -m1 '/bin/liggghts$')

if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release
fi
cmake --build "$build" -j2 --target bench_slice scaleup angle_from_dump
scaleup=$build/tools/scaleup
bench_slice=$build/bench/bench_slice
angle_from_dump=$build/bench/angle_from_dump

rm -rf "$work"
mkdir -p "$work"
work=$(cd "$work" && pwd)
load() { cut -d' ' -f1-3 /proc/loadavg; }
echo "load average at the start: $(load)"

# The slice with the run's length and settle time (both codes settle at most 0.5 s), in each
# rolling model.
variant() {  # MODEL OUT.json
  python3 - "$scene" "$1" "$revolutions" "$2" "$normal_model" <<'PY'
import json, sys
scene, model, revolutions, out, normal = sys.argv[1:]
s = json.load(open(scene))
s["rolling_model"] = model
s["normal_model"] = normal
s["run"] = {"settle": "0.5 s", "revolutions": float(revolutions)}
json.dump(s, open(out, "w"), indent=1)
PY
}
variant cdt "$work/slice_cdt.json"
variant epsd_type_a "$work/slice_type_a.json"
# Average over the last revolution, or the second half of a run of at most one revolution.
span=$(awk -v r="$revolutions" 'BEGIN { print (r <= 1 ? r / 2 : 1) }')

# Best particle-steps/s of a LIGGGHTS log's last two runs, from its own timing lines:
# "Loop time of X on P procs for N steps with M atoms[, finish time ...]".
liggghts_rate() {
  grep '^Loop time of' "$1" | tail -2 | awk '{ r = $9 * $12 / $4; if (r > best) best = r } END { printf "%.4g", best }'
}
best() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.4g", (a > b ? a : b) }'; }

lg1=0 lg2=0 su1=0 su2=0
if [ "$throughput" = 1 ]; then
"$scaleup" export liggghts "$work/slice_cdt.json" --out "$work/bench" --settle "0.5 s" --bench-steps "$steps"
scaleup_rate() {  # best over the bench_slice runs of "[round K,] threads T: X M particle-steps/s"
  cat "$work"/bench_slice.*.txt | awk -v t="$1" '{
      for (i = 1; i + 2 <= NF; ++i)
        if ($i == "threads" && $(i + 1) == t":" && $(i + 3) == "M") { r = $(i + 2) * 1e6; if (r > best) best = r }
    } END { printf "%.4g", best }'
}
for round in $(seq "$rounds"); do
  echo "--- throughput round $round of $rounds ---"
  # LIGGGHTS at 1 core and 2 ranks (processors 1 1 *: slabs along z)
  (cd "$work/bench" && "$liggghts" -in in.drum -log log.np1 > screen.np1)
  r=$(liggghts_rate "$work/bench/log.np1")
  lg1=$(best "$lg1" "$r")
  echo "LIGGGHTS 1 core: $r particle-steps/s (load $(load))"
  (cd "$work/bench" && mpirun --allow-run-as-root -np 2 "$liggghts" -in in.drum -log log.np2 > screen.np2)
  grep -q '1 by 1 by 2 MPI processor grid' "$work/bench/screen.np2" || { echo "LIGGGHTS did not cut along z" >&2; exit 1; }
  r=$(liggghts_rate "$work/bench/log.np2")
  lg2=$(best "$lg2" "$r")
  echo "LIGGGHTS 2 ranks: $r particle-steps/s (load $(load))"
  # scaleup's bench_slice (same scene in code, cdt; prints 1 and 2 threads)
  # (settled once, in round 1; every timed run starts from that bed, as LIGGGHTS' first does)
  "$bench_slice" "$steps" 8000 cdt "$work/slice_start.ckpt" | tee "$work/bench_slice.$round.txt"
  echo "(load $(load))"
done
su1=$(scaleup_rate 1)
su2=$(scaleup_rate 2)
fi

# ---- dynamic angle of repose at 12.7 rpm, averaged over the last `span` revolutions ----
lg_angle="not run (--no-angles)"
su_angle="not run (--no-angles)"
sa_angle="not run (--no-angles)"
lg_long=""
su_long=""
if [ "$angles" = 1 ]; then
  "$scaleup" export liggghts "$work/slice_cdt.json" --out "$work/angle" --settle "0.5 s"
  (cd "$work/angle" && mpirun --allow-run-as-root -np 2 "$liggghts" -in in.drum -log log.np2 > screen.np2)
  # Dumps are written every 1/20 revolution over the last revolution (all of a shorter run).
  mapfile -t dumps < <(ls "$work"/angle/dump_*.txt | sort -t_ -k2 -n)
  keep=$(awk -v r="$revolutions" -v n="${#dumps[@]}" 'BEGIN { print (r <= 1 ? int(n / 2) + 1 : n) }')
  "$angle_from_dump" "$work/slice_cdt.json" "${dumps[@]: -$keep}" > "$work/angle/angles.txt"
  lg_angle=$(tail -1 "$work/angle/angles.txt" | sed 's/^angle of repose //')
  lg_long=$(grep '^Loop time of' "$work/angle/log.np2" | awk '{ t += $4; ps += $9 * $12 } END { printf "%.4g", ps / t }')
  # The same average over scaleup's timeseries (rows every 1/20 revolution; 0 = no surface).
  series_angle() {
    awk -F, -v r="$revolutions" -v span="$span" 'NR > 1 && $2 > r - span - 1e-9 && $4 != 0 {
        n++; s += $4; q += $4 * $4 }
      END { m = s / n; sd = n > 1 ? sqrt((q - n * m * m) / (n - 1)) : 0
            printf "%.2f deg (std %.2f, %d samples)", m, sd, n }' "$1"
  }
  for model in cdt type_a; do
    "$scaleup" simulate "$work/slice_$model.json" --out "$work/scaleup_$model" --threads 2 | tee "$work/simulate_$model.txt"
  done
  su_angle=$(series_angle "$work/scaleup_cdt/timeseries.csv")
  sa_angle=$(series_angle "$work/scaleup_type_a/timeseries.csv")
  su_long=$(grep -o '"particle_steps_per_second": *[-0-9.eE+]*' "$work/scaleup_cdt/summary.json" | sed 's/.*: *//' | xargs printf "%.4g")
fi

ratio() { awk -v a="$1" -v b="$2" 'BEGIN { if (b > 0) printf "%.2f", a / b; else print "-" }'; }
mps() { awk -v r="$1" 'BEGIN { printf "%6.2f M", r / 1e6 }'; }
cat <<EOF

=== Table 3 small slice: 8000 x 2.5 mm, D 10 cm, W 4 cm periodic, 12.7 rpm, Table 1 material ===
particle-steps/s, $steps steps after settling and 0.3 s of rotation, both cdt, best of $rounds round(s)
(each round: best of 2 timed runs of LIGGGHTS, of 3 of scaleup):
                      1 core       2 cores
  LIGGGHTS 3.8       $(mps "$lg1")     $(mps "$lg2")   (2 MPI ranks, domain cut along z)
  scaleup            $(mps "$su1")     $(mps "$su2")   (bench_slice, OpenMP threads)
  scaleup/LIGGGHTS   $(ratio "$su1" "$lg1")x        $(ratio "$su2" "$lg2")x
EOF
if [ "$angles" = 1 ]; then
  cat <<EOF
whole $revolutions-revolution runs on 2 cores: LIGGGHTS $(mps "$lg_long") (all its runs, with dumps),
  scaleup $(mps "$su_long") (scaleup simulate, cdt, settling included)
dynamic angle of repose, $revolutions revolutions, mean of the last $span revolution (scaleup's observer on all),
normal model $normal_model:
  LIGGGHTS 3.8 (cdt)      $lg_angle
  scaleup, cdt            $su_angle
  scaleup, EDEM type A    $sa_angle
EOF
fi
echo "load average at the end: $(load)   (2 cores; other work on the machine slows both codes)"
echo "runs in $work"
