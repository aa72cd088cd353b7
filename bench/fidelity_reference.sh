#!/usr/bin/env bash
# Regenerates the stored reference of `scaleup bench fidelity` (issue 17):
# data/experiments/fidelity_reference_d30_runs.json, the direct coupled run of the D/d 30 lab
# slice and its D/d 60 plant (data/experiments/fidelity_reference_d30_lab.json, 1238 and 9904
# spheres), three replicates each. About 40 minutes on two cores; a bench then reads it with
#
#   scaleup bench fidelity data/experiments/fidelity_reference_d30_lab.json \
#     --reference data/experiments/fidelity_reference_d30_runs.json --out DIR
#
# instead of rerunning the replicates. The file records the command, the commit it was made at
# (with "-dirty" when the tree had changes), the wall time and the cores.
#
#   bench/fidelity_reference.sh [--build DIR] [--out FILE]
set -euo pipefail
cd "$(dirname "$0")/.."

build=build
out=data/experiments/fidelity_reference_d30_runs.json
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    *) echo "bench/fidelity_reference.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
scaleup=$build/tools/scaleup
[ -x "$scaleup" ] || { echo "bench/fidelity_reference.sh: no $scaleup (build first)" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

commit=$(git rev-parse HEAD 2>/dev/null || echo unknown)
git diff --quiet HEAD 2>/dev/null || commit="$commit-dirty"
"$scaleup" bench fidelity data/experiments/fidelity_reference_d30_lab.json --replicates 3 \
  --knobs none --out "$work"
python3 - "$work/reference.json" "$out" "$commit" <<'PY'
import json, os, sys
source, target, commit = sys.argv[1:]
with open(source) as f:
    j = json.load(f)
j["made_by"]["commit"] = commit
j["made_by"]["regenerate"] = "bash bench/fidelity_reference.sh"
tmp = target + ".tmp"
with open(tmp, "w") as f:
    json.dump(j, f, indent=1)
    f.write("\n")
os.replace(tmp, target)
print(f"wrote {target} ({j['made_by']['bench_wall_time_s'] / 60:.1f} min, commit {commit})")
PY
