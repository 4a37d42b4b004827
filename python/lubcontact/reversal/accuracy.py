"""What bench/run accuracy measured for the settings of a run, for its report
(bench/results/accuracy.csv, shipped as the package's data/accuracy.csv)."""

import csv
import os

from .protocol import stokes_number
from .runner import DATA_DIR

ACCURACY_CSV = os.path.join(DATA_DIR, "accuracy.csv")
BASE_SET = dict(kn=2e4, hmax=0.05)    # k_n and h_max of potentials/ness_sun.lubcontact `base`


def benchmark_accuracy(settings, rates, path=ACCURACY_CSV):
    """What bench/run accuracy measured for this run's dt, St, k_n and h_max, as
    (knob, value, reference, steady error, transient error) rows; knob values
    the benchmark did not run are left out."""
    if not os.path.exists(path):
        return []
    with open(path) as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    st_knob = "ramp" if settings.get("ramp") else "St"
    wanted = [("dt", settings["dt"])] + [(st_knob, stokes_number(r)) for r in sorted(rates)] + \
        [(k, v) for k, v in BASE_SET.items()]
    out = []
    for knob, value in wanted:
        sweep = [r for r in rows if r["sweep"] == knob]
        # the ramped runs are measured against the St sweep's converged run
        ref = [r for r in rows if r["sweep"] == ("St" if knob == "ramp" else knob)
               and r["is_reference"] == "1"]
        hit = [r for r in sweep if r["failed"] == "0" and r["value"] not in ("full", "squeeze")
               and abs(float(r["value"]) - value) <= 1e-9 * max(1.0, abs(value))]
        if hit and ref:
            out.append((knob, value, float(ref[0]["value"]), float(hit[0]["steady_error"]),
                        float(hit[0]["transient_error"])))
    return out


def benchmark_accuracy_text(settings, rates):
    rows = benchmark_accuracy(settings, rates)
    if not rows:
        return ""
    return ("Chosen from `bench/run accuracy` (docs/performance.md; N 200, errors relative to "
            "each knob's most resolved run, steady = eta_r, contact share, Z_c; transient = "
            "sigma^l at strain 1e-4 and its plateau to 1e-2, depth and strain of the "
            "total-stress minimum after reversal): " + "; ".join(
                f"{knob_text(knob, value)}: steady {steady:.1%}, transient {transient:.0%} "
                f"against {'St' if knob == 'ramp' else knob} {ref:g}"
                for knob, value, ref, steady, transient in rows) + ".")


def knob_text(knob, value):
    return f"St {value:g} with the rate ramp" if knob == "ramp" else f"{knob} {value:g}"
