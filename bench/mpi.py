"""Parallel cost: time per step on 1, 2 (and 4, oversubscribed) ranks at N 5000
and 50000 with LAMMPS's own timer breakdown, the partition engine's throughput
against the local pool, and a projection of strong scaling.

    /usr/bin/python3 bench/mpi.py [--N 5000 50000] [--ranks 1 2 4] [--repeats 7]
                                  [--particle-steps 1e7] [--efficiency 0.7] [--quick]

The state is examples/reversal/in.cost's: a packing of examples/packing/in.packing
(phi 0.54, seed 1; seed 2 for the second realisation) and in.cost's own lines
(pair, computes, thermo, affine profile, fix deform at gdot 0.001, a warm-up
run, the timed run), read from in.cost with its `include` of in.packing
replaced by a read_data of the packing. Packings are built once (on 2 ranks),
cached under bench/results/packings/ with a key (N, phi, seed, mixture and
a hash of in.packing) and their build time kept beside them
(mpi_packings.csv).

Each repeat runs short pieces, one process each, interleaved (the order
reversed every other repeat): for every N, the deck on each rank count, then
two realisations (seeds 1 and 2) as one `mpirun -np 2 lmp_lubcontact
-partition 2x1` (the seed a world-style variable) and as two one-rank
processes started at once (the local pool). Medians over the repeats:
  mpi.csv            µs per step and the Pair/Neigh/Comm/Modify/Output/Other
                     sections of the timed run (avg over ranks), per rank count;
                     more ranks than cores are marked oversubscribed
  mpi_ensemble.csv   realisation-steps per core-second of the two engines, from
                     the loop times and from the launch's wall time
  mpi_projection.csv the PROJECTION (not a measurement): compute ~ N/P with the
                     one-rank constant, comm ~ the area a sub-domain swaps
                     ghosts across (~ (N/P)^(2/3) for cubes) with the two-rank
                     constant, and the recommended ranks per realisation: the
                     most with a projected efficiency >= --efficiency whose
                     sub-domains are at least 3 ghost cut-offs wide
--quick is a smoke test (N 200 and 400, few steps, one repeat); bench/report.py
does not quote its results as measured.
"""

import argparse
import concurrent.futures
import csv
import hashlib
import json
import os
import re
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import lcbench  # noqa: E402

COST = os.path.join(lcbench.REPO, "examples", "reversal", "in.cost")
CACHE = os.path.join(lcbench.RESULTS, "packings")
SECTIONS = ("Pair", "Neigh", "Comm", "Modify", "Output", "Other")
SEEDS = (1, 2)


def launch(deck, ranks=1, partitions=0, variables=None):
    """Run the deck text in a fresh folder on `ranks` ranks (in `partitions`
    worlds when > 0); returns ([log text of each world], wall seconds)."""
    with tempfile.TemporaryDirectory(prefix="lc-mpi-") as tmp:
        with open(os.path.join(tmp, "in.bench"), "w") as f:
            f.write(deck)
        args = [lcbench.launcher(), "-in", "in.bench", "-nocite", "-echo", "none",
                "-log", "log.lammps", "-screen", "none"]
        if partitions:
            args += ["-partition", f"{partitions}x{ranks // partitions}"]
        for key, value in (variables or {}).items():
            args += ["-var", key, str(value)]
        if ranks > 1 or partitions:
            args = ["mpirun", "-np", str(ranks)] + \
                (["--oversubscribe"] if ranks > (os.cpu_count() or 1) else []) + args
        start = time.monotonic()
        proc = subprocess.run(args, cwd=tmp, env=lcbench.ENV, capture_output=True, text=True)
        wall = time.monotonic() - start
        names = [f"log.lammps.{k}" for k in range(partitions)] if partitions else ["log.lammps"]
        logs = []
        for name in names:
            path = os.path.join(tmp, name)
            logs.append(open(path).read() if os.path.exists(path) else "")
    out = proc.stdout + proc.stderr + "".join(logs)
    if proc.returncode != 0 or "ERROR" in out:
        line = next((l for l in out.splitlines() if "ERROR" in l), f"exit code {proc.returncode}")
        raise lcbench.RunFailed(f"{' '.join(args)}: {line.strip()}", out)
    return logs, wall


def packing_path(N, phi, seed):
    """Cache path of a packing; `seed` may be the text ${seed} (a deck's variable)."""
    with open(lcbench.PACKING, "rb") as f:
        key = hashlib.sha1(f.read()).hexdigest()[:10]
    return os.path.join(CACHE, f"N{N}_phi{phi}_mixturenumber_seed{seed}_{key}.data")


def packing(N, phi, seed, ranks=2):
    """The cached packing (built now if missing); returns (path, build record)."""
    path = packing_path(N, phi, seed)
    if not os.path.exists(path):
        os.makedirs(CACHE, exist_ok=True)
        part = f"{path}.part{os.getpid()}"
        _, wall = launch(f"include {lcbench.PACKING}\n", ranks=ranks,
                         variables=dict(N=N, phi=phi, seed=seed, out_packing=part))
        os.replace(part, path)
        with open(path + ".json", "w") as f:
            json.dump(dict(N=N, phi=phi, seed=seed, ranks=ranks, build_wall_s=wall,
                           built_utc=time.strftime("%Y-%m-%d %H:%M", time.gmtime()),
                           machine=lcbench.machine()), f)
        print(f"built packing N {N} seed {seed} on {ranks} ranks in {wall:.1f} s", flush=True)
    with open(path + ".json") as f:
        return path, json.load(f)


def cost_deck(data, world_seeds=None):
    """in.cost with its packing read from `data` (seeds from a world variable
    when `world_seeds` is given, the path then containing ${seed})."""
    with open(COST) as f:
        text = f.read()
    include = re.compile(r"^include\s+\.\./packing/in\.packing\s*$", re.M)
    if len(include.findall(text)) != 1:
        raise SystemExit(f"bench/mpi.py: {COST} should include ../packing/in.packing once")
    start = "\n".join(["units lj", "atom_style sphere", "boundary p p p", "comm_modify vel yes",
                       f"read_data {data}"])
    head = f"variable seed world {' '.join(map(str, world_seeds))}\n" if world_seeds else ""
    return head + include.sub(lambda m: start, text)


def breakdown(log):
    """{'loop': s, 'steps': n, 'ranks': p, 'Pair': s, ...} of the last run of a log:
    its loop time and the avg column of its 'MPI task timing breakdown'."""
    loops = re.findall(r"^Loop time of (\S+) on (\d+) procs for (\d+) steps", log, re.M)
    tables = log.split("MPI task timing breakdown:")
    if not loops or len(tables) < 2:
        raise lcbench.RunFailed("no loop time or timing breakdown in the log", log)
    out = dict(loop=float(loops[-1][0]), ranks=int(loops[-1][1]), steps=int(loops[-1][2]))
    for line in tables[-1].splitlines()[3:]:
        cells = [c.strip() for c in line.split("|")]
        if len(cells) < 3 or not cells[0]:
            break
        out[cells[0]] = float(cells[2])
    m = re.findall(r"(\d+) by (\d+) by (\d+) MPI processor grid", log)
    out["grid"] = "x".join(m[-1]) if m else "?"
    m = re.findall(r"ghost atom cutoff = (\S+)", log)
    out["ghost_cutoff"] = float(m[-1]) if m else float("nan")
    m = re.findall(r"box = \(\S+ \S+ \S+\) to \((\S+) ", log)
    out["box_length"] = float(m[-1]) if m else float("nan")
    return out


def pieces(args, data):
    """The list of (label, function) that one repeat runs, each one process launch."""
    out = []
    for N in args.N:
        steps, warmup = args.steps[N], args.warmup[N]
        var = dict(N=N, params=lcbench.PARAMS, steps=steps, warmup=warmup)
        for ranks in args.ranks:
            out.append(((N, "ranks", ranks), lambda ranks=ranks, var=var, N=N: launch(
                cost_deck(data[N, SEEDS[0]]), ranks=ranks, variables=dict(var, seed=SEEDS[0]))))
        template = packing_path(N, args.phi, "${seed}")
        out.append(((N, "ensemble", "partition"), lambda var=var, template=template: launch(
            cost_deck(template, SEEDS), ranks=len(SEEDS), partitions=len(SEEDS), variables=var)))

        def local(var=var, N=N):
            start = time.monotonic()
            with concurrent.futures.ThreadPoolExecutor(len(SEEDS)) as pool:
                runs = [pool.submit(launch, cost_deck(data[N, s]), 1, 0, dict(var, seed=s))
                        for s in SEEDS]
                logs = [r.result()[0][0] for r in runs]
            return logs, time.monotonic() - start
        out.append(((N, "ensemble", "local"), local))
    return out


def median_row(samples):
    return {k: (lcbench.median([s[k] for s in samples]) if k != "grid" else v)
            for k, v in samples[0].items()}


def rank_rows(args, results):
    rows = []
    for N in args.N:
        one = median_row(results[N, "ranks", args.ranks[0]])
        for ranks in args.ranks:
            samples = results[N, "ranks", ranks]
            med = median_row(samples)
            steps = med["steps"]
            per_step = [1e6 * s["loop"] / steps for s in samples]
            row = dict(N=N, ranks=ranks, oversubscribed=int(ranks > (os.cpu_count() or 1)),
                       steps=int(steps), repeats=len(samples),
                       us_per_step=1e6 * med["loop"] / steps,
                       us_per_step_min=min(per_step), us_per_step_max=max(per_step))
            for section in SECTIONS:
                row[f"{section.lower()}_us_per_step"] = 1e6 * med.get(section, float("nan")) / steps
            row["speedup"] = one["loop"] * args.ranks[0] / med["loop"]
            row["parallel_efficiency"] = row["speedup"] / ranks
            row["grid"] = med["grid"]
            row["ghost_cutoff"] = med["ghost_cutoff"]
            row["box_length"] = med["box_length"]
            rows.append(row)
            lcbench.print_row(row)
    return rows


def ensemble_rows(args, results):
    rows = []
    cores = len(SEEDS)          # both engines run 2 one-rank realisations on 2 cores
    for N in args.N:
        for engine in ("partition", "local"):
            samples = results[N, "ensemble", engine]
            loop = [len(SEEDS) * s["steps"] / (cores * s["loop"]) for s in samples]
            whole = [len(SEEDS) * (s["steps"] + args.warmup[N]) / (cores * s["wall"])
                     for s in samples]
            row = dict(N=N, engine=engine, realisations=len(SEEDS), ranks_each=1, cores=cores,
                       steps=samples[0]["steps"], repeats=len(samples),
                       loop_steps_per_core_s=lcbench.median(loop),
                       loop_min=min(loop), loop_max=max(loop),
                       launch_steps_per_core_s=lcbench.median(whole),
                       launch_min=min(whole), launch_max=max(whole))
            rows.append(row)
            lcbench.print_row(row)
        part, local = rows[-2], rows[-1]
        part["over_local"] = part["loop_steps_per_core_s"] / local["loop_steps_per_core_s"]
        local["over_local"] = 1.0
    return rows


def grid(P):
    """The processor grid LAMMPS picks by default for P ranks in a cubic box: the
    factorisation px py pz = P whose sub-domains have the least surface."""
    best = None
    for px in (d for d in range(1, P + 1) if P % d == 0):
        for py in (d for d in range(1, P // px + 1) if (P // px) % d == 0):
            pz = P // (px * py)
            area = 1 / (px * py) + 1 / (py * pz) + 1 / (px * pz)
            if best is None or area < best[0] - 1e-12:
                best = (area, (px, py, pz))
    return best[1]


def exchange_area(g, L):
    """Area across which one rank's sub-domain swaps ghosts with other ranks (both
    faces along each dimension of more than one rank) in a cubic box of side L:
    6 (L^3/P)^(2/3), i.e. ~ (N/P)^(2/3), once the sub-domains are cubes."""
    P = g[0] * g[1] * g[2]
    return sum(2 * L * L * p / P for p in g if p > 1)


def projection(rows, efficiency, counts=tuple(2 ** k for k in range(11))):
    """PROJECTED strong scaling per N from the measured 1- and 2-rank rows:
    t(P) = c N/P + kappa A(P), c = (t1 - comm1) / N (one rank's compute per
    particle-step), A(P) the area a sub-domain swaps ghosts across (exchange_area,
    for grid(P)), kappa = comm2 / A of the two-rank run's grid (its Comm per unit
    area; it includes that run's own copies along the undivided dimensions, so
    it errs high); for P >= 2 (P = 1 is the measured row); efficiency t1 / (P t(P));
    a sub-domain's thinnest side L / max(grid)."""
    out = []
    for N in sorted({r["N"] for r in rows}):
        by_ranks = {r["ranks"]: r for r in rows if r["N"] == N}
        if 1 not in by_ranks or 2 not in by_ranks:
            continue
        one, two = by_ranks[1], by_ranks[2]
        t1, L, cutoff = one["us_per_step"], one["box_length"], one["ghost_cutoff"]
        c = (t1 - one["comm_us_per_step"]) / N
        kappa = two["comm_us_per_step"] / exchange_area(
            tuple(int(p) for p in two["grid"].split("x")), L)
        sel = []
        for P in counts:
            g = grid(P)
            # one rank's Comm is its own ghost copies, not MPI: measured, not modelled
            compute, comm = (c * N, one["comm_us_per_step"]) if P == 1 else \
                (c * N / P, kappa * exchange_area(g, L))
            side = L / max(g)
            measured = by_ranks.get(P, {})
            sel.append(dict(N=N, ranks=P, grid="x".join(map(str, g)), atoms_per_rank=N / P,
                            compute_us=compute, comm_us=comm, us_per_step=compute + comm,
                            efficiency=t1 / (P * (compute + comm)),
                            measured_us_per_step=measured.get("us_per_step", float("nan")),
                            measured_efficiency=measured.get("parallel_efficiency",
                                                             float("nan")),
                            subdomain_side=side, side_over_cutoff=side / cutoff,
                            in_range=int(side >= 3 * cutoff), exchange_area=exchange_area(g, L),
                            c_us_per_particle_step=c, kappa_us_per_area=kappa, recommended=0))
        good = [r for r in sel if r["in_range"] and r["efficiency"] >= efficiency]
        best = max(good, key=lambda r: r["ranks"]) if good else sel[0]
        best["recommended"] = 1
        out += sel
    return out


def write_projection(rows, args, argv, what, source="this run"):
    lcbench.write_results("mpi_projection", projection(rows, args.efficiency), argv,
                          f"{what}PROJECTION from mpi.csv ({source}), not measured: "
                          f"compute ~ N/P, comm ~ the area a sub-domain swaps ghosts "
                          f"across (~ (N/P)^(2/3) for cubes); recommended: most ranks with "
                          f"efficiency >= {args.efficiency} and sub-domain side >= 3 ghost "
                          f"cut-offs")


def project_from_csv(args, argv):
    path = os.path.join(lcbench.RESULTS, "mpi.csv")
    if not os.path.exists(path):
        raise SystemExit(f"bench/mpi.py --project: {path} does not exist; run bench/run mpi first")
    with open(path) as f:
        lines = f.read().splitlines()
    comments = [l for l in lines if l.startswith("#")]
    rows = [{k: (float(v) if k != "grid" else v) for k, v in r.items()}
            for r in csv.DictReader(l for l in lines if not l.startswith("#"))]
    for r in rows:
        r["N"], r["ranks"] = int(r["N"]), int(r["ranks"])
    smoke = any("SMOKE" in c for c in comments)
    what = "SMOKE TEST (--quick), not a measurement; " if smoke else ""
    write_projection(rows, args, argv, what, comments[0][2:] if comments else "?")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--N", type=int, nargs="+", default=[5000, 50000])
    parser.add_argument("--phi", type=float, default=0.54)
    parser.add_argument("--ranks", type=int, nargs="+", default=[1, 2, 4],
                        help="rank counts; more than the cores are run and marked oversubscribed")
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--particle-steps", type=float, default=1e7,
                        help="timed steps x N of one piece (steps = this / N; warm-up a quarter)")
    parser.add_argument("--efficiency", type=float, default=0.7,
                        help="projected efficiency the recommended rank count must reach")
    parser.add_argument("--project", action="store_true",
                        help="time nothing: recompute mpi_projection.csv from mpi.csv")
    parser.add_argument("--quick", action="store_true",
                        help="smoke test: N 200 400, 4e4 particle-steps, 1 repeat, ranks 1 2")
    args = parser.parse_args(argv)
    if args.project:
        return project_from_csv(args, argv)
    if args.quick:
        args.N, args.particle_steps, args.repeats, args.ranks = [200, 400], 4e4, 1, [1, 2]
    if args.ranks[0] != 1 or 2 not in args.ranks:
        parser.error("--ranks: expected 1 first and 2 among them (the projection's two constants)")
    if min(args.N) < 10 or args.repeats < 1:
        parser.error("--N: expected at least 10 particles; --repeats: at least 1")
    args.steps = {N: max(20, int(round(args.particle_steps / N))) for N in args.N}
    args.warmup = {N: max(10, args.steps[N] // 4) for N in args.N}

    data, built = {}, []
    for N in args.N:
        for seed in SEEDS:
            data[N, seed], record = packing(N, args.phi, seed)
            built.append(dict(N=N, phi=args.phi, seed=seed, ranks=record["ranks"],
                              build_wall_s=record["build_wall_s"], built_utc=record["built_utc"],
                              file=os.path.relpath(data[N, seed], lcbench.REPO)))
    todo = pieces(args, data)
    results = {label: [] for label, _ in todo}
    for repeat in range(args.repeats):
        for label, run in (todo if repeat % 2 == 0 else todo[::-1]):
            logs, wall = run()
            parsed = [breakdown(log) for log in logs]
            if label[1] == "ensemble":    # the slowest realisation sets the ensemble's time
                results[label].append(dict(max(parsed, key=lambda p: p["loop"]), wall=wall))
            else:
                results[label].append(parsed[0])
            print(f"repeat {repeat + 1}/{args.repeats} {label}: "
                  f"loop {max(p['loop'] for p in parsed):.3f} s, launch {wall:.1f} s", flush=True)

    what = "SMOKE TEST (--quick), not a measurement; " if args.quick else ""
    note = (f"{what}in.cost's state (phi {args.phi}, gdot 0.001) from cached packings; steps "
            f"{args.steps}, warm-up {args.warmup}; medians of {args.repeats} interleaved repeats")
    rows = rank_rows(args, results)
    lcbench.write_results("mpi", rows, argv, note + "; sections: avg over ranks of LAMMPS's "
                          "timing breakdown (timer nosync: waiting shows in Comm)")
    lcbench.write_results("mpi_ensemble", ensemble_rows(args, results), argv, note +
                          f"; {len(SEEDS)} realisations (seeds {SEEDS}) on {len(SEEDS)} cores: "
                          "-partition 2x1 in one mpirun against two one-rank processes at once")
    write_projection(rows, args, argv, what)
    lcbench.write_results("mpi_packings", built, argv, "packings of examples/packing/in.packing, "
                          "built once and cached; build_wall_s is that build's wall time")


if __name__ == "__main__":
    main()
