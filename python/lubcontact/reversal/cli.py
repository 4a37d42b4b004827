"""Shear-reversal ensemble driver: run realisations, average, draw, report.

    /usr/bin/python3 -m lubcontact.reversal [--scale quick|paper] [--figure 1|2a|2b|2c|3|all]
                                            [--realisations R] [--jobs J] [--out DIR]
                                            [--override VAR VALUE] [--no-run | --resume] [--cost]
                                            [--engine local|partition|slurm] [--print-command]
                                            [--ranks-per-realisation M] [--checkpoint-every STEPS]
                                            [--no-checkpoints]
    /usr/bin/python3 -m lubcontact.reversal fidelity|convergence|compare|drag-check|phi-scan|
                                            restart-protocol ...

Each realisation is in.reversal (examples/reversal/, shipped with the package)
run by lmp_lubcontact with its own seed (its own packing), on M MPI ranks
(--ranks-per-realisation, default 1). --engine local (the default) runs J of
them at once; partition runs K = J at a time in one mpirun of LAMMPS's
-partition mode; slurm writes DIR/<case>/job.sh, a job array, and runs
nothing (engines.py; docs/tutorial_reversal.md section 10). lmp_lubcontact is the build's (LUBCONTACT_BUILD_DIR,
see lubcontact.launcher_path()). DIR: --out, default results/reversal in the
folder the driver is started from.

--figure 1 (the default): the base case at two shear rates (rate
independence). Results: DIR/gdot_<rate>/r<seed>.dat (raw), DIR/mean_gdot_<rate>.csv,
DIR/fig1a_stress.png, fig1b_lubrication.png, fig1c_microstructure.png (Fig. 1),
DIR/figA1_Z_Ac.png and figA2a_pdf_h.png (appendix), DIR/snapshot_{steady,rest,
reversed}.png (dump image of realisation 1) and DIR/report.md.

--figure 2a|2b|2c (also --sweep hmin|mu|repulsion) and --figure 3: the sweeps
of the paper's Figs. 2 and 3 at the scale's fastest rate, one ensemble per
parameter set of potentials/ness_sun.lubcontact (table SWEEPS). Results:
DIR/fig<F>/<case>/r<seed>.dat, DIR/fig<F>/mean_<case>.csv, DIR/fig<F>_<name>.png
(Fig. 3 also DIR/figA2b_pdf_h.png) and DIR/report_fig<F>.md. A realisation
whose deck words (runner.identity) are those of one that finished elsewhere in
DIR during this invocation (with --resume: ever) is copied from there, not run:
base in 2a, 2b, 2c and Fig. 1, rep_1e-6 in 2c and Fig. 3.

--no-run: no simulations; average, draw and report what an earlier run left
in DIR (for example after changing the figures, or to add the cost estimate);
it stops, naming them, when a realisation there did not finish (its log lacks
the deck's end line, or its table is missing).
--resume: run only the realisations that have not finished in DIR, then report;
every realisation keeps a checkpoint (DIR/<case>/ckpt.r<seed>, in.reversal's
checkpoint_every or --checkpoint-every STEPS; --no-checkpoints: none), and one
that has one continues from it instead of from strain 0.

--cost: times in.cost (examples/reversal/) at the scale's N and fastest rate
on one core and prints the core-hour estimate of the scale's Fig. 1 protocol;
with --scale paper it keeps it in --cost-file (default: cost_paper.json in
DIR's parent folder), and every later Fig. 1 report that finds it there quotes it.

The studies built on the driver's output are its subcommands (SUBCOMMANDS),
each also a module of its own: fidelity, convergence, compare, drag-check,
phi-scan and restart-protocol (python3 -m lubcontact.reversal fidelity ... is
python3 -m lubcontact.reversal.fidelity ..., phi-scan is
lubcontact.reversal.phi_scan, restart-protocol lubcontact.reversal.restart_protocol).
"""

import argparse
import importlib
import json
import os
import sys
import time

from . import engines, figures, report, runner
from .cost import cost_text, measure_cost
from .protocol import SCALES, SWEEP_ALIASES, SWEEPS, stokes_number, sweep_cases


def run_ensembles(cases, settings, jobs, outdir, reuse, resume, share_from=None, engine=None):
    """Run (or with reuse read) and average every case; returns (means, {key: the
    realisations' tables}, wall seconds of the runs or None when nothing ran here).

    share_from: (DIR, since): copy the realisations that finished elsewhere in DIR
    with the same deck words since then (with resume: whenever) instead of running
    them (runner.run_cases); engine: how they run (engines.Engine, default local)."""
    t0 = time.time()
    if share_from and resume:
        share_from = (share_from[0], 0.0)
    tables = runner.run_cases(cases, settings["realisations"], jobs, reuse, resume, share_from,
                              engine)
    walls = None if reuse else time.time() - t0
    return runner.average_cases(cases, tables, outdir), tables, walls


def cost_file(out, path=None):
    """The paper-scale cost estimate's file: path, or cost_paper.json in out's parent."""
    return path or os.path.join(os.path.dirname(out), "cost_paper.json")


def figure1_cases(settings, out, extra):
    """The cases of Fig. 1: set base (unless extra names another) at every rate; the
    fastest's realisation 1 renders the snapshots."""
    rates = sorted(settings["rates"])
    # set named as a sweep names it, so that the sweeps' base case is the same run
    extra = list(extra) + ["-var", "set", "base"]
    return [dict(key=f"gdot_{r:g}", settings=settings, rate=r, extra=extra,
                 dir=os.path.join(out, f"gdot_{r:g}"),
                 image_prefix=os.path.join(out, "snapshot") if r == rates[-1] else None)
            for r in rates]


def run_figure1(settings, scale, out, jobs, extra, reuse=False, resume=False, cost_path=None,
                since=None, engine=None):
    """Fig. 1 and the appendix: the base case at every rate of the scale; returns report path.

    cost_path: the --cost estimate the report quotes (default: cost_file(out)); since:
    realisations that finished in out since then with the same deck words are copied,
    not run (default: now)."""
    rates = sorted(settings["rates"])
    fastest = rates[-1]
    cases = figure1_cases(settings, out, extra)
    means, tables, walls = run_ensembles(cases, settings, jobs, out, reuse, resume,
                                         (out, time.time() if since is None else since), engine)
    seeds = range(1, settings["realisations"] + 1)
    sources = {c["key"]: dict(table=means[c["key"]], settings=settings, runs=tables[c["key"]],
                              label=f"St {stokes_number(c['rate']):g}") for c in cases}
    sources["base"] = dict(sources[f"gdot_{fastest:g}"],
                           pdf=figures.case_pdfs(os.path.join(out, f"gdot_{fastest:g}"), seeds))
    paths = figures.draw(figures.FIG1_PANELS, sources, [c["key"] for c in cases], out)
    cost, path = None, cost_file(out, cost_path)
    if os.path.exists(path):
        with open(path) as f:
            cost = json.load(f)
    by_rate = {r: means[f"gdot_{r:g}"] for r in rates}
    st_table = None
    if len(rates) > 1 and deck_var(extra, "model") in (None, "lubcontact"):
        # imported here: the package imports this module, and convergence runs as
        # python3 -m lubcontact.reversal.convergence too
        from . import convergence
        # each faster rate against the slowest, the nearest to the Stokes limit run
        pairs = [(f"St {stokes_number(c['rate']):g}", c["dir"]) for c in cases]    # slowest first
        st_table = convergence.write(os.path.join(out, "convergence"), pairs[1:],
                                     (pairs[0][0] + " (the lowest run)", pairs[0][1]))
    if deck_var(extra, "control") == "stress":
        from . import stress_figures
        stress_figures.rate_figure({f"St {stokes_number(r):g}": tables[f"gdot_{r:g}"] for r in rates},
                                   settings["npoints"], os.path.join(out, "stress_control_rate.png"))
    return report.figure1_report(by_rate, settings, scale, out, paths, walls,
                                 figures.snapshots(out), cost,
                                 {r: tables[f"gdot_{r:g}"] for r in rates},
                                 model=deck_var(extra, "model"), convergence=st_table)


def deck_var(extra, name, default=None):
    """The value of -var name in the deck's extra words, or default."""
    words = list(extra)
    for k in range(len(words) - 2, -1, -1):
        if words[k] == "-var" and words[k + 1] == name and k + 2 < len(words):
            return words[k + 2]
    return default


def sweep_run_cases(figure, settings, scale, out, extra):
    """The cases of a sweep at the scale's fastest rate, in out/fig<F>/<key>/."""
    fdir = os.path.join(out, f"fig{figure}")
    return [dict(key=key, set=set_name, label=label, changes=changes,
                 settings=dict(settings, **changes), rate=max(settings["rates"]),
                 extra=list(extra) + ["-var", "set", set_name], dir=os.path.join(fdir, key))
            for key, set_name, label, changes in sweep_cases(figure, scale)]


def run_sweep(figure, settings, scale, out, jobs, extra, reuse=False, resume=False, since=None,
              engine=None):
    """One panel of Fig. 2, or Fig. 3, at the scale's fastest rate; returns report path.

    since: as for run_figure1 (a case of another figure, or Fig. 1's base, that ran
    with the same deck words is copied, not run again)."""
    fdir = os.path.join(out, f"fig{figure}")
    cases = sweep_run_cases(figure, settings, scale, out, extra)
    os.makedirs(fdir, exist_ok=True)
    means, tables, walls = run_ensembles(cases, settings, jobs, fdir, reuse, resume,
                                         (out, time.time() if since is None else since), engine)
    seeds = range(1, settings["realisations"] + 1)
    sources = {c["key"]: dict(table=means[c["key"]], settings=c["settings"], label=c["label"],
                              runs=tables[c["key"]], pdf=figures.case_pdfs(c["dir"], seeds))
               for c in cases}
    keys = [c["key"] for c in cases]
    panels = figures.fig3_panels(keys) if figure == "3" else figures.sweep_panels(figure, keys)
    paths = figures.draw(panels, sources, keys, out)
    return report.sweep_report(figure, cases, means, settings, scale, out, paths, walls, tables)


def apply_overrides(settings, overrides):
    """Set the scale settings named in [(key, value)] (rates comma-separated);
    returns the others as -var arguments for the deck."""
    extra = []
    for key, value in overrides:
        if key == "rates":
            settings[key] = tuple(float(v) for v in value.split(","))
        elif key in settings and isinstance(settings[key], bool):
            if value not in ("yes", "no"):
                raise SystemExit(f"reversal: --override {key} takes yes or no, not {value}")
            settings[key] = value == "yes"
        elif key in settings:
            settings[key] = type(settings[key])(value)
        else:
            extra += ["-var", key, value]
    return extra


# name: (module whose main(argv, prog) it runs, what it is)
SUBCOMMANDS = {
    "fidelity": ("lubcontact.reversal.fidelity", "the fidelity study of docs/fidelity.md: the "
                 "driver's runs of every variant of the model, the protocol and the code, and "
                 "their table"),
    "convergence": ("lubcontact.reversal.convergence", "the Stokes-number convergence of "
                    "ensembles (the driver's gdot_<rate>/ folders) against the Stokes limit"),
    "compare": ("lubcontact.compare", "ensembles after reversal against a reference, point "
                "by point"),
    "drag-check": ("lubcontact.drag_check", "the paper's co-moving check: the protocol with "
                   "and without fix lubcontact/drag"),
    "phi-scan": ("lubcontact.reversal.phi_scan", "the steady state against the volume "
                 "fraction (docs/phi_scan.md): the driver's runs of each phi and the phi at "
                 "which ours reads the paper's contact share"),
    "restart-protocol": ("lubcontact.reversal.restart_protocol", "the restart protocol "
                         "(docs/restart_protocol.md): one pre-shear per realisation, every "
                         "way of stopping and reversing the flow continued from it"),
}


def main(argv=None):
    argv = sys.argv[1:] if argv is None else list(argv)
    prog = os.path.basename(sys.argv[0])    # the console script, or python3 -m
    prog = "python3 -m lubcontact.reversal" if prog == "__main__.py" else prog
    if argv and argv[0] in SUBCOMMANDS:
        module = importlib.import_module(SUBCOMMANDS[argv[0]][0])
        return module.main(argv[1:], prog=f"{prog} {argv[0]}")
    parser = argparse.ArgumentParser(
        prog=prog, description=__doc__.split("\n\n")[0],
        usage="%(prog)s [options]\n       %(prog)s SUBCOMMAND [its options]",
        epilog="Figures: 1 = Fig. 1(a)-(c) and the appendix (Z, A_c, PDF(h)) at two rates; "
               "2a/2b/2c = the h_min, mu_p and repulsion sweeps; 3 = large repulsion, full and "
               "very short rest (and its PDF(h)). Sweeps and Fig. 3 run at the scale's fastest rate.")
    # for the help only: a subcommand is dispatched above, before these options are read
    commands = parser.add_subparsers(
        title="subcommands", dest="subcommand", metavar="SUBCOMMAND",
        description=f"'{prog} SUBCOMMAND --help' gives its options; without one, the driver "
                    "runs with the options above")
    for name, (_, text) in SUBCOMMANDS.items():
        commands.add_parser(name, help=text, add_help=False)
    parser.add_argument("--scale", choices=sorted(SCALES), default="quick")
    parser.add_argument("--figure", choices=["1"] + sorted(SWEEPS) + ["all"], default=None,
                        help="what to run (default 1)")
    parser.add_argument("--sweep", choices=sorted(SWEEP_ALIASES), default=None,
                        help="the same as --figure 2a (hmin), 2b (mu), 2c (repulsion), 3 (stabilised)")
    parser.add_argument("--ramp", choices=("yes", "no"), default=None,
                        help="the rate after reversal follows the strain (default: the "
                             "scale's; ramp_strain, ramp_floor, ramp_stiffness and post_rate "
                             "go through --override)")
    parser.add_argument("--control", choices=("rate", "stress"), default="rate",
                        help="what the deck imposes: the shear rate (default) or the shear "
                             "stress (fix lubcontact/shear_stress; in.reversal -var control "
                             "stress, its target the pre-shear's steady stress unless "
                             "--override stress_target VALUE)")
    parser.add_argument("--realisations", type=int, default=None,
                        help="realisations per rate or case (default: the scale's)")
    parser.add_argument("--jobs", type=int, default=None,
                        help="realisations run at once (local) or per launch (partition); "
                             "default: the cores over --ranks-per-realisation")
    parser.add_argument("--out", default=os.path.join("results", "reversal"), metavar="DIR",
                        help="output folder (default: results/reversal here)")
    parser.add_argument("--override", nargs=2, action="append", default=[],
                        metavar=("VAR", "VALUE"),
                        help="a scale setting (N, phi, dt, pre_strain, ...; rates as a comma-separated "
                             "list) or an extra -var "
                             "for the deck, e.g. set hmin_1e-2 (sweeps set 'set' themselves)")
    parser.add_argument("--no-run", action="store_true",
                        help="run nothing: average, draw and report the output an earlier run "
                             "with the same settings left in DIR (refused, naming them, when "
                             "realisations there did not finish)")
    parser.add_argument("--resume", action="store_true",
                        help="run only the realisations whose log in DIR does not say they "
                             "finished (after a failure or an interruption), each from its "
                             "checkpoint DIR/<case>/ckpt.r<seed> where it has one (its earlier "
                             "log kept as log.r<seed>.<k>), then report all")
    parser.add_argument("--cost", action="store_true",
                        help="only time in.cost at the scale's N and fastest rate on one core, "
                             "print the core-hour estimate of the scale's protocol and, for the "
                             "paper scale, keep it in FILE of --cost-file for the report")
    parser.add_argument("--cost-file", default=None, metavar="FILE",
                        help="the paper-scale cost estimate that --cost writes and Fig. 1 "
                             "reports quote (default: cost_paper.json in DIR's parent folder)")
    engines.add_arguments(parser)
    args = parser.parse_args(argv)
    started = time.time()
    if args.subcommand:
        parser.error(f"the subcommand comes first: {prog} {args.subcommand} ...")
    engine = engines.from_args(args, parser)
    args.out = os.path.abspath(args.out)    # the runs start in the deck's folder
    settings = dict(SCALES[args.scale])
    if args.realisations:
        settings["realisations"] = args.realisations
    if args.ramp:
        settings["ramp"] = args.ramp == "yes"
    if args.control == "stress":
        if args.ramp == "yes":
            raise SystemExit("reversal: --control stress sets the rate itself; it takes no --ramp yes")
        settings["ramp"] = False
    extra = apply_overrides(settings, args.override)
    if args.control == "stress":
        extra = ["-var", "control", "stress"] + extra
    os.makedirs(args.out, exist_ok=True)
    if args.cost:
        cost = measure_cost(settings, args.out)
        print(cost_text(cost))
        if args.scale == "paper":
            path = cost_file(args.out, args.cost_file)
            os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
            with open(path, "w") as f:
                json.dump(cost, f, indent=1)
        return 0
    figure = args.figure or (SWEEP_ALIASES[args.sweep] if args.sweep else "1")
    figures_to_run = ["1"] + sorted(SWEEPS) if figure == "all" else [figure]
    for fig in figures_to_run:
        ncases = len(settings["rates"]) if fig == "1" else len(sweep_cases(fig, args.scale))
        print(f"reversal: scale {args.scale}, figure {fig}, {settings['realisations']} realisations "
              f"x {ncases} {'rates' if fig == '1' else 'cases'}, {engines.describe(engine)}, "
              f"output in {args.out}", flush=True)
        if engine.runs_nothing and not args.no_run:     # a job script, or the commands
            cases = (figure1_cases(settings, args.out, extra) if fig == "1" else
                     sweep_run_cases(fig, settings, args.scale, args.out, extra))
            runner.run_cases(cases, settings["realisations"], args.jobs, resume=args.resume,
                             share_from=(args.out, 0.0 if args.resume else started),
                             engine=engine)
            print("reversal: when they have finished, the same command with --no-run "
                  "averages, draws and reports them", flush=True)
            continue
        if fig == "1":
            path = run_figure1(settings, args.scale, args.out, args.jobs, extra, args.no_run,
                               args.resume, args.cost_file, since=started, engine=engine)
        else:
            path = run_sweep(fig, settings, args.scale, args.out, args.jobs, extra, args.no_run,
                             args.resume, since=started, engine=engine)
        print(f"reversal: report {path}")
        print(open(path).read())
    return 0


