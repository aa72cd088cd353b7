#!/usr/bin/env bash
# Regenerates the stored reference of `scaleup bench fidelity` (issue 17):
# data/experiments/fidelity_reference_d30_runs.json, the direct coupled run of the D/d 30 lab
# slice and its D/d 60 plant (data/experiments/fidelity_reference_d30_lab.json, 1238 and 9904
# spheres), three replicates each. About 45 minutes on two cores; a bench then reads it with
#
#   scaleup bench fidelity data/experiments/fidelity_reference_d30_lab.json \
#     --reference data/experiments/fidelity_reference_d30_runs.json --out DIR
#
# instead of rerunning the replicates. The file records the command, the commit it was made at
# (with "-dirty" when the tree had changes), the wall time and the cores.
#
# --add K --seed S runs K more replicates with seeds S .. S+K-1 and appends them to the stored
# file (about 15 minutes each on two cores), which then lists every replicate's seed. Choose S
# past the seeds the knob runs judged against the file took (the lowest seeds from 1 that no
# replicate has; verify's default takes two), so that no replicate shares a knob run's filling.
#
# --from FILE takes the added runs from a reference.json that `scaleup bench fidelity ...
# --replicates K --seed S --knobs none --out DIR` wrote, instead of running them here.
#
#   bench/fidelity_reference.sh [--build DIR] [--out FILE] [--add K --seed S [--from FILE]]
set -euo pipefail
cd "$(dirname "$0")/.."

build=build
out=data/experiments/fidelity_reference_d30_runs.json
add=0
seed=1
from=
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --add) add=$2; shift 2 ;;
    --seed) seed=$2; shift 2 ;;
    --from) from=$2; shift 2 ;;
    *) echo "bench/fidelity_reference.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
scaleup=$build/tools/scaleup
[ -x "$scaleup" ] || { echo "bench/fidelity_reference.sh: no $scaleup (build first)" >&2; exit 2; }
case "$add" in ''|*[!0-9]*) echo "bench/fidelity_reference.sh: --add = '$add': give a whole number" >&2; exit 2 ;; esac
if [ "$add" = 1 ]; then
  echo "bench/fidelity_reference.sh: --add = 1: a bench runs at least 2 replicates" >&2; exit 2
fi
if [ "$add" -gt 0 ] && [ ! -f "$out" ]; then
  echo "bench/fidelity_reference.sh: --add: no $out to add to" >&2; exit 2
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

commit=$(git rev-parse HEAD 2>/dev/null || echo unknown)
git diff --quiet HEAD 2>/dev/null || commit="$commit-dirty"
replicates=3
[ "$add" -gt 0 ] && replicates=$add
if [ -n "$from" ]; then
  [ "$add" -gt 0 ] || { echo "bench/fidelity_reference.sh: --from needs --add" >&2; exit 2; }
  cp "$from" "$work/reference.json"
  commit=
else
  "$scaleup" bench fidelity data/experiments/fidelity_reference_d30_lab.json --replicates "$replicates" \
    --seed "$seed" --knobs none --out "$work"
fi
python3 - "$work/reference.json" "$out" "$commit" "$add" "$seed" <<'PY'
import json, os, sys
source, target, commit, add, seed = sys.argv[1:]
with open(source) as f:
    new = json.load(f)
count = len(new["runs"]["lab"])
new_seeds = new.get("replicate_seeds") or [new["identity"]["first_seed"] + k for k in range(count)]
if add != "0" and (count != int(add) or new_seeds[0] != int(seed)):
    sys.exit(f"{source}: holds {count} runs from seed {new_seeds[0]}, not --add {add} --seed {seed}; nothing written")
if commit:  # with --from, the commit is the one its bench recorded, or none
    new["made_by"]["commit"] = commit
new["made_by"]["regenerate"] = "bash bench/fidelity_reference.sh"
if add == "0":
    j = new
else:
    with open(target) as f:
        j = json.load(f)
    # Only the first seed may differ: the runs must be of one scene, fidelity and model.
    for key, value in j["identity"].items():
        if key != "first_seed" and new["identity"][key] != value:
            sys.exit(f"{target}: identity.{key} differs from the added runs'; nothing written")
    first = j["identity"]["first_seed"]
    seeds = j.get("replicate_seeds") or [first + k for k in range(len(j["runs"]["lab"]))]
    if set(seeds) & set(new_seeds):
        sys.exit(f"{target}: seeds {sorted(set(seeds) & set(new_seeds))} are stored already; nothing written")
    j["replicate_seeds"] = seeds + new_seeds
    for scale in ("lab", "plant"):
        j["runs"][scale] += new["runs"][scale]
    j["made_by"].setdefault("added", []).append(
        {k: new["made_by"].get(k) for k in ("command", "commit", "finished_utc", "bench_wall_time_s", "cores")}
        | {"seeds": new_seeds, "regenerate": f"bash bench/fidelity_reference.sh --add {add} --seed {seed}"})
tmp = target + ".tmp"
with open(tmp, "w") as f:
    json.dump(j, f, indent=1)
    f.write("\n")
os.replace(tmp, target)
print(f"wrote {target}: replicates with seeds {j.get('replicate_seeds', 'from ' + str(j['identity']['first_seed']))} "
      f"({new['made_by']['bench_wall_time_s'] / 60:.1f} min, commit {new['made_by'].get('commit')})")
PY
