"""Shear-reversal ensemble driver: run realisations, average, draw, report.

    /usr/bin/python3 -m lubcontact.reversal [--scale quick|paper] [--figure 1|2a|2b|2c|3|all]
                                            [--realisations R] [--jobs J] [--out DIR]
                                            [--override VAR VALUE] [--no-run | --resume] [--cost]

Each realisation is examples/reversal/in.reversal run by lmp_lubcontact with
its own seed (its own packing); J of them run at once, one MPI rank each.

--figure 1 (the default): the base case at two shear rates (rate
independence). Results: DIR/gdot_<rate>/r<seed>.dat (raw), DIR/mean_gdot_<rate>.csv,
DIR/fig1a_stress.png, fig1b_lubrication.png, fig1c_microstructure.png (Fig. 1),
DIR/figA1_Z_Ac.png and figA2a_pdf_h.png (appendix), DIR/snapshot_{steady,rest,
reversed}.png (dump image of realisation 1) and DIR/report.md.

--figure 2a|2b|2c (also --sweep hmin|mu|repulsion) and --figure 3: the sweeps
of the paper's Figs. 2 and 3 at the scale's fastest rate, one ensemble per
parameter set of potentials/ness_sun.lubcontact (table SWEEPS). Results:
DIR/fig<F>/<case>/r<seed>.dat, DIR/fig<F>/mean_<case>.csv, DIR/fig<F>_<name>.png
(Fig. 3 also DIR/figA2b_pdf_h.png) and DIR/report_fig<F>.md.

--no-run: no simulations; average, draw and report what an earlier run left
in DIR (for example after changing the figures, or to add the cost estimate).
--resume: run only the realisations that have not finished in DIR, then report.

--cost: times examples/reversal/in.cost at the scale's N and fastest rate on
one core and prints the core-hour estimate of the scale's Fig. 1 protocol;
with --scale paper it keeps it in results/cost_paper.json, and every later
Fig. 1 report quotes it.
"""

import argparse
import concurrent.futures
import csv
import os
import re
import subprocess
import sys
import time

import numpy as np

from . import analysis

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DECK_DIR = os.path.join(REPO, "examples", "reversal")

# The rate after reversal (examples/reversal/in.reversal): ramp, the rate
# following the strain s since reversal as gdot clamp(s/ramp_strain,
# ramp_floor, 1); ramp_stiffness, k_n and k_t scaled with it; post_rate, the
# rate of the whole reversed phase over gdot.
RAMP_OFF = dict(ramp=False, ramp_strain=0.01, ramp_floor=0.001, ramp_stiffness=False,
                post_rate=1.0)
DECK_SWITCHES = ("ramp", "ramp_stiffness")    # yes/no in the deck

# Settings of the two scales. quick: Fig. 1 on a 2-core machine in minutes;
# paper: the paper's protocol (N 5000, St 1e-2, 20 realisations) for a cluster.
SCALES = {
    # quick: the settings bench/run accuracy found free (dt 1e-3, k_n 2e4, h_max 0.05, full
    # lubrication), the budget spent on a low St (0.03, 0.015), and after reversal the rate
    # ramp, which gives the Stokes-limit transient for 3 % more steps (performance.md)
    "quick": dict(N=400, phi=0.54, rates=(0.003, 0.0015), dt=0.001, pre_strain=1.5,
                  rest_strain=0.5, post_strain=1.0, realisations=2, npoints=30, per_decade=6,
                  **dict(RAMP_OFF, ramp=True)),
    "paper": dict(N=5000, phi=0.54, rates=(0.001, 0.0005), dt=0.001, pre_strain=6.0,
                  rest_strain=2.0, post_strain=4.0, realisations=20, npoints=60, per_decade=8,
                  **RAMP_OFF),
}

# The sweeps of Figs. 2 and 3: one ensemble per case (parameter set of
# potentials/ness_sun.lubcontact, label, changed settings), at the scale's
# fastest rate.  column: what the panel draws; norm: each case scaled by its
# own steady total stress ("own") or by the base case's ("base").
# Repulsion: the same sigma_r/sigma_c needs k_rep in proportion to the rate
# (see the parameter file), hence a list per scale.  Small h_min needs a smaller
# timestep (squeeze damping at h_min): pair lubcontact estimates the largest
# stable one as 3.8e-4 for h_min 1e-4 (dt 0.001 blew up at the start of the
# shear) and 1.1e-3 for 3e-4 (dt 0.001 ran, but to a steady stress a quarter of
# its neighbours'); both run at about half their estimate.
SWEEPS = {
    "2a": dict(name="hmin", title="asperity length scale h_min (in d)", column="s_l",
               norm="own", xlog=True,
               cases=[("hmin_1e-4", "1e-4", {"dt": 0.0002}), ("hmin_3e-4", "3e-4", {"dt": 0.0005}),
                      ("base", "1e-3", {}),
                      ("hmin_3e-3", "3e-3", {}), ("hmin_1e-2", "1e-2", {})]),
    "2b": dict(name="mu", title="friction coefficient mu_p", column="s", norm="base", xlog=False,
               cases=[("mu_0", "0", {}), ("mu_0.1", "0.1", {}), ("base", "0.2", {}),
                      ("mu_0.5", "0.5", {}), ("mu_1", "1", {})]),
    "2c": dict(name="repulsion", title="repulsion k_rep", column="s", norm="base", xlog=False,
               cases={"quick": [("base", "0", {}), ("rep_1e-8", "1e-8", {}),
                                ("rep_1e-7", "1e-7", {}), ("rep_1e-6", "1e-6", {})],
                      "paper": [("base", "0", {}), ("rep_1e-8", "1e-8", {}),
                                ("rep_1e-7", "1e-7", {}), ("rep_1e-6", "1e-6", {})]}),
    "3": dict(name="stabilised", title="large k_rep: full rest (a), rest 0.01 (b)", column="s",
              norm="own", xlog=False,
              cases={"quick": [("rep_1e-6", "full rest", {}),
                               ("rep_1e-6", "rest 0.01", {"rest_strain": 0.01})],
                     "paper": [("rep_1e-6", "full rest", {}),
                               ("rep_1e-6", "rest 0.01", {"rest_strain": 0.01})]}),
}
SWEEP_ALIASES = {spec["name"]: fig for fig, spec in SWEEPS.items()}


def sweep_cases(figure, scale):
    """[(key, set, label, settings changes)] of a sweep at a scale; keys are unique."""
    cases = SWEEPS[figure]["cases"]
    if isinstance(cases, dict):
        cases = cases[scale]
    out = []
    for set_name, label, changes in cases:
        key = set_name + "".join(f"_{k}{v:g}" for k, v in sorted(changes.items()))
        out.append((key, set_name, label, dict(changes)))
    return out


def launcher():
    build = os.environ.get("LUBCONTACT_BUILD_DIR", os.path.join(REPO, "build"))
    with open(os.path.join(build, "lubcontact-paths.txt")) as f:
        return dict(line.strip().split("=", 1) for line in f if "=" in line)["launcher"]


def run_one(settings, rate, seed, outdir, extra=(), image_prefix=None):
    """One realisation; returns (seed, output file, wall seconds).

    image_prefix: also render the dump-image snapshots <prefix>_{steady,rest,reversed}.png."""
    os.makedirs(outdir, exist_ok=True)
    out = os.path.join(outdir, f"r{seed}.dat")
    args = [launcher(), "-in", "in.reversal", "-log", os.path.join(outdir, f"log.r{seed}"),
            "-screen", "none", "-nocite",
            "-var", "seed", str(seed), "-var", "gdot", str(rate), "-var", "out", out,
            "-var", "pdf_prefix", os.path.join(outdir, f"pdf_r{seed}")]
    for key in ("N", "phi", "dt", "pre_strain", "rest_strain", "post_strain", "npoints",
                "per_decade", "ramp_strain", "ramp_floor", "post_rate"):
        args += ["-var", key, str(settings[key])]
    for key in DECK_SWITCHES:
        args += ["-var", key, "yes" if settings[key] else "no"]
    if image_prefix:
        args += ["-var", "images", "yes", "-var", "image_prefix", image_prefix]
    args += list(extra)
    start = time.time()
    subprocess.run(args, cwd=DECK_DIR, check=True)
    return seed, out, time.time() - start


def finished(case_dir, seed):
    """Whether realisation seed in case_dir ran to its end (its log says so)."""
    log = os.path.join(case_dir, f"log.r{seed}")
    if not os.path.exists(log) or not os.path.exists(os.path.join(case_dir, f"r{seed}.dat")):
        return False
    with open(log) as f:
        return "reversal: done" in f.read()


def run_cases(cases, realisations, jobs, reuse=False, resume=False):
    """Every realisation of every case, J at a time; returns {key: [tables]}.

    A case is a dict: key, settings, rate, dir (its output folder), extra (-var
    words for the deck) and optionally image_prefix (snapshots of seed 1).
    reuse: run nothing, read the r<seed>.dat an earlier run left in each dir.
    resume: run only the realisations that have not finished (see finished())."""
    tasks = [(case, seed) for case in cases for seed in range(1, realisations + 1)]
    results = {case["key"]: [] for case in cases}
    if reuse or resume:
        for case, seed in tasks:
            if reuse or finished(case["dir"], seed):
                results[case["key"]].append(
                    analysis.read_table(os.path.join(case["dir"], f"r{seed}.dat")))
        if reuse:
            return results
        tasks = [(case, seed) for case, seed in tasks if not finished(case["dir"], seed)]
        print(f"reversal: resuming, {len(tasks)} realisations left to run", flush=True)
    done = 0
    t0 = time.time()
    with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
        futures = {pool.submit(run_one, case["settings"], case["rate"], seed, case["dir"],
                               case.get("extra", ()),
                               case.get("image_prefix") if seed == 1 else None): case["key"]
                   for case, seed in tasks}
        for future in concurrent.futures.as_completed(futures):
            key = futures[future]
            seed, out, wall = future.result()
            results[key].append(analysis.read_table(out))
            done += 1
            print(f"reversal: {done}/{len(tasks)} done ({key}, seed {seed}, "
                  f"{wall:.0f} s; {time.time() - t0:.0f} s elapsed)", flush=True)
    return results


def average_cases(cases, tables, outdir):
    """Ensemble means of every case, written as outdir/mean_<key>.csv; returns {key: mean}."""
    means = {}
    for case in cases:
        means[case["key"]], _ = analysis.average_tables(tables[case["key"]])
        write_csv(os.path.join(outdir, f"mean_{case['key']}.csv"), means[case["key"]])
    return means


def reversed_rate(settings, strain):
    """Shear rate over gdot of the interval after reversal that starts at strain
    (in.reversal's rate_from)."""
    if not settings["ramp"]:
        return settings["post_rate"]
    return settings["post_rate"] * min(1.0, max(settings["ramp_floor"],
                                                 strain / settings["ramp_strain"]))


def protocol_steps(settings, rate):
    """Timesteps of one realisation of in.reversal at a rate, as the deck rounds them."""
    per = rate * settings["dt"]
    n = settings["npoints"]
    pre = n * round(settings["pre_strain"] / (per * n))
    rest = n * round(settings["rest_strain"] / (per * n))
    # the log-spaced points run up to strain 0.1, each interval at its own rate
    strain, log_part = 0.0, 0
    for k in range(4 * settings["per_decade"] + 1):
        f = reversed_rate(settings, strain)
        steps = round((1e-5 * 10 ** (k / settings["per_decade"]) - strain) / (per * f))
        if steps > 0:
            log_part += steps
            strain += steps * per * f
    f = settings["post_rate"]
    post = log_part + n * round((settings["post_strain"] - 0.1) / (per * f * n))
    return pre + rest + post


def core_hours(settings, seconds_per_step, realisations=None):
    """Core-hours of the scale's Fig. 1 protocol (every rate, R realisations) at a
    measured cost per step on one core (the rest phase costs as much as shear)."""
    r = realisations or settings["realisations"]
    steps = sum(protocol_steps(settings, rate) for rate in settings["rates"])
    return steps * r * seconds_per_step / 3600.0


LOOP_TIME = re.compile(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms")


def loop_time(log_text):
    """(seconds, procs, steps, atoms) of the last run in a LAMMPS log."""
    found = LOOP_TIME.findall(log_text)
    if not found:
        raise ValueError("no 'Loop time' line in the log")
    seconds, procs, steps, atoms = found[-1]
    return float(seconds), int(procs), int(steps), int(atoms)


def measure_cost(settings, outdir, steps=500, warmup=200):
    """Run examples/reversal/in.cost at the scale's N and fastest rate on one core;
    returns a dict with the measurement and the core-hour estimate."""
    os.makedirs(outdir, exist_ok=True)
    log = os.path.join(outdir, "log.cost")
    rate = max(settings["rates"])
    args = [launcher(), "-in", "in.cost", "-log", log, "-screen", "none", "-nocite",
            "-var", "N", str(settings["N"]), "-var", "phi", str(settings["phi"]),
            "-var", "gdot", str(rate), "-var", "dt", str(settings["dt"]),
            "-var", "steps", str(steps), "-var", "warmup", str(warmup)]
    subprocess.run(args, cwd=DECK_DIR, check=True)
    with open(log) as f:
        seconds, procs, nsteps, atoms = loop_time(f.read())
    per_step = seconds / nsteps
    return dict(N=atoms, procs=procs, steps=nsteps, seconds=seconds, seconds_per_step=per_step,
                gdot=rate, steps_per_realisation={f"{r:g}": protocol_steps(settings, r)
                                                  for r in settings["rates"]},
                realisations=settings["realisations"],
                core_hours=core_hours(settings, per_step),
                date=time.strftime("%Y-%m-%d %H:%M"), host=os.uname().nodename)


def cost_text(cost):
    """The core-hour estimate as a sentence, from a measure_cost() result."""
    steps = ", ".join(f"{n:.3g} steps at gdot {r}" for r, n in cost["steps_per_realisation"].items())
    return (f"Paper-scale cost: {cost['steps']} steps of in.cost at N = {cost['N']}, gdot "
            f"{cost['gdot']:g}, on {cost['procs']} core took {cost['seconds']:.2f} s "
            f"({1e3 * cost['seconds_per_step']:.2f} ms per step; measured {cost['date']}). "
            f"One realisation of the protocol is {steps}; "
            f"{cost['realisations']} realisations per rate make about "
            f"{cost['core_hours']:.0f} core-hours (perfect parallel efficiency assumed).")


def write_csv(path, table):
    names = list(table.keys())
    with open(path, "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(names)
        for row in zip(*(table[n] for n in names)):
            writer.writerow([f"{v:.6g}" for v in row])


def ratio(a, b):
    """a / b, with inf (or nan for 0/0) instead of an error when b is 0."""
    if b == 0:
        return float("nan") if a == 0 else float("inf") * np.sign(a)
    return a / b


SURGE_RISE = 1.2    # a surge's peak over the largest sigma^l before strain 2e-4


def measurements(mean, settings):
    """The section-7 shapes as numbers, from the ensemble mean of one rate."""
    s_bar = analysis.steady_mean(mean, "s")
    p_bar = analysis.steady_mean(mean, "P")
    rev = analysis.reversed_phase(mean)
    strain = rev["strain"]
    m = dict(s_bar=s_bar, P_bar=p_bar,
             contact_share=analysis.steady_mean(mean, "s_c") / s_bar,
             Pc_share=analysis.steady_mean(mean, "P_c") / p_bar,
             Zc_steady=analysis.steady_mean(mean, "Zc"),
             Zhmin_steady=analysis.steady_mean(mean, "Zhmin"),
             A_xy_steady=analysis.steady_mean(mean, "A_xy"),
             open_close_ratio=analysis.steady_mean(mean, "s_lo") / analysis.steady_mean(mean, "s_lc"))
    rest = mean["phase"] == analysis.PHASE_REST
    m["Zc_end_rest"] = float(mean["Zc"][rest][-1])
    m["Zhmin_end_rest"] = float(mean["Zhmin"][rest][-1])
    m["A_xy_end_rest"] = float(mean["A_xy"][rest][-1])
    m["s_l_steady"] = analysis.steady_mean(mean, "s_l")
    m["s_l_at_1e-4"] = analysis.value_at(strain, rev["s_l"], 1e-4)
    # from 2e-4: the paper's surge follows the resumption of the steady value at <= 1e-4
    m["s_l_peak_strain"], m["s_l_peak"] = analysis.peak(strain, rev["s_l"], lo=2e-4, hi=0.1)
    # a surge is a maximum a good way above every point before the window (the paper's
    # rises by half), not the tail of a decay into it nor a plateau that began earlier
    before = strain < 2e-4
    m["s_l_before_max"] = float(np.max(rev["s_l"][before])) if before.any() else float("nan")
    m["s_l_surge"] = bool(not before.any() or m["s_l_peak"] > SURGE_RISE * m["s_l_before_max"])
    m["Zhmin_min_strain"], m["Zhmin_min"] = analysis.minimum(strain, rev["Zhmin"], hi=0.5)
    m["P_l_min_strain"], m["P_l_min"] = analysis.minimum(strain, rev["P_l"], lo=1e-5, hi=0.1)
    m["s_min_strain"], m["s_min"] = analysis.minimum(strain, rev["s"], lo=1e-3)
    m["A_xy_sign_change_strain"] = analysis.first_crossing(strain, rev["A_xy"])
    m["s_l_at_1e-3"] = analysis.value_at(strain, rev["s_l"], 1e-3)
    m["rep_ratio"] = ratio(analysis.steady_mean(mean, "s_r"), analysis.steady_mean(mean, "s_c"))
    m["h_steady"] = analysis.steady_mean(mean, "h")
    m["h_end_rest"] = float(mean["h"][rest][-1])
    m["s_end_share"] = float(rev["s"][-1] / s_bar)
    m["Zc_end"] = float(rev["Zc"][-1])
    m["s_c_end_share"] = float(rev["s_c"][-1] / s_bar)
    return m


# Figures as tables. A panel is (file name, [axes]); an axes is a dict:
#   x: "t" (the paper's gdot t: reversal at 0) or "rev" (strain after reversal, log axis)
#   lines, twin: [(source, column, norm, label, style)] on the left / a right-hand axis;
#     source: a key of the sources, or "each" for one line per source of the order list
#     ({name} in the label is then the source's label); norm: the column whose steady
#     value scales the line, a (source, column) pair, or None for the raw values
#   kind "pdf": the PDF(h) snapshots of source src instead of lines.
STRESS = [("base", "s", "s", "sigma", "-"), ("base", "s_c", "s", "sigma^c", "-"),
          ("base", "s_l", "s", "sigma^l", "-")]
FIG1_PANELS = [
    ("fig1a_stress.png", [
        dict(x="t", ylabel="stress / steady total", lines=[("each", "s", "s", "sigma, {name}", "-")]
             + STRESS[1:] + [("base", "P", "P", "P", "--"), ("base", "P_c", "P", "P^c", "--"),
                             ("base", "P_l", "P", "P^l", "--")]),
        dict(x="rev", ylabel="stress / steady total", lines=STRESS + [("base", "P_l", "P", "P^l", "--")])]),
    ("fig1b_lubrication.png", [
        dict(x="rev", ylabel="stress / steady total",
             lines=[("base", c, "s", f"sigma^l {n}", "-") for c, n in
                    (("s_ln", "normal"), ("s_lt", "tangential"), ("s_lo", "opening"), ("s_lc", "closing"))]),
        dict(x="rev", ylabel="scaled by steady value",
             lines=[("base", "h", "h", "<h>/<h> steady", "-"), ("base", "Vn", "Vn", "<V_n>/<V_n> steady", "-"),
                    ("base", "Vt", "Vn", "<V_t>/<V_n> steady", "-")])]),
    ("fig1c_microstructure.png", [
        dict(x="t", ylabel="Z_c", lines=[("base", "Zc", None, "Z_c", "-")],
             twin=[("base", "A_xy", None, "A_12", "-")], twin_ylabel="A_12"),
        dict(x="rev", ylabel="coordination",
             lines=[("base", "Zc", None, "Z_c", "-"), ("base", "Zhmin", None, "Z_hmin", "-")])]),
    ("figA1_Z_Ac.png", [
        dict(x="t", ylabel="Z (h < h_max)", lines=[("base", "Z", None, "Z", "-")],
             twin=[("base", "Ac_xy", None, "A_c,12", "-")], twin_ylabel="A_c,12"),
        dict(x="rev", ylabel="Z (h < h_max)", lines=[("base", "Z", None, "Z", "-")],
             twin=[("base", "Ac_xy", None, "A_c,12", "-")], twin_ylabel="A_c,12")]),
    ("figA2a_pdf_h.png", [dict(kind="pdf", src="base")]),
]


def fig3_panels(keys):
    """Fig. 3 (a) and (b), one row per case, and the PDF(h) appendix of both."""
    axes = []
    for key in keys:
        lines = [(key, c, "s", label, "-") for c, label in
                 (("s", "sigma"), ("s_c", "sigma^c"), ("s_l", "sigma^l"), ("s_r", "sigma^r"))]
        axes += [dict(x="t", ylabel="stress / steady total", title=key, lines=lines),
                 dict(x="rev", ylabel="stress / steady total", lines=lines),
                 dict(x="rev", ylabel="<h> / d", lines=[(key, "h", None, "<h>", "-")],
                      twin=[(key, "Zhmin", None, "Z_hmin", "-")], twin_ylabel="Z_hmin")]
    return [("fig3_stabilised.png", axes),
            ("figA2b_pdf_h.png", [dict(kind="pdf", src=key, title=key) for key in keys])]


def sweep_panels(figure, keys):
    """Fig. 2(a), (b) or (c): the sweep's column of every case, against gdot t and strain."""
    spec = SWEEPS[figure]
    norm = "s" if spec["norm"] == "own" else ("base", "s")
    lines = [("each", spec["column"], norm, "{name}", "-")]
    scale = "own" if spec["norm"] == "own" else "the base case's"
    ylabel = f"{dict(s='sigma', s_l='sigma^l')[spec['column']]} / {scale} steady sigma"
    return [(f"fig{figure}_{spec['name']}.png",
             [dict(x="t", ylabel=ylabel, title=spec["title"], lines=lines),
              dict(x="rev", ylabel=ylabel, lines=lines)])]


def line_data(sources, order, x, line):
    """[(label, x values, y values)] that one line spec of a panel table draws."""
    src, column, norm, label, _ = line
    out = []
    for key in (order if src == "each" else [src]):
        table, settings = sources[key]["table"], sources[key]["settings"]
        y = np.asarray(table[column], dtype=float)
        if norm is not None:
            nsrc, ncol = norm if isinstance(norm, tuple) else (key, norm)
            y = y / analysis.steady_mean(sources[nsrc]["table"], ncol)
        name = label.format(name=sources[key]["label"])
        if x == "t":
            out.append((name, analysis.paper_time(table, settings["pre_strain"],
                                                  settings["rest_strain"]), y))
        else:
            rev = table["phase"] == analysis.PHASE_REVERSED
            out.append((name, np.asarray(table["strain"])[rev], y[rev]))
    return out


def draw(panels, sources, order, outdir):
    """Draw table-driven panels (see FIG1_PANELS); returns the PNG paths.

    sources: {key: dict(table=mean, settings=..., label=..., pdf={moment: (centres, pdf)})},
    order: the keys that "each" runs over."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    def plot(ax, x, line):
        style = line[4]
        for label, xs, ys in line_data(sources, order, x, line):
            if x == "t":
                ax.plot(xs, ys, ls=style, lw=1, label=label)
            else:
                ax.semilogx(xs, ys, ls=style, lw=1, label=label)

    paths = []
    for name, axes_specs in panels:
        ncol = min(len(axes_specs), 3)
        nrow = (len(axes_specs) + ncol - 1) // ncol
        fig, axs = plt.subplots(nrow, ncol, figsize=(5 * ncol, 4 * nrow), squeeze=False)
        for ax, spec in zip(axs.flat, axes_specs):
            if spec.get("kind") == "pdf":
                for moment, (centres, pdf) in sources[spec["src"]]["pdf"].items():
                    ax.plot(centres, pdf, label=moment)
                ax.set_xlabel("h / d")
                ax.set_ylabel("PDF(h)")
            else:
                for line in spec["lines"]:
                    plot(ax, spec["x"], line)
                ax.set_xlabel("gdot t" if spec["x"] == "t" else "strain after reversal")
                ax.set_ylabel(spec.get("ylabel", ""))
                if spec["x"] == "t":
                    ax.axvline(0, color="k", lw=0.5)
                if spec.get("twin"):
                    tw = ax.twinx()
                    tw.set_prop_cycle(color=["tab:brown", "tab:pink", "tab:gray"])
                    for line in spec["twin"]:
                        plot(tw, spec["x"], line)
                    tw.set_ylabel(spec.get("twin_ylabel", ""))
                    tw.legend(loc="upper right", fontsize=7)
            if spec.get("title"):
                ax.set_title(spec["title"], fontsize=9)
            ax.legend(loc="upper left" if spec.get("twin") else "best", fontsize=7)
        for ax in list(axs.flat)[len(axes_specs):]:
            ax.set_visible(False)
        path = os.path.join(outdir, name)
        fig.tight_layout()
        fig.savefig(path, dpi=90)
        plt.close(fig)
        paths.append(path)
    return paths


def mean_pdf(case_dir, label, seeds):
    curves = [analysis.pdf_table(os.path.join(case_dir, f"pdf_r{seed}_{label}.dat"))
              for seed in seeds]
    return curves[0][0], np.mean([c[1] for c in curves], axis=0)


def case_pdfs(case_dir, seeds):
    return {label: mean_pdf(case_dir, label, seeds) for label in ("steady", "rest", "reversed")}


def wall_text(walls):
    if walls is None:
        return ("Wall time of the runs: not measured here (redrawn with --no-run from the "
                "output of an earlier run).")
    return f"Wall time of the runs started by this invocation: {walls:.0f} s."


ACCURACY_CSV = os.path.join(REPO, "bench", "results", "accuracy.csv")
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
    wanted = [("dt", settings["dt"])] + [(st_knob, 10 * r) for r in sorted(rates)] + \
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


def report(means, settings, scale, outdir, figure_paths, walls, snapshots=(), cost=None):
    """DIR/report.md of the Fig. 1 run: the section-7 shapes, snapshots, the cost."""
    rates = sorted(means)
    ms = {rate: measurements(means[rate], settings) for rate in rates}
    m = ms[rates[-1]]
    peak_ratio = m["s_l_peak"] / m["s_l_steady"]
    lines = [f"# Shear reversal, scale `{scale}`", "",
             f"N = {settings['N']}, phi = {settings['phi']}, St = "
             + ", ".join(f"{10 * r:g}" for r in rates)
             + f", dt = {settings['dt']}, pre-shear strain {settings['pre_strain']}, rest "
             f"{settings['rest_strain']}/gdot, {settings['realisations']} realisations per rate; "
             f"parameters: potentials/ness_sun.lubcontact `base`. " + wall_text(walls), "",
             "Numbers below are for St = " + f"{10 * rates[-1]:g}" + " (ensemble mean).", "",
             "| shape (physics-notes section 7) | measured | shown? |", "| --- | --- | --- |"]

    def row(shape, measured, shown):
        lines.append(f"| {shape} | {measured} | {'yes' if shown else 'no'} |")

    row("steady: contact share of shear stress ~0.6 (phi 0.54)", f"{m['contact_share']:.2f}",
        0.4 <= m["contact_share"] <= 0.8)
    row("steady: Z_c ~ 1.5", f"{m['Zc_steady']:.2f}", 0.8 <= m["Zc_steady"] <= 2.5)
    row("steady: P dominated by P^c", f"P^c/P = {m['Pc_share']:.2f}", m["Pc_share"] > 0.5)
    row("steady: sigma^l opening = closing", f"ratio {m['open_close_ratio']:.2f}",
        0.7 <= m["open_close_ratio"] <= 1.4)
    row("rest: Z_c drops to about zero", f"{m['Zc_steady']:.2f} -> {m['Zc_end_rest']:.2f}",
        m["Zc_end_rest"] < 0.3 * m["Zc_steady"])
    row("rest: A_12 and Z_hmin stay", f"A_12 {m['A_xy_steady']:.3f} -> {m['A_xy_end_rest']:.3f}, "
        f"Z_hmin {m['Zhmin_steady']:.2f} -> {m['Zhmin_end_rest']:.2f}",
        abs(m["A_xy_end_rest"] - m["A_xy_steady"]) < 0.3 * abs(m["A_xy_steady"]) + 0.005)
    row("reversal: sigma^l at strain 1e-4 ~ steady", f"{m['s_l_at_1e-4'] / m['s_l_steady']:.2f} x steady",
        0.5 <= m["s_l_at_1e-4"] / m["s_l_steady"] <= 2.0)
    row("reversal: sigma^l surges to a peak ~1.5 x steady near 1e-3 (maximum from 2e-4 to 0.1, "
        f"at least {SURGE_RISE - 1:.0%} above everything before 2e-4)",
        f"{peak_ratio:.2f} x steady at strain {m['s_l_peak_strain']:.2g}"
        + ("" if m["s_l_surge"] else
           f" (against {m['s_l_before_max'] / m['s_l_steady']:.2f} x steady before 2e-4: "
           f"{'a decay' if m['s_l_peak'] < m['s_l_before_max'] else 'a plateau'}, no surge)"),
        peak_ratio > 1.2 and 2e-4 < m["s_l_peak_strain"] <= 3e-2 and m["s_l_surge"])
    row("reversal: Z_hmin minimum near 1e-2", f"{m['Zhmin_min']:.2f} at strain {m['Zhmin_min_strain']:.2g}",
        3e-3 <= m["Zhmin_min_strain"] <= 0.3)
    row("reversal: P^l tensile in that window", f"min P^l/P = {m['P_l_min'] / m['P_bar']:.2f} "
        f"at {m['P_l_min_strain']:.2g}", m["P_l_min"] < 0)
    row("reversal: A_12 changes sign at strain O(1)", f"at {m['A_xy_sign_change_strain']:.2g}",
        0.05 <= m["A_xy_sign_change_strain"] <= 3)
    row("reversal: Z_c and sigma^c recover", f"Z_c {m['Zc_end']:.2f}, sigma^c/sigma_bar "
        f"{m['s_c_end_share']:.2f} at the end", m["Zc_end"] > 0.6 * m["Zc_steady"])
    row("reversal: total stress non-monotonic (minimum)", f"min sigma/sigma_bar = "
        f"{m['s_min'] / m['s_bar']:.2f} at {m['s_min_strain']:.2g}", m["s_min"] < 0.95 * m["s_bar"])
    if len(rates) > 1:
        a, b = (means[r] for r in rates)
        ra, rb = (analysis.reversed_phase(x) for x in (a, b))
        sa = ra["s"] / analysis.steady_mean(a, "s")
        sb = rb["s"] / analysis.steady_mean(b, "s")
        # the two rates have different output points: compare on a's points
        late = ra["strain"] >= 0.1
        sb_on_a = np.interp(ra["strain"], rb["strain"], sb)
        spread = float(np.max(np.abs(sa[late] - sb_on_a[late]))) if late.any() else float("nan")
        row("rate independence: sigma/sigma_bar collapses", f"max difference {spread:.2f} "
            f"for strain >= 0.1 between St {10 * rates[0]:g} and {10 * rates[1]:g}", spread < 0.3)
    lines += ["", "Figures: " + ", ".join(f"`{os.path.basename(p)}`" for p in figure_paths), ""]
    if snapshots:
        lines += [f"Snapshots (LAMMPS `dump image` of realisation 1 at St {10 * rates[-1]:g}: "
                  "spheres at their diameters, coloured by their number of touching neighbours "
                  "from `compute contact/atom`, blue 0, green 2, orange 4, red 6 or more). "
                  "Debian's LAMMPS draws bonds only for molecular atom styles, so the contact "
                  "network itself (lines between touching centres) is not drawn; the colours "
                  "show it per particle.", ""]
        for path, moment in snapshots:
            lines += [f"![{moment}]({os.path.basename(path)})", f"*{moment}*", ""]
    if cost:
        lines += [cost_text(cost), ""]
    if scale == "quick":
        inertia = (f"after reversal the rate follows the strain, gdot clamp(s/"
                   f"{settings['ramp_strain']:g}, {settings['ramp_floor']:g}, 1), so the "
                   f"transient there is that of the Stokes limit (performance.md section 6)"
                   if settings["ramp"] else
                   "right after reversal the particles need a strain of order St x 1e-3 to "
                   "lose the imposed affine velocity, which shows as a lubrication transient "
                   "before 1e-4")
        lines += [f"What the quick scale costs in accuracy against the paper's protocol: "
                  f"N = {settings['N']} instead of 5000 (noise, finite size), St up to "
                  f"{10 * max(rates):g} instead of < 1e-2 in the pre-shear (inertia; {inertia}), "
                  f"a rest of {settings['rest_strain']}/gdot instead of 2/gdot, and "
                  f"{settings['realisations']} realisations per rate instead of 20.", ""]
        text = benchmark_accuracy_text(settings, rates)
        if text:
            lines += [text, ""]
    path = os.path.join(outdir, "report.md")
    with open(path, "w") as f:
        f.write("\n".join(lines))
    return path


# The sweep report's table: (header, value from a case's measurements)
SWEEP_COLUMNS = [
    ("sigma_bar", lambda m: f"{m['s_bar']:.3g}"),
    ("sigma^c/sigma", lambda m: f"{m['contact_share']:.2f}"),
    ("sigma^r/sigma^c", lambda m: f"{m['rep_ratio']:.3g}"),
    ("sigma^l(1e-4)/steady", lambda m: f"{m['s_l_at_1e-4'] / m['s_l_steady']:.2f}"),
    ("sigma^l peak/steady (strain)", lambda m: f"{m['s_l_peak'] / m['s_l_steady']:.2f} "
                                               f"({m['s_l_peak_strain']:.2g})"),
    ("Z_hmin min (strain)", lambda m: f"{m['Zhmin_min']:.2f} ({m['Zhmin_min_strain']:.2g})"),
    ("<h> steady -> end of rest", lambda m: f"{m['h_steady']:.4f} -> {m['h_end_rest']:.4f}"),
    ("sigma/sigma_bar at the end", lambda m: f"{m['s_end_share']:.2f}"),
]


def _monotonic(values, increasing):
    d = np.diff(values)
    return bool(np.all(d > 0) if increasing else np.all(d < 0))


def sweep_shapes(figure, ms):
    """[(shape, measured, shown)] of physics-notes section 7 for a sweep; ms: {label: measurements}.

    Shapes whose cases are not in ms are left out."""
    def have(*labels):
        return all(label in ms for label in labels)

    out = []
    peak_ratio = {k: m["s_l_peak"] / m["s_l_steady"] for k, m in ms.items()}
    # a peak that is only the tail of a decay from before strain 2e-4 is no surge
    surge = {k: m.get("s_l_surge", True) for k, m in ms.items()}
    note = {k: "" if surge[k] else " (no surge)" for k in ms}
    peak_strain = {k: m["s_l_peak_strain"] for k, m in ms.items()}
    if figure == "2a" and have("1e-2", "3e-3", "1e-3"):
        ps = [peak_strain[k] for k in ("1e-2", "3e-3", "1e-3")]
        real = all(surge[k] for k in ("1e-2", "3e-3", "1e-3"))
        out.append(("h_min 1e-2 -> 1e-3: the peak strain falls",
                    " > ".join(f"{peak_strain[k]:.2g}{note[k]}" for k in ("1e-2", "3e-3", "1e-3")),
                    real and ps[0] >= ps[1] >= ps[2] and ps[0] > ps[2]))
        out.append(("h_min 1e-2 -> 1e-3: the peak grows",
                    f"{peak_ratio['1e-2']:.2f}{note['1e-2']} -> {peak_ratio['1e-3']:.2f}{note['1e-3']} x steady",
                    real and peak_ratio["1e-3"] > peak_ratio["1e-2"]))
        if have("3e-4", "1e-4"):
            fine = abs(np.log10(peak_strain["3e-4"] / peak_strain["1e-4"]))
            coarse = abs(np.log10(peak_strain["3e-3"] / peak_strain["1e-3"]))
            out.append(("h_min near 1e-4: the peak strain saturates",
                        f"decades moved 3e-4 -> 1e-4: {fine:.2f}, 3e-3 -> 1e-3: {coarse:.2f}",
                        all(surge.values()) and fine < coarse))
    if figure == "2b" and len(ms) > 1:
        labels = sorted(ms, key=float)
        small = [ms[k]["s_l_at_1e-3"] for k in labels]
        big = [ms[k]["s_bar"] for k in labels]
        spread = max(small) / min(small) if min(small) > 0 else float("inf")
        out.append(("mu_p 0 -> 1: small-strain (sigma^l at 1e-3) insensitive",
                    f"max/min {spread:.2f} over mu_p " + ", ".join(labels), spread < 1.5))
        out.append(("mu_p 0 -> 1: large-strain (steady) stress grows strongly",
                    " < ".join(f"{v:.3g}" for v in big),
                    _monotonic(big, True) and big[-1] > 1.5 * big[0]))
    if figure == "2c" and len(ms) > 1:
        labels = sorted(ms, key=float)
        sbar = [ms[k]["s_bar"] for k in labels]
        out.append(("repulsion: steady stress falls as k grows",
                    " > ".join(f"{v:.3g}" for v in sbar) + " (k " + ", ".join(labels) + ")",
                    _monotonic(sbar, False)))
        ratios = [ms[k]["rep_ratio"] for k in labels if float(k) > 0]
        if len(ratios) > 1:
            out.append(("repulsion: sigma^r/sigma^c spans about two decades",
                        " ... ".join(f"{v:.3g}" for v in (ratios[0], ratios[-1])),
                        ratios[-1] / max(ratios[0], 1e-300) >= 30))
        out.append(("repulsion: the microfragile sigma^l peak is lost as k grows",
                    f"peak/steady {peak_ratio[labels[0]]:.2f} (k {labels[0]}) -> "
                    f"{peak_ratio[labels[-1]]:.2f} (k {labels[-1]})",
                    peak_ratio[labels[-1]] < min(1.2, peak_ratio[labels[0]])))
    if figure == "3" and have("full rest", "rest 0.01"):
        full = ms["full rest"]
        out.append(("large k, full rest: <h> grows during the rest",
                    f"{full['h_steady']:.4f} -> {full['h_end_rest']:.4f}",
                    full["h_end_rest"] > 1.05 * full["h_steady"]))
        out.append(("large k, full rest: no sigma^l surge",
                    f"peak/steady {peak_ratio['full rest']:.2f}{note['full rest']}",
                    peak_ratio["full rest"] < 1.2 or not surge["full rest"]))
        out.append(("large k, rest 0.01: the sigma^l surge comes back (about +100 %)",
                    f"peak/steady {peak_ratio['rest 0.01']:.2f}{note['rest 0.01']}",
                    surge["rest 0.01"] and peak_ratio["rest 0.01"] > 1.5
                    and peak_ratio["rest 0.01"] > peak_ratio["full rest"]))
    return out


def sweep_report(figure, cases, means, settings, scale, outdir, figure_paths, walls):
    """DIR/report_fig<F>.md: a table of every case and the sweep's section-7 shapes."""
    spec = SWEEPS[figure]
    ms = {c["label"]: measurements(means[c["key"]], c["settings"]) for c in cases}
    lines = [f"# Fig. {figure}: {spec['title']}, scale `{scale}`", "",
             f"N = {settings['N']}, phi = {settings['phi']}, St = {10 * cases[0]['rate']:g}, "
             f"dt = {settings['dt']}, pre-shear strain {settings['pre_strain']}, rest "
             f"{settings['rest_strain']}/gdot unless the case says otherwise, "
             f"{settings['realisations']} realisations per case. " + wall_text(walls), "",
             "| case | parameter set, changed settings | " + " | ".join(h for h, _ in SWEEP_COLUMNS) + " |",
             "| --- | --- |" + " --- |" * len(SWEEP_COLUMNS)]
    for c in cases:
        m = ms[c["label"]]
        changes = "".join(f", {k} {v:g}" for k, v in sorted(c.get("changes", {}).items()))
        lines.append(f"| {c['label']} | `{c['set']}`{changes} | "
                     + " | ".join(f(m) for _, f in SWEEP_COLUMNS) + " |")
    shapes = sweep_shapes(figure, ms)
    if shapes:
        lines += ["", "| shape (physics-notes section 7) | measured | shown? |", "| --- | --- | --- |"]
        lines += [f"| {shape} | {measured} | {'yes' if shown else 'no'} |" for shape, measured, shown in shapes]
    lines += ["", "Figures: " + ", ".join(f"`{os.path.basename(p)}`" for p in figure_paths), ""]
    path = os.path.join(outdir, f"report_fig{figure}.md")
    with open(path, "w") as f:
        f.write("\n".join(lines))
    return path


SNAPSHOT_MOMENTS = (("steady", "steady state (end of the pre-shear)"), ("rest", "end of the rest"),
                    ("reversed", "just after reversal (strain 1e-2)"))
COST_FILE = os.path.join(REPO, "results", "cost_paper.json")


def run_figure1(settings, scale, out, jobs, extra, reuse=False, resume=False):
    """Fig. 1 and the appendix: the base case at every rate of the scale; returns report path."""
    rates = sorted(settings["rates"])
    fastest = rates[-1]
    cases = [dict(key=f"gdot_{r:g}", settings=settings, rate=r, extra=extra,
                  dir=os.path.join(out, f"gdot_{r:g}"),
                  image_prefix=os.path.join(out, "snapshot") if r == fastest else None)
             for r in rates]
    t0 = time.time()
    tables = run_cases(cases, settings["realisations"], jobs, reuse, resume)
    walls = None if reuse else time.time() - t0
    means = average_cases(cases, tables, out)
    seeds = range(1, settings["realisations"] + 1)
    sources = {c["key"]: dict(table=means[c["key"]], settings=settings,
                              label=f"St {10 * c['rate']:g}") for c in cases}
    sources["base"] = dict(sources[f"gdot_{fastest:g}"],
                           pdf=case_pdfs(os.path.join(out, f"gdot_{fastest:g}"), seeds))
    paths = draw(FIG1_PANELS, sources, [c["key"] for c in cases], out)
    snapshots = [(os.path.join(out, f"snapshot_{m}.png"), label) for m, label in SNAPSHOT_MOMENTS
                 if os.path.exists(os.path.join(out, f"snapshot_{m}.png"))]
    cost = None
    if os.path.exists(COST_FILE):
        import json
        with open(COST_FILE) as f:
            cost = json.load(f)
    by_rate = {r: means[f"gdot_{r:g}"] for r in rates}
    return report(by_rate, settings, scale, out, paths, walls, snapshots, cost)


def run_sweep(figure, settings, scale, out, jobs, extra, reuse=False, resume=False):
    """One panel of Fig. 2, or Fig. 3, at the scale's fastest rate; returns report path."""
    rate = max(settings["rates"])
    fdir = os.path.join(out, f"fig{figure}")
    cases = []
    for key, set_name, label, changes in sweep_cases(figure, scale):
        cases.append(dict(key=key, set=set_name, label=label, changes=changes,
                          settings=dict(settings, **changes),
                          rate=rate, extra=list(extra) + ["-var", "set", set_name],
                          dir=os.path.join(fdir, key)))
    os.makedirs(fdir, exist_ok=True)
    t0 = time.time()
    tables = run_cases(cases, settings["realisations"], jobs, reuse, resume)
    walls = None if reuse else time.time() - t0
    means = average_cases(cases, tables, fdir)
    seeds = range(1, settings["realisations"] + 1)
    sources = {c["key"]: dict(table=means[c["key"]], settings=c["settings"], label=c["label"],
                              pdf=case_pdfs(c["dir"], seeds)) for c in cases}
    keys = [c["key"] for c in cases]
    panels = fig3_panels(keys) if figure == "3" else sweep_panels(figure, keys)
    paths = draw(panels, sources, keys, out)
    return sweep_report(figure, cases, means, settings, scale, out, paths, walls)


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


def main(argv=None):
    parser = argparse.ArgumentParser(
        description=__doc__.split("\n\n")[0],
        epilog="Figures: 1 = Fig. 1(a)-(c) and the appendix (Z, A_c, PDF(h)) at two rates; "
               "2a/2b/2c = the h_min, mu_p and repulsion sweeps; 3 = large repulsion, full and "
               "very short rest (and its PDF(h)). Sweeps and Fig. 3 run at the scale's fastest rate.")
    parser.add_argument("--scale", choices=sorted(SCALES), default="quick")
    parser.add_argument("--figure", choices=["1"] + sorted(SWEEPS) + ["all"], default=None,
                        help="what to run (default 1)")
    parser.add_argument("--sweep", choices=sorted(SWEEP_ALIASES), default=None,
                        help="the same as --figure 2a (hmin), 2b (mu), 2c (repulsion), 3 (stabilised)")
    parser.add_argument("--ramp", choices=("yes", "no"), default=None,
                        help="the rate after reversal follows the strain (default: the "
                             "scale's; ramp_strain, ramp_floor, ramp_stiffness and post_rate "
                             "go through --override)")
    parser.add_argument("--realisations", type=int, default=None,
                        help="realisations per rate or case (default: the scale's)")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1,
                        help="realisations run at once, one core each")
    parser.add_argument("--out", default=os.path.join(REPO, "results", "reversal"))
    parser.add_argument("--override", nargs=2, action="append", default=[],
                        metavar=("VAR", "VALUE"),
                        help="a scale setting (N, phi, dt, pre_strain, ...; rates as a comma-separated "
                             "list) or an extra -var "
                             "for the deck, e.g. set hmin_1e-2 (sweeps set 'set' themselves)")
    parser.add_argument("--no-run", action="store_true",
                        help="run nothing: average, draw and report the output an earlier run "
                             "with the same settings left in DIR")
    parser.add_argument("--resume", action="store_true",
                        help="run only the realisations whose log in DIR does not say they "
                             "finished (after a failure or an interruption), then report all")
    parser.add_argument("--cost", action="store_true",
                        help=f"only time in.cost at the scale's N and fastest rate on one core, "
                             f"print the core-hour estimate of the scale's protocol and, for the "
                             f"paper scale, keep it in {os.path.relpath(COST_FILE, REPO)} for the "
                             f"report")
    args = parser.parse_args(argv)
    args.out = os.path.abspath(args.out)    # the runs start in the deck's folder
    settings = dict(SCALES[args.scale])
    if args.realisations:
        settings["realisations"] = args.realisations
    if args.ramp:
        settings["ramp"] = args.ramp == "yes"
    extra = apply_overrides(settings, args.override)
    os.makedirs(args.out, exist_ok=True)
    if args.cost:
        import json
        cost = measure_cost(settings, args.out)
        print(cost_text(cost))
        if args.scale == "paper":
            os.makedirs(os.path.dirname(COST_FILE), exist_ok=True)
            with open(COST_FILE, "w") as f:
                json.dump(cost, f, indent=1)
        return 0
    figure = args.figure or (SWEEP_ALIASES[args.sweep] if args.sweep else "1")
    figures_to_run = ["1"] + sorted(SWEEPS) if figure == "all" else [figure]
    for fig in figures_to_run:
        ncases = len(settings["rates"]) if fig == "1" else len(sweep_cases(fig, args.scale))
        print(f"reversal: scale {args.scale}, figure {fig}, {settings['realisations']} realisations "
              f"x {ncases} {'rates' if fig == '1' else 'cases'}, {args.jobs} at once, output in "
              f"{args.out}", flush=True)
        if fig == "1":
            path = run_figure1(settings, args.scale, args.out, args.jobs, extra, args.no_run,
                               args.resume)
        else:
            path = run_sweep(fig, settings, args.scale, args.out, args.jobs, extra, args.no_run,
                             args.resume)
        print(f"reversal: report {path}")
        print(open(path).read())
    return 0


if __name__ == "__main__":
    sys.exit(main())
