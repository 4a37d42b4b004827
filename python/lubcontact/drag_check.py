"""The paper's check of its co-moving assumption: the shear-reversal protocol
with and without fix lubcontact/drag (examples/reversal/in.reversal, -var
drag_scale 0 and 1), at the same seeds, for one or more settings.

    PYTHONPATH=python /usr/bin/python3 -m lubcontact.drag_check --out DIR \\
        [--setting N,gdot,dt ...] [--realisations 4] [--jobs 2] [--no-run | --resume]

Each setting (default: the quick scale's N 400, gdot 0.003, dt 0.001) runs
its realisations into DIR/N<N>_gdot<gdot>_dt<dt>/drag<0|1>/. DIR/drag_check.md
gives, per setting, the mean and standard error over realisations of the
steady relative viscosity (pair shear stress / (eta_f gdot), second half of
the pre-shear) and beside it the same with the drag's own stress (column
s_d of in.reversal: -W_xy/V of the drag's virial, which the deck tallies
with fix_modify virial yes), the drag's stress over the pair stress, the
steady contact share, the sigma^l plateau after reversal
(mean of sigma^l / steady sigma^l over strains 3e-4 to 1e-2) and the minimum
of sigma / steady sigma after reversal (also with sigma^d added), with and
without the drag, and their
differences; DIR/drag_check.png overlays the transients after reversal
(lubcontact.compare's panels, mean ± standard error).
"""

import argparse
import os
import sys

import numpy as np

from . import analysis, reversal
from .reversal.measure import estimate, measurements
from .reversal.protocol import stokes_number
from . import compare as ensembles


def setting_key(N, rate, dt):
    return f"N{N}_gdot{rate:g}_dt{dt:g}"


def realisation_summary(table, rate):
    """The compared quantities of one realisation (measure.measurements()); those with
    the drag's stress are nan for tables without its column s_d (older runs)."""
    m = measurements(table, rate=rate)
    out = dict(eta_r=m["eta_r"], eta_r_with_drag=m.get("eta_r_with_drag", float("nan")),
               s_d_share=m.get("s_d_share", float("nan")), contact_share=m["contact_share"],
               plateau=m["s_l_plateau_ratio"], sigma_min=m["s_min_share"],
               sigma_min_strain=m["s_min_strain"], sigma_min_with_drag=float("nan"))
    if "s_d" in table:
        total = dict(table, s=table["s"] + table["s_d"])
        rev = analysis.reversed_phase(total)
        _, lowest = analysis.minimum(rev["strain"], rev["s"], lo=1e-3)
        out["sigma_min_with_drag"] = lowest / analysis.steady_mean(total, "s")
    return out


QUANTITIES = [("eta_r", "steady relative viscosity, pair stress: sigma/(eta_f gdot)"),
              ("eta_r_with_drag", "steady relative viscosity with the drag's stress: "
               "(sigma + sigma^d)/(eta_f gdot)"),
              ("s_d_share", "steady drag stress over pair stress sigma^d/sigma"),
              ("contact_share", "steady contact share sigma^c/sigma"),
              ("plateau", "sigma^l/steady, mean over strain 3e-4..1e-2 after reversal"),
              ("sigma_min", "minimum of sigma/steady after reversal"),
              ("sigma_min_strain", "strain of that minimum"),
              ("sigma_min_with_drag", "minimum of (sigma + sigma^d)/steady after reversal")]


def compare(without, with_drag):
    """{quantity: (mean0, se0, mean1, se1, difference, its se)} over realisations."""
    out = {}
    for q, _ in QUANTITIES:
        m0, e0, _, _ = estimate([s.get(q, float("nan")) for s in without])
        m1, e1, _, _ = estimate([s.get(q, float("nan")) for s in with_drag])
        out[q] = (m0, e0, m1, e1, m1 - m0, float(np.hypot(e0, e1)))
    return out


def report_lines(key, n, comparison):
    lines = [f"### {key} ({n} realisations each)", "",
             "| quantity | no drag | with drag | difference | relative |", "|---|---|---|---|---|"]
    for q, label in QUANTITIES:
        m0, e0, m1, e1, d, ed = comparison[q]
        relative = (f"{100 * d / m0:+.1f} ± {100 * ed / abs(m0):.1f} %" if m0 != 0
                    else "-")    # the drag's stress is 0 without the drag
        lines.append(f"| {label} | {m0:.4g} ± {e0:.2g} | {m1:.4g} ± {e1:.2g} | "
                     f"{d:+.3g} ± {ed:.2g} | {relative} |")
    return lines + [""]


def main(argv=None, prog=None):
    parser = argparse.ArgumentParser(prog=prog or "python3 -m lubcontact.drag_check",
                                     description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", required=True)
    parser.add_argument("--setting", action="append", default=None, metavar="N,GDOT,DT",
                        help="a setting to compare at (repeatable; default 400,0.003,0.001)")
    parser.add_argument("--realisations", type=int, default=4)
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--no-run", action="store_true",
                        help="run nothing: compare what an earlier run left in DIR")
    parser.add_argument("--resume", action="store_true",
                        help="run only the realisations that DIR does not hold finished")
    args = parser.parse_args(argv)
    out = os.path.abspath(args.out)
    settings_list = []
    for text in args.setting or ["400,0.003,0.001"]:
        N, rate, dt = text.split(",")
        settings_list.append((int(N), float(rate), float(dt)))
    cases = []
    for N, rate, dt in settings_list:
        # the quick scale with the pre-shear fix_lubcontact_drag.rst's runs had
        settings = dict(reversal.SCALES["quick"], N=N, dt=dt, rates=(rate,), pre_strain=1.5)
        for drag in (0, 1):
            cases.append(dict(key=(setting_key(N, rate, dt), drag), settings=settings, rate=rate,
                              extra=["-var", "drag_scale", str(drag)],
                              dir=os.path.join(out, setting_key(N, rate, dt), f"drag{drag}")))
    tables = reversal.run_cases(cases, args.realisations, args.jobs, reuse=args.no_run,
                                resume=args.resume)
    lines = ["# Drag check: in.reversal with and without fix lubcontact/drag", "",
             "Mean ± standard error over realisations (seeds 1..R, the same with and without "
             "drag); relative = difference / no-drag mean.", ""]
    curves = {}
    for N, rate, dt in settings_list:
        key = setting_key(N, rate, dt)
        summaries = {drag: [realisation_summary(t, rate) for t in tables[(key, drag)]]
                     for drag in (0, 1)}
        lines += report_lines(f"{key} (St {stokes_number(rate):g})", len(summaries[0]),
                              compare(summaries[0], summaries[1]))
        for drag in (0, 1):
            curves[f"{key}, drag {drag}"] = ensembles.ensemble(
                {seed: t for seed, t in enumerate(tables[(key, drag)], start=1)})
    ensembles.draw(curves, os.path.join(out, "drag_check.png"))
    path = os.path.join(out, "drag_check.md")
    with open(path, "w") as f:
        f.write("\n".join(lines))
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
