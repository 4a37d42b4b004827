"""Shared pieces of the benchmarks: run LAMMPS decks with the package's launcher
on 1 or more ranks, read LAMMPS's own timings from the output, and develop
sheared states to time from.

Timings are LAMMPS's "Loop time" of a run (setup excluded). Runs that are
compared with each other are interleaved and repeated, and medians are used,
so that slow drifts of the machine hit every variant alike.
"""

import concurrent.futures
import csv
import os
import platform
import re
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
RESULTS = os.path.join(HERE, "results")
PARAMS = os.path.join(REPO, "potentials", "ness_sun.lubcontact")
PACKING = os.path.join(REPO, "examples", "packing", "in.packing")
LOCK = "/tmp/lubcontact-bench.lock"

sys.path.insert(0, os.path.join(REPO, "python"))
from lubcontact import launcher_path as launcher  # noqa: E402  (the build's lmp_lubcontact)
ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_rmaps_base_oversubscribe="1")
for key in [k for k in ENV if k.startswith(("OMPI_COMM_WORLD", "PMIX_", "OMPI_MCA_ess"))]:
    del ENV[key]    # a run under mpirun must not make the children think they are its ranks


def machine():
    """One line naming the machine, for the results' headers."""
    cpu = "unknown CPU"
    try:
        with open("/proc/cpuinfo") as f:
            cpu = next(line.split(":", 1)[1].strip() for line in f if line.startswith("model name"))
    except (OSError, StopIteration):
        pass
    return f"{platform.node()}: {cpu}, {os.cpu_count()} CPUs, {platform.platform()}"


class RunFailed(RuntimeError):
    def __init__(self, message, output):
        super().__init__(message)
        self.output = output


def run_deck(deck, ranks=1, cwd=None, variables=None, timeout=None, executable=None):
    """Run the deck text with lmp_lubcontact (this build's, unless `executable` names
    another) on `ranks` ranks; returns the screen output (on one rank followed by the
    process's peak resident memory, see max_rss_kbytes).
    Raises RunFailed (with the output) when LAMMPS stops with an error."""
    cwd = cwd or HERE
    path = os.path.join(cwd, f".deck-{os.getpid()}-{time.monotonic_ns()}.lmp")
    with open(path, "w") as f:
        f.write(deck)
    args = [executable or launcher(), "-in", path, "-log", "none", "-nocite", "-echo", "none"]
    for key, value in (variables or {}).items():
        args += ["-var", key, str(value)]
    if ranks > 1:
        args = ["mpirun", "-np", str(ranks)] + args
    elif os.path.exists("/usr/bin/time"):
        args = ["/usr/bin/time", "-f", "LUBCONTACT_MAXRSS_KB %M"] + args
    try:
        proc = subprocess.run(args, cwd=cwd, env=ENV, capture_output=True, text=True,
                              timeout=timeout)
    finally:
        os.remove(path)
    out = proc.stdout + proc.stderr
    if proc.returncode != 0 or "ERROR" in out:
        line = next((l for l in out.splitlines() if "ERROR" in l), f"exit code {proc.returncode}")
        raise RunFailed(line.strip(), out)
    return out


def loop_times(output):
    """Loop time (seconds) of every run in a LAMMPS output, in order."""
    return [float(m) for m in re.findall(r"^Loop time of (\S+) on", output, re.M)]


def section_times(output, section):
    """Time (seconds, average over ranks) of a section of LAMMPS's timing breakdown
    (Pair, Modify, ...) in every run of an output, in order."""
    return [float(m) for m in re.findall(rf"^{section}\s*\|\s*\S+\s*\|\s*(\S+)", output, re.M)]


def pair_times(output):
    return section_times(output, "Pair")


def max_rss_kbytes(output):
    """Peak resident memory of a one-rank run (GNU time's %M), in kB; nan if not measured."""
    m = re.search(r"^LUBCONTACT_MAXRSS_KB (\d+)", output, re.M)
    return float(m.group(1)) if m else float("nan")


def memory_mbytes(output):
    """Largest 'Per MPI rank memory allocation' (avg) in the output, in Mbytes."""
    values = re.findall(r"Per MPI rank memory allocation \(min/avg/max\) = \S+ \| (\S+) \|",
                        output)
    return max(float(v) for v in values) if values else float("nan")


def model_lines(name):
    """The commands that set up one of the compared pair models (after read_data)."""
    from lubcontact.reversal.protocol import parameter_set
    base = parameter_set("base", PARAMS)
    eta, hmin, hmax, kn, kt, mu = (base[k] for k in ("eta", "h_min", "h_max", "k_n", "k_t", "mu_p"))
    d_small, d_large = 2.4 / 2.8, 1.2        # the diameters of examples/packing/in.packing
    if name == "lubcontact":
        return [f"pair_style lubcontact", f"pair_coeff * * {PARAMS} base"]
    if name == "lubcontact+drag":
        return model_lines("lubcontact") + ["fix drag all lubcontact/drag"]
    if name == "lubcontact-squeeze":
        return [f"pair_style lubcontact lubrication squeeze", f"pair_coeff * * {PARAMS} base"]
    if name == "lubcontact-contact":
        return [f"pair_style lubcontact lubrication none", f"pair_coeff * * {PARAMS} base"]
    if name == "gran":
        return [f"pair_style gran/hooke/history {kn} {kt} 0 0 {mu} 0", "pair_coeff * *"]
    if name == "lubpoly+gran":
        # lubricate/poly: mu flaglog flagfld cutinner cutoff, as centre-to-centre distances
        lines = [f"pair_style hybrid/overlay lubricate/poly {eta} 1 0 {hmin} {d_large + hmax} "
                 f"gran/hooke/history {kn} {kt} 0 0 {mu} 0"]
        for i, j, dij in ((1, 1, d_small), (1, 2, 0.5 * (d_small + d_large)), (2, 2, d_large)):
            lines.append(f"pair_coeff {i} {j} lubricate/poly {dij + hmin} {dij + hmax}")
        return lines + ["pair_coeff * * gran/hooke/history"]
    raise ValueError(name)


NEWTON = {"lubcontact": "on", "lubcontact+drag": "on", "lubcontact-squeeze": "on", "lubcontact-contact": "on", "gran": "on",
          "lubpoly+gran": "off"}


def develop_state(N, phi, path, strain=0.5, gdot=0.05, seed=1, dt=0.001, ranks=2):
    """Build a packing and shear it with the full model to `strain` at `gdot`
    (so contacts exist), then for 0.05 strain at the benchmarks' rate 0.01;
    writes a data file."""
    steps = int(round(strain / (gdot * dt)))
    deck = f"""
variable N index {N}
variable phi index {phi}
variable seed index {seed}
variable out_packing index none
include {PACKING}
{chr(10).join(model_lines("lubcontact"))}
neighbor 0.1 bin
neigh_modify every 1 delay 0 check yes
timestep {dt}
fix move all nve/sphere
fix shear all deform 1 xy erate {gdot} remap v flip yes
velocity all ramp vx $({-0.5 * gdot}*ly) $({0.5 * gdot}*ly) y $(ylo) $(yhi) units box
run {steps}
unfix shear
fix shear all deform 1 xy erate 0.01 remap v flip yes
velocity all ramp vx $(-0.005*ly) $(0.005*ly) y $(ylo) $(yhi) units box
run {int(round(0.05 / (0.01 * dt)))}
write_data {path}
"""
    run_deck(deck, ranks=ranks)


def developed_states(Ns, phis):
    """(N, phi, data file) of a developed state (develop_state) for every packing,
    phi the outer loop; each file lasts until the next one is made."""
    for phi in phis:
        for N in Ns:
            with tempfile.TemporaryDirectory() as tmp:
                data = os.path.join(tmp, "state.data")
                develop_state(N, phi, data)
                yield N, phi, data


def timing_deck(model, data, steps, dt=0.001, warmup=100):
    """Steady shear at rate 0.01 from a developed state; the second run is timed."""
    return "\n".join(["units lj", "atom_style sphere", "boundary p p p", "comm_modify vel yes",
                      f"newton {NEWTON[model]}", f"read_data {data}"] + model_lines(model) + [
        "neighbor 0.1 bin", "neigh_modify every 1 delay 0 check yes", f"timestep {dt}",
        "fix move all nve/sphere", "fix shear all deform 1 xy erate 0.01 remap v flip yes",
        f"run {warmup}", f"run {steps}"]) + "\n"


def time_per_step(model, data, steps, ranks=1):
    """Seconds per step of `steps` steady-shear steps, LAMMPS's memory report per rank
    (Mbytes) and, on one rank, the peak resident memory (kB)."""
    out = run_deck(timing_deck(model, data, steps), ranks=ranks)
    return loop_times(out)[-1] / steps, memory_mbytes(out), max_rss_kbytes(out)


def times_per_step_together(runs, data):
    """Seconds per step of one-rank runs started at the same time, one per core, so
    that whatever the host does meanwhile slows them alike. `runs` maps each
    model to its number of steps (choose them so the runs last about as long)."""
    with concurrent.futures.ThreadPoolExecutor(len(runs)) as pool:
        futures = {m: pool.submit(time_per_step, m, data, steps, 1) for m, steps in runs.items()}
        return {m: f.result()[0] for m, f in futures.items()}


def median(values):
    return statistics.median(values)


def median_range(values):
    """(median, min, max) of repeated measurements."""
    return median(values), min(values), max(values)


def print_row(row):
    """One result row on the screen, as it is measured."""
    print(", ".join(f"{k} {v:.4g}" if isinstance(v, float) else f"{k} {v}"
                    for k, v in row.items()), flush=True)


def write_results(name, rows, argv, note):
    """bench/results/NAME.csv, headed by the command line, the machine and a note."""
    command = " ".join([f"bench/{os.path.basename(sys.argv[0])}"] + list(argv or sys.argv[1:]))
    write_csv(os.path.join(RESULTS, f"{name}.csv"), rows,
              comment=f"{command}\n{machine()}\n{note}")


def write_csv(path, rows, comment=None):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w", newline="") as f:
        if comment:
            for line in comment.splitlines():
                f.write(f"# {line}\n")
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        for row in rows:
            writer.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in row.items()})
    print(f"wrote {os.path.relpath(path, REPO)}", flush=True)


def wait_for_quiet(poll=5.0, settle=2):
    """Take the benchmark lock (other agents' jobs wait while it exists) and wait
    until no other CPU-heavy process runs, so timings are not void."""
    with open(LOCK, "w") as f:
        f.write(str(os.getpid()))
    heavy = re.compile(r"cc1plus|lmp_|/lmp\b|pytest|ctest|mpirun|make|\bld\b|sphinx")
    quiet_polls = 0
    while quiet_polls < settle:
        ps = subprocess.run(["ps", "-eo", "pid,ppid,pcpu,args"], capture_output=True,
                            text=True).stdout.splitlines()[1:]
        mine = {os.getpid(), os.getppid()}
        busy = [l for l in ps if heavy.search(l) and int(l.split()[0]) not in mine]
        quiet_polls = quiet_polls + 1 if not busy else 0
        if busy:
            print("bench: waiting for other jobs to finish:", busy[0][:100], flush=True)
        time.sleep(poll)


def release_lock():
    if os.path.exists(LOCK):
        os.remove(LOCK)
