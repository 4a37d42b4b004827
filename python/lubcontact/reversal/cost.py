"""The core-hour estimate of a scale's Fig. 1 protocol, from the measured cost
of one step of in.cost on one core."""

import os
import re
import time

from .protocol import PROTOCOL_OFF, REST_STILL_TIME, phase_steps, protocol_option, protocol_steps
from .runner import run_deck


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


CPU_USE = re.compile(r"([0-9.]+)% CPU use with")


def cpu_use(log_text):
    """The CPU use (a fraction) LAMMPS reports for the last run of a log: the process's
    CPU time over the loop's wall time, below 1 when other processes share the core."""
    found = CPU_USE.findall(log_text)
    if not found:
        raise ValueError("no '% CPU use' line in the log")
    return float(found[-1]) / 100.0


def measure_cost(settings, outdir, steps=2000, warmup=200):
    """Run in.cost at the scale's N and fastest rate on one core; returns a dict
    with the measurement and the core-hour estimate.  The estimate takes the CPU
    time per step (the loop time times LAMMPS's CPU use), what a core of its own
    would take, so that a shared machine's load does not inflate it; the loop
    time per step and the load average are kept beside it."""
    os.makedirs(outdir, exist_ok=True)
    log = os.path.join(outdir, "log.cost")
    rate = max(settings["rates"])
    run_deck("in.cost", log, ["-var", "N", str(settings["N"]), "-var", "phi", str(settings["phi"]),
                              "-var", "gdot", str(rate), "-var", "dt", str(settings["dt"]),
                              "-var", "steps", str(steps), "-var", "warmup", str(warmup)])
    with open(log) as f:
        text = f.read()
    seconds, procs, nsteps, atoms = loop_time(text)
    use = cpu_use(text)
    per_step = seconds / nsteps
    still = protocol_option(settings, "rest_until_still")
    return dict(N=atoms, procs=procs, steps=nsteps, seconds=seconds, seconds_per_step=per_step,
                cpu_use=use, cpu_seconds_per_step=per_step * use,
                load_average=os.getloadavg()[0],
                gdot=rate, steps_per_realisation={f"{r:g}": protocol_steps(settings, r)
                                                  for r in settings["rates"]},
                steps_per_phase={f"{r:g}": phase_steps(settings, r) for r in settings["rates"]},
                protocol={k: settings.get(k, v) for k, v in PROTOCOL_OFF.items()},
                rest_still_time=settings.get("rest_still_time", REST_STILL_TIME) if still else None,
                realisations=settings["realisations"],
                core_hours=core_hours(settings, per_step * use),
                date=time.strftime("%Y-%m-%d %H:%M"), host=os.uname().nodename)


PHASE_NAMES = dict(fast="fast pre-shear", pre="pre-shear", rest="rest", post="reversed shear")


def phase_text(cost):
    """The steps per phase of one realisation at each rate, one line each (results of
    measure_cost() from before the phases were listed have none: '')."""
    lines = []
    for rate, phases in cost.get("steps_per_phase", {}).items():
        parts = ", ".join(f"{PHASE_NAMES[k]} {n:,}" for k, n in phases.items() if n or k != "fast")
        lines.append(f"  gdot {rate}: {parts}; total {sum(phases.values()):,} steps")
    if cost.get("rest_still_time") is not None:
        lines.append(f"  (rest until still: its measured length at N 5000, time "
                     f"{cost['rest_still_time']:g}, protocol.REST_STILL_TIME)")
    return "\n".join(lines)


def cost_text(cost):
    """The core-hour estimate as a sentence, from a measure_cost() result, and the steps
    per phase."""
    steps = ", ".join(f"{n:.3g} steps at gdot {r}" for r, n in cost["steps_per_realisation"].items())
    phases = phase_text(cost)
    return (f"Paper-scale cost: {cost['steps']} steps of in.cost at N = {cost['N']}, gdot "
            f"{cost['gdot']:g}, on {cost['procs']} core took {cost['seconds']:.2f} s "
            f"({1e3 * cost['seconds_per_step']:.2f} ms per step; measured {cost['date']}"
            + (f", load average {cost['load_average']:.1f}; LAMMPS's CPU use "
               f"{100 * cost['cpu_use']:.0f} %, so {1e3 * cost['cpu_seconds_per_step']:.2f} ms "
               "of CPU time per step, which the estimate takes" if "cpu_use" in cost else "")
            + "). "
            f"One realisation of the protocol is {steps}; "
            f"{cost['realisations']} realisations per rate make about "
            f"{cost['core_hours']:.0f} core-hours (perfect parallel efficiency assumed)."
            + (f"\nSteps per phase of one realisation:\n{phases}" if phases else ""))
