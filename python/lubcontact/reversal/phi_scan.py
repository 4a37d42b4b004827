"""The steady state against the volume fraction: the paper's steady statements
at every phi of a scan, and the phi at which ours reads the paper's contact share.

    PYTHONPATH=python /usr/bin/python3 -m lubcontact.reversal phi-scan \\
        [--phis 0.42,0.45,...] [--N 2000] [--realisations 4] [--jobs J] \\
        [--engine E] [--ranks-per-realisation M] [--out DIR] [--no-run]

Each phi is one run of the driver with --resume (paper scale, SETTINGS; its log
DIR/phi_<phi>.log) into DIR/phi_<phi>/; realisations that finished there are not
run again, and those whose words.r<seed>.json are another scan's are refused.
Then measure.measurements()'s steady values (the Fig. 1 report's) give each
QUANTITY's mean ± standard error per phi; the phi at which the contact share
crosses the paper's 0.6 and 0.3 (linear between bracketing phis), the offsets
phi_paper - phi_ours, and the other statements at the first crossing, in
DIR/phi_scan.md and DIR/phi_scan.png (docs/phi_scan.md).
"""

import argparse
import json
import os
import re
import subprocess
import sys
from typing import NamedTuple

import numpy as np

from .. import analysis
from . import cli, engines, measure, runner
from .criteria import CRITERIA, Paper, agrees
from .protocol import SCALES

PHIS = "0.42,0.45,0.47,0.48,0.50,0.52,0.54,0.56"
PHI_MAX = 0.64          # random close packing: no steady shear flow above it
RATE = 0.001            # St 1e-2
# the driver's settings of every phi after --scale paper (paper scale: pre-shear 6,
# its first 4 at 5 gdot, the rest ended once still; docs/performance.md section 7)
SETTINGS = [("rates", "0.001"), ("rest_strain", "0.01"), ("post_strain", "0.1"),
            ("per_decade", "2")]


class Quantity(NamedTuple):
    key: str            # of measure.measurements()
    heading: str
    paper: str          # the paper's statement as the table gives it
    value: object       # Paper, a lower bound (float), or None


# The paper's steady statements (Ness & Sun, section "Steady flow and cessation"),
# with the precision criteria.CRITERIA reads them to; Z_c is the paper's, the
# contacts above 1e-6 of the steady pressure (in.reversal's column Zc_P).
PAPER_CROSSINGS = ((0.54, 0.6), (0.47, 0.3))        # (phi, contact share) the paper quotes
QUANTITIES = [
    Quantity("contact_share", "sigma^c / sigma", "0.6 at phi 0.54, 0.3 at phi 0.47", None),
    Quantity("Zc_P_steady", "Z_c (above 1e-6 of P)", "about 1.5",
             CRITERIA["steady_Zc"].paper["Zc_steady"]),
    Quantity("open_close_ratio", "sigma^l opening / closing", "equal",
             CRITERIA["steady_open_close"].paper["open_close_ratio"]),
    # "A_12 about -0.01": one significant figure
    Quantity("A_xy_steady", "A_12", "about -0.01", Paper(-0.01, 0.005)),
    Quantity("eta_r", "eta / eta_f", "-", None),
    Quantity("Pc_share", "P^c / P", "P dominated by P^c (> 0.5)",
             CRITERIA["steady_P"].limits["contact_share"]),
]


def phi_value(text):
    """A volume fraction of --phis: a decimal number in (0, PHI_MAX); else ValueError."""
    if not re.fullmatch(r"\d*\.\d+|\d+", text.strip()):
        raise ValueError(f"{text!r} is not a decimal number such as 0.54")
    phi = float(text)
    if not 0 < phi < PHI_MAX:
        raise ValueError(f"{text} is outside (0, {PHI_MAX}), the fractions that flow")
    return phi


def phi_name(phi):
    """The folder's phi: two decimals (phi_0.50) unless it has more."""
    return f"{phi:.2f}" if round(phi, 2) == phi else f"{phi:g}"


def phi_dir(out, phi):
    return os.path.join(out, f"phi_{phi_name(phi)}")


def case_dir(out, phi):
    """The folder of phi's realisations (the driver's gdot_<rate>/ of its Fig. 1 run)."""
    return os.path.join(phi_dir(out, phi), f"gdot_{RATE:g}")


def driver_args(phi, out, N=2000, realisations=4, jobs=None, engine=()):
    """The driver's arguments of one phi: the same words for every run of the scan."""
    words = ["--scale", "paper", "--out", phi_dir(out, phi), "--realisations", str(realisations)]
    for key, value in [("N", str(N)), ("phi", phi_name(phi))] + SETTINGS:
        words += ["--override", key, value]
    return words + (["--jobs", str(jobs)] if jobs else []) + list(engine) + ["--resume"]


def scan_identity(phi, out, N, seed):
    """runner.identity() of realisation seed of phi, from the driver's own settings
    code (cli.apply_overrides, cli.figure1_cases), as driver_args() runs it."""
    settings = dict(SCALES["paper"])
    extra = cli.apply_overrides(settings, [("N", str(N)), ("phi", phi_name(phi))] + SETTINGS)
    return runner.case_identity(cli.figure1_cases(settings, phi_dir(out, phi), extra)[0], seed)


def other_scans(out, phis, N, realisations):
    """The words.r<seed>.json in the scan's folders whose words are not this scan's."""
    bad = []
    for phi in phis:
        for seed in range(1, realisations + 1):
            path = runner.words_file(case_dir(out, phi), seed)
            if os.path.exists(path):
                with open(path) as f:
                    if json.load(f) != scan_identity(phi, out, N, seed):
                        bad.append(path)
    return bad


def run(phi, out, **options):
    """Run (or resume) one phi with the driver, its output appended to DIR/phi_<phi>.log."""
    os.makedirs(out, exist_ok=True)
    log = os.path.join(out, f"phi_{phi_name(phi)}.log")
    with open(log, "a") as f:
        code = subprocess.run([sys.executable, "-m", "lubcontact.reversal"]
                              + driver_args(phi, out, **options), stdout=f,
                              stderr=subprocess.STDOUT, env=dict(os.environ)).returncode
    if code:
        raise SystemExit(f"phi-scan: phi {phi_name(phi)}: the driver failed (exit code {code}), "
                         f"see {log}")


def unfinished(out, phis, realisations):
    """The tables or logs of the realisations that did not finish (runner.finished())."""
    bad = []
    for phi in phis:
        folder = case_dir(out, phi)
        for seed in range(1, realisations + 1):
            table, log = (os.path.join(folder, n) for n in (f"r{seed}.dat", f"log.r{seed}"))
            if not os.path.exists(table):
                bad.append(table + " (missing)")
            elif os.path.exists(log) and not runner.finished(folder, seed):
                bad.append(log + " (no 'reversal: done')")
    return bad


def phi_estimates(out, phis, realisations):
    """{phi: {key: measure.Estimate}} of QUANTITIES over each phi's realisations."""
    result = {}
    for phi in phis:
        tables = [analysis.read_table(os.path.join(case_dir(out, phi), f"r{seed}.dat"))
                  for seed in range(1, realisations + 1)]
        est = measure.estimates(tables, rate=RATE)
        result[phi] = {q.key: est.get(q.key) for q in QUANTITIES}
    return result


class Crossing(NamedTuple):
    """Where a quantity crosses a level between two scanned phis: phi ± se, and
    u, the fraction of the way from lo to hi."""
    phi: float
    se: float
    lo: float
    hi: float
    u: float


def crossings(est, key, level):
    """Every Crossing of est[phi][key] through level between neighbouring phis (linear
    in phi; se from the two phis' standard errors), in the order of phi."""
    phis = sorted(est)
    found = []
    for a, b in zip(phis, phis[1:]):
        ea, eb = est[a][key], est[b][key]
        da, db = ea.mean - level, eb.mean - level
        if da * db > 0 or da == db or (db == 0 and b != phis[-1]):
            continue        # no crossing here (a phi on the level counts once)
        u = da / (da - db)
        slope = (eb.mean - ea.mean) / (b - a)
        se = np.hypot((1 - u) * ea.se, u * eb.se) / abs(slope)
        found.append(Crossing(a + u * (b - a), float(se), a, b, float(u)))
    return found


def outside_text(est, key, level):
    """Which side of the scan a level lies on that no pair of phis brackets."""
    means = [est[p][key].mean for p in sorted(est)]
    side = "above" if min(means) > level else "below" if max(means) < level else None
    return f"outside the scan ({side} {level:g} at every phi)" if side else "outside the scan"


def at_crossing(est, key, crossing):
    """The Estimate of est[.][key] interpolated to a Crossing; its se also carries
    the crossing's (slope times the crossing's se, added in quadrature)."""
    ea, eb = est[crossing.lo].get(key), est[crossing.hi].get(key)
    if ea is None or eb is None:
        return None
    u = crossing.u
    mean = (1 - u) * ea.mean + u * eb.mean
    slope = (eb.mean - ea.mean) / (crossing.hi - crossing.lo)
    se = float(np.sqrt(((1 - u) * ea.se) ** 2 + (u * eb.se) ** 2 + (slope * crossing.se) ** 2))
    return measure.Estimate(float(mean), se, min(ea.n, eb.n))


def holds(quantity, est):
    """Whether the paper's statement of a quantity holds for est (None: it states no value)."""
    if est is None or quantity.value is None:
        return None
    if isinstance(quantity.value, Paper):
        return agrees(quantity.value, est)
    return bool(est.mean > quantity.value)     # a lower bound, on the mean as criteria's


def text(est, fmt=".3g"):
    if est is None or not np.isfinite(est.mean):
        return "-"
    return f"{est.mean:{fmt}} ± {est.se:.2g}"


def crossing_text(c):
    return f"{c.phi:.4f} ± {c.se:.2g}"


class Calibration(NamedTuple):
    """The contact share's crossings of the paper's two values, and what they imply:
    crossings {paper phi: [Crossing]}, offsets {paper phi: (offset, se)} of the first
    crossing each, agree (both offsets within 2 combined SE) or None, and at {key:
    Estimate} the quantities at the first crossing of the paper's value at phi 0.54."""
    crossings: dict
    offsets: dict
    agree: object
    at: dict


def calibrate(est):
    found, offsets = {}, {}
    for phi_paper, level in PAPER_CROSSINGS:
        found[phi_paper] = crossings(est, "contact_share", level)
        if found[phi_paper]:
            c = found[phi_paper][0]
            offsets[phi_paper] = (phi_paper - c.phi, c.se)
    agree = None
    if len(offsets) == 2:
        (a, sa), (b, sb) = offsets.values()
        agree = bool(abs(a - b) <= 2 * np.hypot(sa, sb))
    first = found[PAPER_CROSSINGS[0][0]]
    at = {q.key: at_crossing(est, q.key, first[0]) for q in QUANTITIES} if first else {}
    return Calibration(found, offsets, agree, at)


def paper_text(q):
    if isinstance(q.value, Paper):
        return f"{q.paper} ({q.value.value:g} ± {q.value.precision:g})"
    return q.paper


def table_lines(est, cal):
    """The markdown of the scan: the table, the crossings, the statements at the first."""
    phis = sorted(est)
    n = {phi: min(e.n for e in est[phi].values() if e is not None) for phi in phis}
    lines = ["| phi | n | " + " | ".join(q.heading for q in QUANTITIES) + " |",
             "|---|---|" + "---|" * len(QUANTITIES),
             "| paper | | " + " | ".join(paper_text(q) for q in QUANTITIES) + " |"]
    for phi in phis:
        lines.append(f"| {phi_name(phi)} | {n[phi]} | "
                     + " | ".join(text(est[phi].get(q.key)) for q in QUANTITIES) + " |")
    lines += ["", "| the paper's contact share | at the paper's phi | ours at phi | "
                  "offset phi_paper - phi_ours |", "|---|---|---|---|"]
    for phi_paper, level in PAPER_CROSSINGS:
        found = cal.crossings[phi_paper]
        if found:
            offset, se = cal.offsets[phi_paper]
            ours = crossing_text(found[0]) + (
                f" (and {', '.join(crossing_text(c) for c in found[1:])})" if found[1:] else "")
            lines.append(f"| {level:g} | {phi_paper:g} | {ours} | {offset:+.4f} ± {se:.2g} |")
        else:
            lines.append(f"| {level:g} | {phi_paper:g} | "
                         f"{outside_text(est, 'contact_share', level)} | - |")
    lines.append("")
    if cal.agree is None:
        lines.append("The two offsets: not both within the scan.")
    else:
        lines.append("The two offsets " + ("agree within" if cal.agree else "differ by more than")
                     + " two combined standard errors.")
    lines.append("")
    if not cal.at:
        lines.append(f"Ours reads the paper's contact share of {PAPER_CROSSINGS[0][1]:g} at no "
                     "phi of the scan.")
        return lines
    c = cal.crossings[PAPER_CROSSINGS[0][0]][0]
    lines += [f"At phi {crossing_text(c)}, where ours reads the paper's contact share of "
              f"{PAPER_CROSSINGS[0][1]:g} (interpolated between phi {phi_name(c.lo)} and "
              f"{phi_name(c.hi)}):", "", "| quantity | ours | paper | holds? |",
              "|---|---|---|---|"]
    verdicts = {q.heading: holds(q, cal.at.get(q.key)) for q in QUANTITIES[1:]}
    for q in QUANTITIES[1:]:
        verdict = verdicts[q.heading]
        lines.append(f"| {q.heading} | {text(cal.at.get(q.key))} | {paper_text(q)} | "
                     + ("-" if verdict is None else "yes" if verdict else "no") + " |")
    failed = [q.heading for q in QUANTITIES[1:] if verdicts[q.heading] is False]
    missing = [q.heading for q in QUANTITIES[1:]
               if verdicts[q.heading] is None and q.value is not None]
    if failed or missing:
        return lines + ["", "There the paper's steady statements do not hold together: "
                        + "; ".join(f"{what} {', '.join(names)}" for what, names in
                                    (("not", failed), ("not measured:", missing)) if names) + "."]
    return lines + ["", "There the paper's steady statements hold together."]


def report(est, out, settings_text):
    """DIR/phi_scan.md and DIR/phi_scan.png; returns the markdown's path."""
    cal = calibrate(est)
    lines = ["# The steady state against the volume fraction", "", settings_text, "",
             "Mean ± standard error over the realisations (n) of the steady values (means "
             "over the second half of the pre-shear's points). A paper value lies within "
             "ours when within our mean ± (2 SE + its precision); a crossing is linear "
             "between the bracketing phis, ± from their standard errors. Written by "
             "`python3 -m lubcontact.reversal phi-scan`.", ""]
    lines += table_lines(est, cal) + ["", "![phi scan](phi_scan.png)", ""]
    path = os.path.join(out, "phi_scan.md")
    with open(path, "w") as f:
        f.write("\n".join(lines))
    from .phi_scan_figure import draw      # which imports this module
    draw(est, cal, os.path.join(out, "phi_scan.png"))
    return path


def parse_phis(text, parser):
    phis = []
    for word in text.split(","):
        try:
            phis.append(phi_value(word))
        except ValueError as e:
            parser.error(f"--phis: {e}")
    if len(set(phis)) != len(phis):
        parser.error(f"--phis {text}: a phi given twice")
    return sorted(phis)


def main(argv=None, prog=None):
    parser = argparse.ArgumentParser(prog=prog or "python3 -m lubcontact.reversal.phi_scan",
                                     description=__doc__.split("\n\n")[0])
    parser.add_argument("--phis", default=PHIS, metavar="LIST",
                        help=f"the volume fractions, comma-separated (default {PHIS})")
    parser.add_argument("--N", type=int, default=2000, help="spheres (default 2000)")
    parser.add_argument("--realisations", type=int, default=4,
                        help="realisations per phi (default 4)")
    parser.add_argument("--jobs", type=int, default=None,
                        help="realisations run at once (default: the driver's)")
    parser.add_argument("--engine", choices=engines.ENGINES, default=None,
                        help="the driver's --engine (default: its own, local)")
    parser.add_argument("--ranks-per-realisation", type=int, default=None, metavar="M",
                        help="the driver's --ranks-per-realisation")
    parser.add_argument("--out", default=os.path.join("results", "phi_scan"), metavar="DIR")
    parser.add_argument("--no-run", action="store_true",
                        help="run nothing: report the realisations DIR holds (refused, naming "
                             "them, when some did not finish)")
    args = parser.parse_args(argv)
    phis = parse_phis(args.phis, parser)
    if args.N < 2:
        parser.error(f"--N {args.N}: expected 2 or more spheres")
    if args.realisations < 1:
        parser.error(f"--realisations {args.realisations}: expected 1 or more")
    args.out = os.path.abspath(args.out)
    engine = (["--engine", args.engine] if args.engine else []) + (
        ["--ranks-per-realisation", str(args.ranks_per_realisation)]
        if args.ranks_per_realisation else [])
    other = other_scans(args.out, phis, args.N, args.realisations)
    if other:
        parser.error(f"--out {args.out} holds realisations of other settings (another --N?): "
                     + ", ".join(other))
    if not args.no_run:
        for phi in phis:
            print(f"phi-scan: phi {phi_name(phi)}", flush=True)
            run(phi, args.out, N=args.N, realisations=args.realisations, jobs=args.jobs,
                engine=engine)
    bad = unfinished(args.out, phis, args.realisations)
    if bad:
        raise SystemExit("phi-scan: these realisations did not finish: " + ", ".join(bad)
                         + ("; run them without --no-run" if args.no_run else ""))
    settings = (f"N {args.N}, St 1e-2 (gdot {RATE:g}), the paper scale's pre-shear (strain 6, "
                "its first 4 at 5 gdot), `set base`, "
                f"{args.realisations} realisations per phi.")
    path = report(phi_estimates(args.out, phis, args.realisations), args.out, settings)
    print(f"phi-scan: wrote {path}")
    print(open(path).read())
    return 0


if __name__ == "__main__":
    sys.exit(main())
