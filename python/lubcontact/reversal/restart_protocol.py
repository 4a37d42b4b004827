"""The restart protocol (issue 28 section 2): after one pre-shear, several ways of
stopping and reversing the flow, with the pair model's defaults and the legacy spin.

    PYTHONPATH=python /usr/bin/python3 -m lubcontact.reversal restart-protocol --out DIR \\
        [--N 2000] [--realisations 8] [--stokes 1e-2,...] [--models defaults,legacy] \\
        [--protocols profile,rate,rate_spin] [--jobs J] [--ranks-per-realisation M] [--no-run]

For each model, St and seed the pre-shear runs once (the trunk, in.reversal's
stop_after pre_shear, its checkpoint DIR/<model>_st<St>/trunk/ckpt.r<seed>), and
every protocol continues from it (a branch, branch_from) into
DIR/<model>_st<St>/<protocol>/gdot_<gdot>/, all through the driver's local pool
(engines.run_local: a branch starts once its trunk has ended).  What finished is
not run again and what was killed continues from its own checkpoint.  Then
DIR/restart_protocol.md (and .png): sigma^l over its steady value and over the
steady sigma, Z_hmin and the spin at strains 1e-5 to 0.1 after reversal, mean ±
SE over the realisations (docs/restart_protocol.md).
"""

import argparse
import os
import sys

import numpy as np

from .. import analysis
from . import cli, engines, measure, runner
from .protocol import SCALES, shear_rate
from .significance import FAMILY_RATE, holm, welch

# the pair model: its defaults, or the spin offset of LAMMPS's lubricate/poly under
# fix deform (docs/fidelity.md)
MODELS = {"defaults": [], "legacy": ["-var", "pair_options", "legacy_spin_offset yes"]}
# how the flow stops and reverses: in.reversal's flow_change and spin_reset
PROTOCOLS = {"profile": ("profile", "no"), "rate": ("rate", "no"), "rate_spin": ("rate", "yes")}
STRAINS = (1e-5, 1e-4, 1e-3, 1e-2, 0.1)     # after reversal, the table's nearest points
POST_STRAIN = 0.1                           # the reversed shear runs to the last of them
# the report's numbers: (key, heading); spin is in.reversal's column spin, the spheres'
# mean spin about z over the present flow's (-gdot/2 times its rate and direction)
COLUMNS = (("s_l_ratio", "sigma^l / steady sigma^l"), ("s_l_over_s", "sigma^l / steady sigma"),
           ("Zhmin", "Z_hmin"), ("spin", "spin"))
# deck variables the command sets itself (--override refuses them)
OWN_VARS = ("stop_after", "branch_from", "flow_change", "spin_reset", "pair_options", "set",
            "seed", "gdot", "out", "pdf_prefix") + engines.ENGINE_VARS


def st_name(st):
    return f"{st:g}"


def gdot_of(st):
    """The shear rate of St (protocol.shear_rate), to 12 significant digits."""
    return float(f"{shear_rate(st):.12g}")


def group_dir(out, model, st):
    return os.path.join(out, f"{model}_st{st_name(st)}")


def trunk_dir(out, model, st):
    return os.path.join(group_dir(out, model, st), "trunk")


def branch_dir(out, model, st, protocol):
    """The driver's usual folder of an ensemble: <protocol>/gdot_<gdot>/."""
    return os.path.join(group_dir(out, model, st), protocol, f"gdot_{gdot_of(st):g}")


def study_settings(N, realisations, overrides=()):
    """(settings, extra -var words): the paper scale at N, the reversed shear to strain
    POST_STRAIN, and --override's (scale settings, or more deck words for every run)."""
    settings = dict(SCALES["paper"], N=N, realisations=realisations, post_strain=POST_STRAIN)
    extra = cli.apply_overrides(settings, list(overrides))
    return settings, extra


def cases(out, models, stokes, protocols, settings, extra=()):
    """[(trunk case, [branch cases])] of every (model, St): the runner's case dicts."""
    groups = []
    for model in models:
        for st in stokes:
            rate = gdot_of(st)
            words = list(extra) + MODELS[model] + ["-var", "set", "base"]
            trunk = dict(key=f"{model}_st{st_name(st)}/trunk", settings=dict(settings), rate=rate,
                         dir=trunk_dir(out, model, st),
                         extra=words + ["-var", "stop_after", "pre_shear"])
            branches = [dict(key=f"{model}_st{st_name(st)}/{p}", settings=dict(settings),
                             rate=rate, dir=branch_dir(out, model, st, p),
                             extra=words + ["-var", "flow_change", PROTOCOLS[p][0],
                                            "-var", "spin_reset", PROTOCOLS[p][1]],
                             branch_from=trunk["dir"], model=model, st=st, protocol=p)
                        for p in protocols]
            groups.append((trunk, branches))
    return groups


def ordered_cases(groups):
    """Every case: each (model, St)'s trunk, then its branches."""
    return [case for trunk, branches in groups for case in [trunk] + branches]


def task_list(groups, realisations):
    """[(case, seed)] in the pool's order (runner.run_cases': case by case, seed by
    seed); the pool starts the first that can, a branch once its trunk has ended."""
    return [(case, seed) for case in ordered_cases(groups)
            for seed in range(1, realisations + 1)]


def run(groups, realisations, engine, out):
    """Run what has not finished (runner.run_cases with resume: a killed trunk or branch
    continues from its own checkpoint; words.r<seed>.json written beside each; a run of
    the same words finished elsewhere in out is copied)."""
    runner.run_cases(ordered_cases(groups), realisations, engine.jobs, resume=True,
                     share_from=(out, 0.0), engine=engine)


def unfinished(groups, realisations):
    """The tables or logs of the branches that did not finish (runner.finished())."""
    bad = []
    for _, branches in groups:
        for case in branches:
            for seed in range(1, realisations + 1):
                table = os.path.join(case["dir"], f"r{seed}.dat")
                log = os.path.join(case["dir"], f"log.r{seed}")
                if not os.path.exists(table):
                    bad.append(table + " (missing)")
                elif not runner.finished(case["dir"], seed):
                    bad.append(log + (" (no 'reversal: done')" if os.path.exists(log)
                                      else " (missing)"))
    return bad


def steady_table(case, seed):
    """The table whose pre-shear gives the branch's steady values: the branch's own (it
    starts with the trunk's rows), or the trunk's when it has no pre-shear rows."""
    table = analysis.read_table(os.path.join(case["dir"], f"r{seed}.dat"))
    if np.any(table["phase"] == analysis.PHASE_PRESHEAR):
        return table, table
    return table, analysis.read_table(os.path.join(case["branch_from"], f"r{seed}.dat"))


def realisation_values(table, pre):
    """{key: [value at each of STRAINS]} and {key: steady value} of one branch: steady
    values as the Fig. 1 report takes them (analysis.steady_mean, the pre-shear's second
    half), values at the nearest points in log strain (analysis.value_at)."""
    s_l_bar = analysis.steady_mean(pre, "s_l")
    s_bar = analysis.steady_mean(pre, "s")
    rev = analysis.reversed_phase(table)
    at = lambda column: np.array([analysis.value_at(rev["strain"], rev[column], g)  # noqa: E731
                                  for g in STRAINS])
    values = dict(s_l_ratio=at("s_l") / s_l_bar, s_l_over_s=at("s_l") / s_bar,
                  Zhmin=at("Zhmin"), spin=at("spin"), strain=at("strain"))
    steady = dict(s_l_ratio=1.0, s_l_over_s=s_l_bar / s_bar,
                  Zhmin=analysis.steady_mean(pre, "Zhmin"), spin=analysis.steady_mean(pre, "spin"))
    return values, steady


def per_seed(case, realisations):
    """[realisation_values()] of a branch's seeds 1 to realisations."""
    return [realisation_values(*steady_table(case, seed)) for seed in range(1, realisations + 1)]


def estimates(per):
    """{key: [measure.Estimate at each strain]}, {key: Estimate of the steady value}, and
    the table's strains nearest to STRAINS (realisation 1's) of a branch's per_seed()."""
    at = {key: [measure.estimate([v[key][k] for v, _ in per]) for k in range(len(STRAINS))]
          for key, _ in COLUMNS}
    steady = {key: measure.estimate([s[key] for _, s in per]) for key, _ in COLUMNS}
    return at, steady, per[0][0]["strain"]


def text(est, bold=False):
    if est is None or not np.isfinite(est.mean):
        return "-"
    return f"**{est.mean:.3g} ± {est.se:.2g}**" if bold else f"{est.mean:.3g} ± {est.se:.2g}"


def paired_differences(groups, per):
    """{(group index, protocol, strain index, key): Estimate of the per-seed difference
    from the group's first protocol}, from per ({case key: per_seed()}): the protocols
    of a seed share its pre-shear, so their difference is paired, seed by seed."""
    diffs = {}
    for g, (_, branches) in enumerate(groups):
        first = [values for values, _ in per[branches[0]["key"]]]
        for case in branches[1:]:
            values = [v for v, _ in per[case["key"]]]
            for k in range(len(STRAINS)):
                for key, _ in COLUMNS:
                    diffs[(g, case["protocol"], k, key)] = measure.estimate(
                        [v[key][k] - r[key][k] for v, r in zip(values, first)])
    return diffs


def flagged_differences(diffs):
    """The differences Holm's procedure (over all of them) holds as more than chance:
    each a paired t-test against zero (significance.welch against a zero estimate)."""
    tested = {c: welch(d, measure.Estimate(0.0, 0.0, d.n)) for c, d in diffs.items()}
    tested = {c: p for c, p in tested.items() if p is not None}
    cells = list(tested)
    return {c for c, r in zip(cells, holm([tested[c] for c in cells])) if r}, len(cells)


def difference_lines(groups, g, diffs, bold):
    """Group g's table of paired differences from its first protocol."""
    branches = groups[g][1]
    lines = [f"Paired differences from {branches[0]['protocol']} (mean ± SE over the seeds "
             "of the per-seed difference; **bold**: flagged by Holm's procedure over every "
             "difference of this report):", "",
             "| protocol | strain after reversal | " + " | ".join(h for _, h in COLUMNS) + " |",
             "|---|---|" + "---|" * len(COLUMNS)]
    for case in branches[1:]:
        for k, strain in enumerate(STRAINS):
            cells = [text(diffs[(g, case["protocol"], k, c)], (g, case["protocol"], k, c) in bold)
                     for c, _ in COLUMNS]
            lines.append(f"| {case['protocol']} | {strain:g} | " + " | ".join(cells) + " |")
    return lines + [""]


def table_lines(groups, realisations):
    """The markdown tables, one per (model, St): every protocol's steady row and its rows
    at STRAINS, then (with 2 or more realisations) the paired differences from the first
    protocol."""
    per = {case["key"]: per_seed(case, realisations)
           for _, branches in groups for case in branches}
    diffs = paired_differences(groups, per) if realisations > 1 else {}
    bold, tests = flagged_differences(diffs)
    lines = [f"The family of paired differences: {tests} tested, {len(bold)} flagged at a "
             f"family-wise error rate of {FAMILY_RATE:.0%}.", ""] if diffs else []
    for index, (_, branches) in enumerate(groups):
        first = branches[0]
        lines += [f"## {first['model']}, St {st_name(first['st'])} (gdot {first['rate']:g})", "",
                  "| protocol | strain after reversal | n | "
                  + " | ".join(h for _, h in COLUMNS) + " |", "|---|---|---|" + "---|" * len(COLUMNS)]
        for case in branches:
            at, steady, strains = estimates(per[case["key"]])
            lines.append(f"| {case['protocol']} | steady | {realisations} | "
                         + " | ".join(text(steady[k]) for k, _ in COLUMNS) + " |")
            for k, g in enumerate(STRAINS):
                lines.append(f"| {case['protocol']} | {g:g} (point at {strains[k]:.3g}) | "
                             f"{realisations} | " + " | ".join(text(at[c][k]) for c, _ in COLUMNS)
                             + " |")
        lines.append("")
        if diffs and len(branches) > 1:
            lines += difference_lines(groups, index, diffs, bold)
    return lines


def report(groups, realisations, out, settings_text, figure=True):
    """DIR/restart_protocol.md (and .png unless figure is false); returns the md's path."""
    lines = ["# The restart protocol", "", settings_text, "",
             "The protocols: profile, the affine profile removed at cessation and imposed at "
             "reversal, the spins kept (flow_change profile, spin_reset no); rate, only fix "
             "deform's rate changed, the velocities kept (flow_change rate); rate_spin, as "
             "rate with the spins set to the new flow's (spin_reset yes). Mean ± standard "
             "error over the n realisations, at the table's point nearest in log strain to "
             "each strain after reversal; steady: the means over the second half of the "
             "pre-shear's points (those of the Fig. 1 report). spin: in.reversal's column "
             "spin, the spheres' mean spin about z over the present flow's. Written by "
             "`python3 -m lubcontact.reversal restart-protocol`.", ""]
    lines += table_lines(groups, realisations)
    if figure:
        from .restart_protocol_figure import draw
        draw(groups, realisations, os.path.join(out, "restart_protocol.png"))
        lines += ["![restart protocol](restart_protocol.png)", ""]
    path = os.path.join(out, "restart_protocol.md")
    with open(path, "w") as f:
        f.write("\n".join(lines))
    return path


def parse_list(text, option, parser, allowed=None, number=False):
    """A comma list of --option: names of allowed, or positive numbers; parser.error
    naming the option otherwise."""
    items = [w.strip() for w in text.split(",")]
    for w in items:
        if allowed is not None and w not in allowed:
            parser.error(f"{option} {text}: {w!r} is not one of {', '.join(allowed)}")
        if number:
            try:
                ok = float(w) > 0 and np.isfinite(float(w))
            except ValueError:
                ok = False
            if not ok:
                parser.error(f"{option} {text}: {w!r} is not a positive number (a Stokes "
                             "number such as 1e-2)")
    if len(set(items)) != len(items):
        parser.error(f"{option} {text}: an item given twice")
    return [float(w) for w in items] if number else items


def main(argv=None, prog=None):
    parser = argparse.ArgumentParser(prog=prog or "python3 -m lubcontact.reversal.restart_protocol",
                                     description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", required=True, metavar="DIR", help="output folder")
    parser.add_argument("--N", type=int, default=2000, help="spheres (default 2000)")
    parser.add_argument("--realisations", type=int, default=8,
                        help="realisations (seeds 1 to R) per model and St (default 8)")
    parser.add_argument("--stokes", default="1e-2", metavar="LIST",
                        help="Stokes numbers, comma-separated (default 1e-2; gdot = St/10 in "
                             "the decks' units)")
    parser.add_argument("--models", default="defaults,legacy", metavar="LIST",
                        help="pair models: defaults, legacy (pair_options 'legacy_spin_offset "
                             "yes'); default both")
    parser.add_argument("--protocols", default=",".join(PROTOCOLS), metavar="LIST",
                        help="profile, rate, rate_spin (default all)")
    parser.add_argument("--jobs", type=int, default=None,
                        help="runs at once, trunks and branches (default: the cores over "
                             "--ranks-per-realisation)")
    parser.add_argument("--ranks-per-realisation", type=int, default=1, metavar="M",
                        help="MPI ranks of each run (default 1; mpirun -np M when M > 1)")
    parser.add_argument("--override", nargs=2, action="append", default=[],
                        metavar=("VAR", "VALUE"),
                        help="a setting of the paper scale (pre_strain, npoints, ...) or more "
                             "deck words, for every run (for short test runs)")
    parser.add_argument("--no-run", action="store_true",
                        help="run nothing: report the branches DIR holds (refused, naming "
                             "them, when some did not finish)")
    args = parser.parse_args(argv)
    stokes = parse_list(args.stokes, "--stokes", parser, number=True)
    models = parse_list(args.models, "--models", parser, allowed=MODELS)
    protocols = parse_list(args.protocols, "--protocols", parser, allowed=PROTOCOLS)
    if args.N < 2:
        parser.error(f"--N {args.N}: expected 2 or more spheres")
    if args.realisations < 1:
        parser.error(f"--realisations {args.realisations}: expected 1 or more")
    if args.ranks_per_realisation < 1:
        parser.error(f"--ranks-per-realisation {args.ranks_per_realisation}: expected 1 or more")
    if args.jobs is None:
        args.jobs = max(1, (os.cpu_count() or 1) // args.ranks_per_realisation)
    if args.jobs < 1:
        parser.error(f"--jobs {args.jobs}: expected 1 or more")
    for name, value in args.override:
        if name in OWN_VARS or name in ("rates", "realisations"):
            parser.error(f"--override {name} {value}: restart-protocol sets {name} itself")
    out = os.path.abspath(args.out)
    settings, extra = study_settings(args.N, args.realisations, args.override)
    groups = cases(out, models, stokes, protocols, settings, extra)
    if not args.no_run:
        engine = engines.Engine(jobs=args.jobs, ranks=args.ranks_per_realisation)
        print(f"restart-protocol: {len(groups)} trunks x {args.realisations} seeds, "
              f"{len(protocols)} branches each, {engines.describe(engine)}, output in {out}",
              flush=True)
        run(groups, args.realisations, engine, out)
    bad = unfinished(groups, args.realisations)
    if bad:
        raise SystemExit("restart-protocol: these realisations did not finish: " + ", ".join(bad)
                         + ("; run them without --no-run" if args.no_run else ""))
    changed = "".join(f", {k} {v}" for k, v in args.override)
    settings_text = (f"N {args.N}, {args.realisations} realisation"
                     f"{'s' if args.realisations > 1 else ''} (seeds 1 to "
                     f"{args.realisations}) per model and St; the paper scale's pre-shear "
                     "(strain 6, its first 4 at 5 gdot) and rest (2/gdot, ended once still), "
                     f"the reversed shear to strain {POST_STRAIN:g} with "
                     f"{settings['per_decade']} points per decade; `set base`{changed}.")
    path = report(groups, args.realisations, out, settings_text)
    print(f"restart-protocol: wrote {path}")
    print(open(path).read())
    return 0


if __name__ == "__main__":
    sys.exit(main())
