"""The paper's regimes of Fig. 13 (Sec. 5.2), read from data/experiments/reported_values.json, so
that bench/regimes.sh's table and bench/paper.sh's row hold scaleup to the same figures."""
import json
import os

_observed = json.load(open(os.path.join(os.path.dirname(__file__), "..", "data", "experiments",
                                        "reported_values.json")))["speed_sweep"]["observed"]


def paper_regime(rpm):
    """The regime the paper reports at `rpm` ("1", "10-25", "50": the first word), or None."""
    for speeds, regime in _observed.items():
        lo, _, hi = speeds.partition("-")
        if float(lo) <= float(rpm) <= float(hi or lo):
            return regime.split(",")[0]
    return None
