"""Shared fixtures: quiet LubContact-enabled LAMMPS instances and small systems."""

import os
import sys

import pytest

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(REPO, "python"))

import lubcontact  # noqa: E402

QUIET = ("-nocite", "-log", "none", "-screen", "none", "-echo", "none")  # a tuple: lammps.lammps inserts into the list it is given
POTENTIALS = os.path.join(REPO, "potentials")
EXAMPLES = os.path.join(REPO, "examples")


def pytest_configure(config):
    config.addinivalue_line("markers", "mpi: needs 2 MPI ranks (run under mpirun -np 2)")
    config.addinivalue_line("markers", "ranks: launches mpirun -np 1, 2, 4 itself (ctest pytest.ranks)")


def pytest_collection_modifyitems(config, items):
    # the MPI tests only mean something with 2 ranks; plain pytest runs skip them
    try:
        from mpi4py import MPI
        nprocs = MPI.COMM_WORLD.Get_size()
    except ImportError:
        nprocs = 1
    if nprocs < 2:
        skip = pytest.mark.skip(reason="needs mpirun -np 2")
        for item in items:
            if "mpi" in item.keywords:
                item.add_marker(skip)


def subprocess_env():
    """Environment for launching mpirun from a test: importing lammps imports
    mpi4py, which makes this process an MPI singleton whose OMPI_*/PMIX_*
    variables would confuse a child mpirun."""
    keep = {"OMPI_ALLOW_RUN_AS_ROOT", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM",
            "OMPI_MCA_rmaps_base_oversubscribe"}
    return {k: v for k, v in os.environ.items()
            if k in keep or not k.startswith(("OMPI_", "PMIX_", "OPAL_", "PRTE_"))}


def new_lammps(comm=None, extra=()):
    """A quiet LAMMPS instance with the LubContact styles."""
    return lubcontact.lammps(cmdargs=list(QUIET) + list(extra), comm=comm)


@pytest.fixture
def lmp():
    instance = new_lammps()
    yield instance
    instance.close()


# ---------------------------------------------------------------------------
# Explicitly placed spheres (two-sphere and few-sphere checks)
# ---------------------------------------------------------------------------

# The paper's base case: eta h_min h_max k_n k_t mu_p k_rep (absolute lengths)
BASE_COEFFS = (0.1, 0.001, 0.05, 20000.0, 20000.0 * 2.0 / 7.0, 0.2, 0.0)


def fmt(value):
    """A float as LAMMPS input text without losing precision."""
    return repr(float(value))


def coeff_line(coeffs=BASE_COEFFS, types="* *"):
    return "pair_coeff " + types + " " + " ".join(fmt(c) for c in coeffs)


def sphere_commands(spheres, pair_style="pair_style lubcontact", pair_coeff=None, box=10.0,
                    newton="on", skin=0.3, ntypes=1, periodic=True, density=1.0, extra=(),
                    comm_vel=True, atom_style="sphere"):
    """Commands building a box with the given spheres and a pair style (no run).

    spheres: sequence of dicts with keys x (3), d, and optional v (3), w (3),
    type (default 1), density.  Atom IDs follow the order of the sequence."""
    if pair_coeff is None:
        pair_coeff = coeff_line()
    cmds = [
        "units lj",
        "atom_style " + atom_style,
        "atom_modify map array",
        "boundary " + ("p p p" if periodic else "f f f"),
        "newton " + newton,
        "comm_modify vel " + ("yes" if comm_vel else "no"),
        f"region box block {-box} {box} {-box} {box} {-box} {box}",
        f"create_box {ntypes} box",
    ]
    for k, s in enumerate(spheres, start=1):
        x = s["x"]
        v = s.get("v", (0.0, 0.0, 0.0))
        w = s.get("w", (0.0, 0.0, 0.0))
        cmds.append(
            f"create_atoms {s.get('type', 1)} single {fmt(x[0])} {fmt(x[1])} {fmt(x[2])} units box")
        if atom_style == "sphere":
            cmds += [
                f"set atom {k} diameter {fmt(s['d'])} density {fmt(s.get('density', density))}",
                f"set atom {k} omega {fmt(w[0])} {fmt(w[1])} {fmt(w[2])}"]
        else:
            cmds.append(f"mass * {fmt(density)}")
        cmds.append(f"set atom {k} vx {fmt(v[0])} vy {fmt(v[1])} vz {fmt(v[2])}")
    cmds += [pair_style]
    cmds += [pair_coeff] if isinstance(pair_coeff, str) else list(pair_coeff)
    cmds += [f"neighbor {skin} bin", "neigh_modify every 1 delay 0 check yes"]
    cmds += list(extra)
    return cmds


def place_spheres(lmp, spheres, **kwargs):
    """Build the system of sphere_commands() in a Python instance."""
    lmp.commands_list(sphere_commands(spheres, **kwargs))


def per_atom(lmp, name):
    """A per-atom array sorted by atom ID (serial instances), as a copy."""
    import numpy as np
    nlocal = lmp.extract_setting("nlocal")
    tag = np.array(lmp.numpy.extract_atom("id")[:nlocal])
    values = np.array(lmp.numpy.extract_atom(name)[:nlocal], dtype=float)
    return values[np.argsort(tag)]


def build_paths():
    """lubcontact-paths.txt of the build under test: library, launcher,
    lammps_version (YYYYMMDD of the LAMMPS built against), lmp (its stock lmp)."""
    build = os.environ.get("LUBCONTACT_BUILD_DIR", os.path.join(REPO, "build"))
    with open(os.path.join(build, "lubcontact-paths.txt")) as f:
        return dict(line.strip().split("=", 1) for line in f if "=" in line)


def launcher():
    """Path of the lmp_lubcontact launcher of the build under test."""
    return build_paths()["launcher"]


def lammps_version():
    """Version (YYYYMMDD) of the LAMMPS the build under test is against."""
    return int(build_paths().get("lammps_version", "20210929"))


def run_deck(deck, workdir, nprocs=1, timeout=120):
    """Run an input deck with the launcher in a child process.

    Debian's LAMMPS is built without LAMMPS_EXCEPTIONS, so an error inside a
    Python instance ends the whole interpreter; decks that should fail run
    here instead.  Returns (returncode, screen output, log text)."""
    import subprocess
    workdir = str(workdir)
    deck_path = os.path.join(workdir, "in.deck")
    log_path = os.path.join(workdir, "log.deck")
    with open(deck_path, "w") as f:
        f.write(deck if isinstance(deck, str) else "\n".join(deck) + "\n")
    cmd = [launcher(), "-nocite", "-in", deck_path, "-log", log_path]
    if nprocs > 1:
        cmd = ["mpirun", "-np", str(nprocs)] + cmd
    proc = subprocess.run(cmd, cwd=workdir, env=subprocess_env(), capture_output=True,
                          text=True, timeout=timeout)
    log = ""
    if os.path.exists(log_path):
        with open(log_path) as f:
            log = f.read()
    return proc.returncode, proc.stdout + proc.stderr, log


# ---------------------------------------------------------------------------
# A small dense bidisperse suspension (packing as in examples/shear/in.shear)
# ---------------------------------------------------------------------------

def pack_suspension(data_path, N=200, phi=0.5, seed=12345, steps=(4000, 2000), comm=None):
    """Pack N spheres (half d_s = 2.4/2.8, half 1.4 d_s) at volume fraction phi
    with a growing soft repulsion in a shrinking triclinic box, and write the
    packing (no coefficients) to data_path.  Returns the box edge L."""
    import math
    ds = 2.4 / 2.8
    dl = 1.4 * ds
    vp = (N / 2) * math.pi / 6 * (ds**3 + dl**3)
    L = (vp / phi)**(1 / 3)
    L0 = (vp / 0.2)**(1 / 3)
    lmp = new_lammps(comm=comm)
    lmp.commands_string(f"""
units           lj
atom_style      sphere
boundary        p p p
comm_modify     vel yes
newton          on
region          box prism 0 {L0!r} 0 {L0!r} 0 {L0!r} 0 0 0
create_box      2 box
create_atoms    1 random {N // 2} {seed} NULL
create_atoms    2 random {N // 2} {seed + 1} NULL
set             type 1 diameter {ds!r}
set             type 2 diameter {dl!r}
set             group all density 1.0
pair_style      soft {dl!r}
pair_coeff      1 1 0.0 {ds!r}
pair_coeff      1 2 0.0 {0.5 * (ds + dl)!r}
pair_coeff      2 2 0.0 {dl!r}
variable        prefactor equal ramp(1.0,200.0)
fix             grow all adapt 1 pair soft a * * v_prefactor
fix             squeeze all deform 1 x final 0 {L!r} y final 0 {L!r} z final 0 {L!r} remap x
fix             drag all viscous 2.0
fix             move all nve/sphere
timestep        0.005
run             {steps[0]}
unfix           squeeze
unfix           grow
run             {steps[1]}
velocity        all set 0 0 0
write_data      {data_path} nocoeff
""")
    L = lmp.extract_box()[1][0] - lmp.extract_box()[0][0]
    lmp.close()
    return L


def shear_commands(data_path, L, gdot=0.1, newton="on", every=1, check="yes", dt=0.001,
                   read=True, params="base", kernel=None):
    """Settings of a sheared run of a packing: Lees-Edwards via fix deform,
    an affine start, fix nve/sphere, pressure (virial) on every thermo line.
    read=False gives only what a restart file does not restore."""
    cmds = []
    if read:
        cmds += ["units lj", "atom_style sphere", "boundary p p p", f"newton {newton}",
                 f"read_data {data_path}",
                 f"velocity all ramp vx 0.0 {gdot * L!r} y 0.0 {L!r} sum no units box",
                 "pair_style lubcontact" + (f" kernel {kernel}" if kernel else ""),
                 f"pair_coeff * * {os.path.join(POTENTIALS, 'ness_sun.lubcontact')} {params}"]
    cmds += [
        "comm_modify vel yes",
        "neighbor 0.1 bin",
        f"neigh_modify every {every} delay 0 check {check}",
        f"timestep {dt}",
        "compute stress all pressure NULL virial",
        f"fix shear all deform 1 xy erate {gdot} remap v flip yes",
        "fix nve all nve/sphere",
        "thermo_style custom step pe c_stress[1] c_stress[2] c_stress[3] c_stress[4] "
        "c_stress[5] c_stress[6]",
        "thermo_modify norm no",
        "thermo 50",
    ]
    return cmds


def read_restart(path):
    """The read_restart command that takes a file's positions as they are, as
    examples/reversal/checkpoint_resume.lmp does: LAMMPS from 23Jun2022 on
    remaps every atom read into the box unless told noremap, a round trip
    through the box's fractional coordinates that moves some by one bit;
    29Sep2021 does not remap by default and knows no noremap."""
    return f"read_restart {path}" + (" noremap" if lammps_version() >= 20220623 else "")


def same_resumed_table(reference, resumed):
    """Whether the text of a resumed run's in.reversal table is the uninterrupted
    run's, byte for byte (against 29Sep2021 and 4Feb2025 alike)."""
    return reference == resumed


def rows_of(path):
    """{first cell: [cells]} of the markdown tables in path."""
    rows = {}
    for line in open(path).read().splitlines():
        if line.startswith("| ") and not line.startswith("|---"):
            cells = [c.strip() for c in line.strip("|").split("|")]
            rows.setdefault(cells[0], []).append(cells)
    return rows
