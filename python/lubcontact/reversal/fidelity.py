"""The fidelity study of docs/fidelity.md: which choice of the model, the
protocol or the code moves the reversal transient, and by how much.

    PYTHONPATH=python /usr/bin/python3 -m lubcontact.reversal.fidelity \\
        [--only NAME ...] [--jobs J] [--no-run] [--out DIR]

Each variant is one run of the driver (python3 -m lubcontact.reversal) on the
settings of BASE changed by the variant's own arguments; the driver resumes a
variant whose folder holds finished realisations, so rerunning the study
runs only what is missing.  Then DIR/fidelity.md tabulates the section-7
quantities of every variant (mean and standard error over realisations) and
DIR/fidelity_<group>.png overlays each group's curves after reversal.
"""

import argparse
import os
import subprocess
import sys
from typing import NamedTuple

from .. import compare

# N 400, phi 0.54, St 1e-2 (gdot 0.001) at a uniform rate, 4 realisations
BASE = ["--scale", "quick", "--realisations", "4", "--override", "rates", "0.001",
        "--ramp", "no"]


class Variant(NamedTuple):
    name: str       # its folder under DIR
    label: str
    args: list      # driver arguments after BASE (a later one wins)
    group: str      # the figure it is drawn in, against "default"


def pair_options(words):
    return ["--override", "pair_options", words]


RAMP = ["--ramp", "yes"]    # the Stokes limit after reversal (performance.md section 6)
N2000 = ["--override", "N", "2000", "--override", "post_strain", "0.3"]

VARIANTS = [
    Variant("default", "defaults, St 1e-2", [], "stokes"),
    Variant("st5e-3", "St 5e-3", ["--override", "rates", "0.0005"], "stokes"),
    Variant("stokes", "Stokes limit after reversal (rate ramp)", RAMP, "stokes"),
    Variant("series_paper", "series paper", pair_options("series paper"), "model"),
    Variant("pump_kk", "pump kim/karrila", pair_options("pump kim/karrila"), "model"),
    Variant("centre", "shear_velocity centre", pair_options("shear_velocity centre"), "model"),
    Variant("no_overlap_lub", "lubricate_overlaps no", pair_options("lubricate_overlaps no"),
            "model"),
    Variant("legacy", "legacy_spin_offset yes", pair_options("legacy_spin_offset yes"),
            "legacy"),
    Variant("legacy_st5e-3", "legacy_spin_offset yes, St 5e-3",
            pair_options("legacy_spin_offset yes") + ["--override", "rates", "0.0005"], "legacy"),
    Variant("legacy_stokes", "legacy_spin_offset yes, Stokes limit after reversal",
            pair_options("legacy_spin_offset yes") + RAMP, "legacy"),
    Variant("dt_half", "dt 5e-4", ["--override", "dt", "0.0005"], "protocol"),
    Variant("unbroken", "one unbroken run after reversal (sampling print)",
            ["--override", "sampling", "print"], "protocol"),
    Variant("pre6", "pre-shear strain 6", ["--override", "pre_strain", "6"], "protocol"),
    Variant("n2000", "N 2000, Stokes limit after reversal", RAMP + N2000, "size"),
    Variant("legacy_n2000", "legacy_spin_offset yes, N 2000, Stokes limit after reversal",
            pair_options("legacy_spin_offset yes") + RAMP + N2000, "size"),
    Variant("stock", "LAMMPS's gran/hooke/history + lubricate/poly",
            ["--override", "model", "stock"], "stock"),
]
BY_NAME = {v.name: v for v in VARIANTS}


def driver_command(variant, out, jobs):
    return ([sys.executable, "-m", "lubcontact.reversal"] + BASE + variant.args
            + ["--jobs", str(jobs), "--resume", "--out", os.path.join(out, variant.name)])


def run(variant, out, jobs):
    """Run (or resume) one variant with the driver, its output in out/<name>.log."""
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, variant.name + ".log"), "a") as log:
        subprocess.run(driver_command(variant, out, jobs), check=True, stdout=log,
                       stderr=subprocess.STDOUT, env=dict(os.environ))


def ensemble_dir(out, variant):
    """The folder of the variant's realisations (the driver's gdot_<rate>/), or None."""
    top = os.path.join(out, variant.name)
    if not os.path.isdir(top):
        return None
    found = sorted(d for d in os.listdir(top) if d.startswith("gdot_"))
    return os.path.join(top, found[0]) if found else None


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python3 -m lubcontact.reversal.fidelity",
                                     description=__doc__.split("\n\n")[0])
    parser.add_argument("--only", nargs="+", choices=sorted(BY_NAME), default=None,
                        help="run and report these variants only (default: all)")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--no-run", action="store_true",
                        help="run nothing: report what DIR holds")
    parser.add_argument("--out", default=os.path.join("results", "fidelity"), metavar="DIR")
    args = parser.parse_args(argv)
    chosen = [BY_NAME[n] for n in args.only] if args.only else VARIANTS
    if not args.no_run:
        for variant in chosen:
            print(f"fidelity: {variant.name}: {variant.label}", flush=True)
            run(variant, args.out, args.jobs)
    return 0


if __name__ == "__main__":
    sys.exit(main())
