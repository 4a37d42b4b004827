"""Write the measured tables of docs/performance.md from bench/results/*.csv.

    /usr/bin/python3 bench/report.py

docs/performance.md keeps its prose; everything between a line
`<!-- bench:NAME -->` and the next `<!-- /bench -->` is replaced by the table
NAME made from the results (cost, scaling, stability, accuracy, pareto, drag, mpi,
mpi_ensemble, mpi_projection, mpi_recommendation; the mpi ones say "not measured
yet" while their CSV is a --quick smoke test), and
the charts are copied to docs/images/. So every number in the page comes from
a bench/run.
"""

import csv
import math
import os
import re
import shutil

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
RESULTS = os.path.join(HERE, "results")
PAGE = os.path.join(REPO, "docs", "performance.md")
IMAGES = os.path.join(REPO, "docs", "images")


def read(name):
    """Rows of a results CSV and its '# ' header lines."""
    path = os.path.join(RESULTS, f"{name}.csv")
    if not os.path.exists(path):
        return [], []
    with open(path) as f:
        lines = f.read().splitlines()
    comments = [l[2:] for l in lines if l.startswith("# ")]
    rows = list(csv.DictReader(l for l in lines if not l.startswith("#")))
    return rows, comments


def fmt(value, digits=3):
    try:
        x = float(value)
    except (TypeError, ValueError):
        return str(value)
    if math.isnan(x):
        return "–"
    if abs(x) >= 100:
        return f"{x:.0f}"
    if x != 0 and abs(x) < 1e-3:
        return f"{x:.{digits - 1}e}"
    return f"{x:.{digits}g}"


def table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(row) + " |" for row in rows]
    return out


def provenance(comments):
    return [f"<sub>{'; '.join(comments)}</sub>"] if comments else []


def together(row):
    """The ratio of lubcontact and gran run at the same time (one-rank rows only)."""
    median = fmt(row.get("together_lubcontact_over_gran", "nan"))
    return median if median == "–" else \
        f"{median} ({fmt(row['together_min'])} – {fmt(row['together_max'])})"


def cost():
    rows, comments = read("pair_cost")
    return table(["N", "phi", "ranks", "lubcontact µs/step", "squeeze-only µs/step",
                  "contact-only µs/step", "gran/hooke/history µs/step",
                  "lubricate/poly+gran µs/step",
                  "lubcontact / gran", "lubcontact / gran within one repeat, min – max",
                  "lubcontact / gran, run together (median, min – max)",
                  "contact-only / gran", "lubricate/poly+gran / lubcontact",
                  "spread of lubcontact's repeats"],
                 [[r["N"], r["phi"], r["ranks"], fmt(r["lubcontact_us_per_step"]),
                   fmt(r["lubcontact-squeeze_us_per_step"]),
                   fmt(r["lubcontact-contact_us_per_step"]), fmt(r["gran_us_per_step"]),
                   fmt(r["lubpoly+gran_us_per_step"]), fmt(r["lubcontact_over_gran"]),
                   f"{fmt(r['lubcontact_over_gran_min'])} – {fmt(r['lubcontact_over_gran_max'])}",
                   together(r),
                   fmt(r["contact_only_over_gran"]), fmt(r["lubpoly_gran_over_lubcontact"]),
                   fmt(r["spread_lubcontact"], 2)]
                  for r in rows]) + [""] + \
        provenance(comments)


def drag():
    rows, comments = read("drag_cost")
    return table(["N", "phi", "drag µs/step", "fix nve/sphere + fix deform µs/step",
                  "drag / pair time (median, min – max)"],
                 [[r["N"], r["phi"], fmt(r["drag_us_per_step"]),
                   fmt(r.get("other_fixes_us_per_step", "nan")),
                   f"{fmt(r['drag_over_pair'])} ({fmt(r['drag_over_pair_min'])} – "
                   f"{fmt(r['drag_over_pair_max'])})"] for r in rows]) + [""] + provenance(comments)


def scaling():
    rows, comments = read("scaling")
    return table(["N", "ranks", "µs/step", "CPU ns per particle-step", "parallel efficiency",
                  "LAMMPS memory report, MB", "kB per added particle (report)",
                  "peak RSS, MB", "kB per added particle (RSS)"],
                 [[r["N"], r["ranks"], fmt(r["us_per_step"]), fmt(r["ns_per_particle_step"]),
                   fmt(r["parallel_efficiency"]), fmt(r["mbytes_total"]),
                   fmt(r["marginal_kbytes_per_particle"]), fmt(r.get("peak_rss_mbytes")),
                   fmt(r.get("marginal_rss_kbytes_per_particle"))] for r in rows]) + [""] + \
        provenance(comments)


def how_it_ended(row):
    m = re.search(r"pair lubcontact: (.+?) between atoms .* at step (\d+)", row["message"])
    if row["failure"] == "caught" and m:
        return f"caught by the pair style: {m.group(1)} at step {m.group(2)}"
    return f"{row['failure']}: {row['message'][:80]}"


def stability():
    rows, comments = read("stability")
    return table(["h_min", "k_n", "printed estimate", "largest stable dt", "first failing dt",
                  "measured / estimate", "how the failing run ended"],
                 [[r["h_min"], r["k_n"], fmt(r["dt_estimate"]), fmt(r["dt_critical"]),
                   fmt(r["dt_first_failing"]), fmt(r["critical_over_estimate"]),
                   how_it_ended(r)] for r in rows]) \
        + [""] + provenance(comments)


def accuracy():
    rows, comments = read("accuracy")
    return table(["sweep", "value", "dt", "St", "k_n", "h_max", "level", "ramp", "wall s / strain",
                  "eta_r", "contact share", "Z_c", "sigma^l at 1e-4", "sigma^l plateau",
                  "sigma min", "steady error", "transient error"],
                 [[r["sweep"], r["value"] + (" (ref.)" if r["is_reference"] == "1" else ""),
                   fmt(r["dt"]), fmt(r["St"]), fmt(r["kn"]), fmt(r["hmax"]), r["level"],
                   "yes" if r.get("ramp") == "1" else "no", fmt(r["wall_s_per_strain"]),
                   *(("failed",) * 8 if r["failed"] == "1" else
                     (fmt(r["eta_r"]), fmt(r["contact_share"]), fmt(r["Zc"]), fmt(r["early_l"]),
                      fmt(r["plateau_l"]), fmt(r["min_s"]), fmt(r["steady_error"]),
                      fmt(r["transient_error"])))]
                  for r in rows]) + [""] + provenance(comments)


def pareto():
    rows, _ = read("accuracy")
    ok = [r for r in rows if r["failed"] == "0" and r["is_reference"] == "0"
          and r.get("steady_error") not in (None, "", "nan")]
    out = []
    for which in ("steady_error", "transient_error"):
        best, front = math.inf, []
        for r in sorted(ok, key=lambda r: float(r["wall_s_per_strain"])):
            if float(r[which]) < best:
                best = float(r[which])
                front.append(r)
        out.append(f"- {which.replace('_', ' ')}: " + ", ".join(
            f"{r['sweep']} = {r['value']} ({fmt(r['wall_s_per_strain'])} s/strain, error "
            f"{fmt(r[which])})" for r in front))
    return out


def measured(name):
    """Rows and comments of an mpi*.csv, or (None, placeholder lines) when it is missing
    or a --quick smoke test, which the page must not quote as measured."""
    rows, comments = read(name)
    if rows and not any("SMOKE TEST" in c for c in comments):
        return rows, comments
    why = "is a `bench/mpi.py --quick` smoke test" if rows else "does not exist"
    return None, [f"*Not measured yet: bench/results/{name}.csv {why}; run `bench/run mpi` "
                  "on a quiet machine, then `/usr/bin/python3 bench/report.py`.*"]


def mpi():
    rows, comments = measured("mpi")
    if rows is None:
        return comments
    sections = ("pair", "neigh", "comm", "modify", "output", "other")
    return table(["N", "ranks", "µs/step (min – max)", "speedup", "parallel efficiency"] +
                 [f"{s.capitalize()} µs/step" for s in sections],
                 [[r["N"], r["ranks"] + (" (oversubscribed: 2 cores)"
                                         if r["oversubscribed"] == "1" else ""),
                   f"{fmt(r['us_per_step'])} ({fmt(r['us_per_step_min'])} – "
                   f"{fmt(r['us_per_step_max'])})", fmt(r["speedup"]),
                   fmt(r["parallel_efficiency"])] +
                  [fmt(r[f"{s}_us_per_step"]) for s in sections] for r in rows]) + [""] + \
        provenance(comments)


def mpi_ensemble():
    rows, comments = measured("mpi_ensemble")
    if rows is None:
        return comments

    def cell(r, key):
        return f"{fmt(r[key + '_steps_per_core_s'])} ({fmt(r[key + '_min'])} – " \
               f"{fmt(r[key + '_max'])})"
    pairs = [(p, next(l for l in rows if l["N"] == p["N"] and l["engine"] == "local"))
             for p in rows if p["engine"] == "partition"]
    return table(["N", "-partition 2x1, timed loop", "local pool, timed loop",
                  "partition / local", "-partition 2x1, whole launch", "local pool, whole launch"],
                 [[p["N"], cell(p, "loop"), cell(l, "loop"), fmt(p["over_local"]),
                   cell(p, "launch"), cell(l, "launch")] for p, l in pairs]) + [""] + \
        provenance(comments)


def mpi_projection():
    rows, comments = measured("mpi_projection")
    if rows is None:
        return comments
    counts = sorted({int(r["ranks"]) for r in rows if int(r["ranks"]) > 2})
    out = []
    for N in dict.fromkeys(r["N"] for r in rows):
        sel = {int(r["ranks"]): r for r in rows if r["N"] == N}
        best = next(r for r in sel.values() if r["recommended"] == "1")
        out.append([N, fmt(sel[1]["c_us_per_particle_step"]), fmt(sel[1]["kappa_us_per_area"])] +
                   [fmt(sel[P]["efficiency"], 2) if sel[P]["in_range"] == "1" else "–"
                    for P in counts] + [f"**{best['ranks']}**"])
    return table(["N", "c, µs per particle-step", "kappa, µs per unit area"] +
                 [f"E({P})" for P in counts] + ["recommended ranks"], out) + \
        ["", "<sub>E(P): PROJECTED efficiency on P ranks; – where a sub-domain is thinner "
         "than 3 ghost cut-offs (outside the model)</sub>"] + provenance(comments)


def mpi_recommendation():
    rows, comments = measured("mpi_projection")
    if rows is None:
        return comments
    threshold = re.search(r"efficiency >= (\S+)", " ".join(comments))
    out = []
    for r in (r for r in rows if r["recommended"] == "1"):
        nxt = next((s for s in rows if s["N"] == r["N"] and
                    int(s["ranks"]) == 2 * int(r["ranks"])), None)
        why = "" if nxt is None else (
            f"; on {nxt['ranks']} ranks {fmt(nxt['efficiency'], 2)}"
            + ("" if nxt["in_range"] == "1" else ", the sub-domains thinner than 3 ghost cut-offs"))
        out.append(f"- N {r['N']}: **{r['ranks']} rank{'s' if r['ranks'] != '1' else ''} per "
                   f"realisation**, {fmt(r['atoms_per_rank'])} atoms per rank: the most with a "
                   f"projected efficiency of at least {threshold.group(1) if threshold else '?'}"
                   f" ({fmt(r['efficiency'], 2)}{why}).")
    return out


TABLES = dict(cost=cost, scaling=scaling, stability=stability, accuracy=accuracy, pareto=pareto,
              drag=drag, mpi=mpi, mpi_ensemble=mpi_ensemble, mpi_projection=mpi_projection,
              mpi_recommendation=mpi_recommendation)


def main():
    with open(PAGE) as f:
        page = f.read()

    def fill(match):
        return f"<!-- bench:{match.group(1)} -->\n" + "\n".join(TABLES[match.group(1)]()) + \
            "\n<!-- /bench -->"

    page = re.sub(r"<!-- bench:(\w+) -->.*?<!-- /bench -->", fill, page, flags=re.S)
    with open(PAGE, "w") as f:
        f.write(page)
    os.makedirs(IMAGES, exist_ok=True)
    for name in ("scaling", "stability", "accuracy"):
        src = os.path.join(RESULTS, f"{name}.png")
        if os.path.exists(src):
            shutil.copy(src, os.path.join(IMAGES, f"bench_{name}.png"))
    print(f"wrote {os.path.relpath(PAGE, REPO)}")


if __name__ == "__main__":
    main()
