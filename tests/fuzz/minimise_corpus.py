#!/usr/bin/env python3
"""Adds to tests/fuzz/corpus/TARGET the few inputs of a fuzzing run that reach the most code the
corpus does not, up to a total of MAX files (default 40).

libFuzzer's -merge=1 keeps every input that adds any coverage: after a few minutes that is
hundreds of files, most adding one or two edges of the JSON parser's error paths. This picks
greedily by edges instead, from the per-file coverage that a merge writes to its control file.
Every file already in the corpus (data/experiments seeds, hand-made seeds, crash reproducers)
is kept.

    python3 tests/fuzz/minimise_corpus.py TARGET RUN_DIR [MAX]    (from the repository root,
    after tools/fuzz.sh has built build-fuzz/; RUN_DIR is a fuzzing run's corpus folder)
"""
import hashlib
import pathlib
import shutil
import subprocess
import sys
import tempfile


def coverage(fuzzer, corpus, run_dir):
    """{path: set of covered edges} for every file of both folders (libFuzzer's COV lines)."""
    with tempfile.TemporaryDirectory() as tmp:
        control = pathlib.Path(tmp) / "control"
        out = pathlib.Path(tmp) / "out"
        out.mkdir()
        subprocess.run([fuzzer, "-merge=1", "-use_counters=0", f"-merge_control_file={control}",
                        str(out), str(corpus), str(run_dir)],
                       check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        lines = control.read_text().splitlines()
    count = int(lines[0])
    files = lines[2:2 + count]
    edges = {f: set() for f in files}
    for line in lines[2 + count:]:
        if line.startswith("COV "):
            _, index, *pcs = line.split()
            edges[files[int(index)]] = set(map(int, pcs))
    return edges


def main():
    target, run_dir = sys.argv[1], pathlib.Path(sys.argv[2])
    most = int(sys.argv[3]) if len(sys.argv) > 3 else 40
    corpus = pathlib.Path("tests/fuzz/corpus") / target
    edges = coverage(f"build-fuzz/tests/fuzz/fuzz_{target}", corpus, run_dir)
    kept = [f for f in edges if pathlib.Path(f).parent == corpus]
    covered = set().union(*(edges[f] for f in kept))
    everything = set().union(*edges.values())
    candidates = [f for f in edges if f not in kept]
    added = 0
    while len(kept) + added < most:
        best = max(candidates, key=lambda f: (len(edges[f] - covered), -pathlib.Path(f).stat().st_size),
                   default=None)
        if best is None or not edges[best] - covered:
            break
        covered |= edges[best]
        candidates.remove(best)
        data = pathlib.Path(best).read_bytes()
        shutil.copyfile(best, corpus / hashlib.sha1(data).hexdigest())
        added += 1
    print(f"{target}: {len(kept)} kept + {added} added; {len(covered)} of the {len(everything)} "
          f"edges the run reached")


if __name__ == "__main__":
    main()
