"""The largest-stable-timestep estimate printed at run set-up, the warning
when the timestep exceeds it, the error that stops an unstable run, and how
LAMMPS errors reach Python.

The estimate's physics (docs/pair_lubcontact.rst) is LubContact::stable_timestep()
of lubcontact_timestep.h, held to the documented modes by the unit tests; here
the printed estimate is held to what that function gives for the same
spheres (through the build's lubcontact_stable_timestep), to how it must move
with k_n and h_min, and to what runs past it do."""

import math
import os
import re
import subprocess
import sys

import pytest

from conftest import (REPO, coeff_line, new_lammps, pack_suspension, place_spheres, run_deck,
                      shear_commands, sphere_commands, subprocess_env)

ESTIMATE = re.compile(r"pair lubcontact: estimated largest stable timestep (\S+) "
                      r"\(limited by the (.+) of types (\d+) (\d+) at h_min\); timestep is (\S+)")
WARNING = "exceeds the estimated largest stable timestep"
ACCURACY_WARNING = "accuracy is lost well before stability"
NORMAL = "normal contact spring and squeeze lubrication"


def log_of(tmp_path, spheres, dt, runs=("run 0",), **kwargs):
    path = str(tmp_path / "log.lammps")
    lmp = new_lammps(extra=["-log", path])
    place_spheres(lmp, spheres, extra=[f"timestep {dt!r}"] + list(kwargs.pop("extra", [])),
                  **kwargs)
    for r in runs:
        lmp.command(r)
    lmp.close()
    with open(path) as f:
        return f.read()


def estimates(log):
    return [(float(m.group(1)), m.group(2), int(m.group(3)), int(m.group(4)))
            for m in ESTIMATE.finditer(log)]


def kernel_estimate(sphere_i, sphere_j, coeffs, **settings):
    """(dt, mode) of LubContact::stable_timestep() for two spheres (dicts with
    d and optional density, as sphere_commands takes them)."""
    build = os.environ.get("LUBCONTACT_BUILD_DIR", os.path.join(REPO, "build"))
    masses_radii = []
    for s in (sphere_i, sphere_j):
        masses_radii += [s.get("density", 1.0) * math.pi / 6 * s["d"] ** 3, 0.5 * s["d"]]
    args = [repr(float(v)) for v in masses_radii + list(coeffs)]
    for key, value in settings.items():
        args += [key, value]
    out = subprocess.run([os.path.join(build, "tests", "lubcontact_stable_timestep")] + args,
                         capture_output=True, text=True, check=True).stdout
    dt, mode = out.rstrip("\n").split("\t")
    return float(dt), mode


EQUAL = [dict(x=(0.0, 0.0, 0.0), d=1.0), dict(x=(3.0, 0.0, 0.0), d=1.0)]
KN = 20000.0


def printed(tmp_path, coeffs, spheres=EQUAL, pair_style="pair_style lubcontact", dt=1e-5):
    (found, mode, i, j), = estimates(log_of(tmp_path, spheres, dt, pair_style=pair_style,
                                            pair_coeff=coeff_line(coeffs)))
    assert (i, j) == (1, 1)
    return found, mode


@pytest.mark.parametrize("coeffs,settings", [
    ((0.0, 1e-3, 0.05, KN, 1000.0, 0.2, 0.0), {}),                      # springs only
    ((0.1, 1e-3, 0.05, KN, KN * 2 / 7, 0.2, 0.0), {}),
    ((1.0, 1e-3, 0.05, KN, KN * 2 / 7, 0.2, 0.0), {}),
    ((0.1, 1e-3, 0.05, KN, KN * 2 / 7, 0.2, 1e-3), {}),                 # with repulsion
    ((30.0, 1e-4, 0.05, KN, 50.0, 0.2, 0.0), {}),                       # damping limits
    ((30.0, 1e-4, 0.05, KN, 50.0, 0.2, 0.0), {"lubrication": "squeeze"}),
    ((1.0, 1e-3, 0.05, KN, KN * 2 / 7, 0.2, 0.0), {"gap_scale": "diameter"}),
])
def test_printed_estimate_is_the_kernels(tmp_path, coeffs, settings):
    style = " ".join(["pair_style lubcontact"] + [f"{k} {v}" for k, v in settings.items()])
    spheres = EQUAL if "gap_scale" not in settings else [dict(s, d=1.4) for s in EQUAL]
    dt, mode = printed(tmp_path, coeffs, spheres, style)
    expected, expected_mode = kernel_estimate(*spheres, coeffs, **settings)
    assert dt == pytest.approx(expected, rel=5e-4)    # (printed to 4 digits)
    assert mode == expected_mode


def test_springs_only_estimate_falls_as_one_over_root_k_n(tmp_path):
    # eta = 0: the normal spring's Verlet limit, omega dt < 2 with omega^2 = k_n / m_eff
    dt = {kn: printed(tmp_path, (0.0, 1e-3, 0.05, kn, 100.0, 0.2, 0.0))[0]
          for kn in (KN, 4 * KN)}
    assert dt[4 * KN] == pytest.approx(0.5 * dt[KN], rel=1e-3)
    # and h_min does not enter without damping or repulsion
    assert printed(tmp_path, (0.0, 4e-3, 0.05, KN, 100.0, 0.2, 0.0))[0] == dt[KN]


def test_damping_limited_estimate_grows_with_h_min(tmp_path):
    # a viscous fluid: the squeeze damping, about 1/h_min, sets the step (about
    # 2 m / c), so a wider h_min allows a longer one, by less than h_min grows
    # (the logarithmic terms of the series)
    found = {}
    for h_min in (1e-4, 4e-4):
        found[h_min], mode = printed(tmp_path, (30.0, h_min, 0.05, KN, 50.0, 0.2, 0.0))
        assert mode == NORMAL
    assert 2.0 < found[4e-4] / found[1e-4] < 4.0


def test_estimate_at_the_pairs_h_min_with_gap_scale_diameter(tmp_path):
    # spheres of diameter 1.4: gap_scale diameter puts h_min at 1.4e-3, where
    # the squeeze damping is weaker, so the estimate is that of h_min 1.4e-3
    coeffs = (1.0, 1e-3, 0.05, KN, KN * 2 / 7, 0.2, 0.0)
    spheres = [dict(x=(0.0, 0.0, 0.0), d=1.4), dict(x=(3.0, 0.0, 0.0), d=1.4)]
    found = {scale: printed(tmp_path, coeffs, spheres, f"pair_style lubcontact gap_scale {scale}")
             for scale in ("absolute", "diameter")}
    assert found["diameter"][1] == NORMAL
    wider = coeffs[:1] + (1.4e-3,) + coeffs[2:]
    assert found["diameter"][0] == pytest.approx(printed(tmp_path, wider, spheres)[0], rel=1e-12)
    assert found["diameter"][0] > 1.1 * found["absolute"][0]


def test_warning_when_the_timestep_exceeds_the_estimate(tmp_path):
    first = log_of(tmp_path, EQUAL, 1e-5)
    (dt, *_), = estimates(first)
    assert WARNING not in first
    below = log_of(tmp_path, EQUAL, 0.9 * dt)
    assert WARNING not in below and len(estimates(below)) == 1
    above = log_of(tmp_path, EQUAL, 1.1 * dt)
    assert WARNING in above
    assert (f"timestep {1.1 * dt:.4g} exceeds the estimated largest stable timestep {dt:.4g}"
            in above)


def test_accuracy_warning_above_0_4_of_the_estimate(tmp_path):
    (dt, *_), = estimates(log_of(tmp_path, EQUAL, 1e-5))
    assert ACCURACY_WARNING not in log_of(tmp_path, EQUAL, 0.36 * dt)
    between = log_of(tmp_path, EQUAL, 0.45 * dt)
    assert ACCURACY_WARNING in between and WARNING not in between
    assert f"use at most {0.4 * dt:.4g}" in between
    assert ACCURACY_WARNING not in log_of(tmp_path, EQUAL, 1.1 * dt)    # the stronger one instead


def test_estimate_no_prints_nothing(tmp_path):
    log = log_of(tmp_path, EQUAL, 1.0, pair_style="pair_style lubcontact estimate no")
    assert estimates(log) == [] and WARNING not in log


def test_estimate_is_printed_again_only_when_it_changes(tmp_path):
    log = log_of(tmp_path, EQUAL, 1e-4, runs=("run 0", "run 0", "timestep 2e-4", "run 0"))
    found = estimates(log)
    assert len(found) == 2
    assert found[0][0] == found[1][0]


def test_estimate_covers_mixed_type_pairs_on_the_first_run(tmp_path):
    # type 2 heavy and stiff: the 1-2 pair (coefficients from mixing) limits
    spheres = [dict(x=(0.0, 0.0, 0.0), d=1.0, type=1),
               dict(x=(3.0, 0.0, 0.0), d=1.0, type=2, density=1000.0)]
    c11 = coeff_line((0.0, 1e-3, 0.05, 1000.0, 300.0, 0.2, 0.0), "1 1")
    c22 = coeff_line((0.0, 1e-3, 0.05, 1e6, 3e5, 0.2, 0.0), "2 2")
    c12 = coeff_line((0.0, 1e-3, 0.05, math.sqrt(1e9), math.sqrt(9e7), 0.2, 0.0), "1 2")
    mixed = estimates(log_of(tmp_path, spheres, 1e-4, ntypes=2, pair_coeff=[c11, c22]))
    explicit = estimates(log_of(tmp_path, spheres, 1e-4, ntypes=2, pair_coeff=[c11, c22, c12]))
    assert explicit[0][2:] == (1, 2)
    assert mixed[0] == explicit[0]


# ---------------------------------------------------------------------------
# unstable runs end with an error (run in a child process: see below)
# ---------------------------------------------------------------------------


def assert_stopped_as_unstable(rc, screen):
    assert rc != 0, screen[-1500:]
    errors = [line for line in screen.splitlines() if "ERROR" in line]
    assert errors and "unstable" in errors[0], screen[-1500:]
    assert "pair lubcontact" in errors[0] and "between atoms" in errors[0]
    thermo = [line for line in screen.splitlines() if re.match(r"\s*\d+\s+[-\d.]", line)]
    assert not any("nan" in line.lower() or "inf" in line.lower() for line in thermo)


def test_absurd_timestep_on_two_spheres_stops_as_unstable(tmp_path):
    spheres = [dict(x=(0.0, 0.0, 0.0), d=1.0, v=(0.05, 0.0, 0.0)), dict(x=(1.02, 0.0, 0.0), d=1.0)]
    deck = sphere_commands(spheres) + ["timestep 0.5", "fix 1 all nve/sphere", "thermo 10",
                                       "run 2000"]
    rc, screen, log = run_deck(deck, tmp_path)
    assert WARNING in screen
    assert_stopped_as_unstable(rc, screen)


def test_absurd_timestep_on_a_sheared_packing_stops_as_unstable(tmp_path):
    data = str(tmp_path / "packed.data")
    L = pack_suspension(data, steps=(2000, 1000))
    rc, screen, log = run_deck(shear_commands(data, L, dt=0.05) + ["thermo 1", "run 1000"],
                               tmp_path)
    assert_stopped_as_unstable(rc, screen)


def test_a_sensible_timestep_runs_the_packing(tmp_path):
    data = str(tmp_path / "packed.data")
    L = pack_suspension(data, steps=(2000, 1000))
    rc, screen, log = run_deck(shear_commands(data, L, dt=0.001) + ["run 300"], tmp_path)
    assert rc == 0, screen[-1500:]
    assert WARNING not in screen


def test_lammps_errors_in_python(tmp_path):
    """With LAMMPS_EXCEPTIONS a LAMMPS error raises a Python Exception; Debian's
    build has none, and an error ends the interpreter (so the error tests run
    decks in child processes)."""
    log = str(tmp_path / "log.lammps")
    script = "\n".join([
        "import sys",
        f"sys.path.insert(0, {os.path.join(REPO, 'tests', 'python')!r})",
        "from conftest import new_lammps",
        f"lmp = new_lammps(extra=['-log', {log!r}])",
        "print('HAS_EXCEPTIONS', bool(lmp.has_exceptions), flush=True)",
        "lmp.commands_list(['atom_style sphere', 'region b block 0 5 0 5 0 5', 'create_box 1 b'])",
        "try:",
        "    lmp.command('pair_style lubcontact lubrication half')",
        "except Exception as e:",
        "    print('RAISED', e, flush=True)",
        "print('SURVIVED', flush=True)",
    ])
    proc = subprocess.run([sys.executable, "-c", script], env=subprocess_env(),
                          capture_output=True, text=True, timeout=60)
    out = proc.stdout
    with open(log) as f:
        assert "lubrication must be none, squeeze or full, not half" in f.read()
    if "HAS_EXCEPTIONS True" in out:
        assert "RAISED" in out and "SURVIVED" in out
    else:
        assert "HAS_EXCEPTIONS False" in out
        assert proc.returncode != 0 and "SURVIVED" not in out


@pytest.mark.parametrize("limit,stops", [(None, True), ("0.5", False)])
def test_overlap_beyond_the_limit_stops_the_run(tmp_path, limit, stops):
    # overlap 0.12 of the smaller diameter (1.0): beyond the default 0.1
    spheres = [dict(x=(0.0, 0.0, 0.0), d=1.0), dict(x=(1.2 - 0.12, 0.0, 0.0), d=1.4)]
    style = "pair_style lubcontact" + (f" overlap_limit {limit}" if limit else "")
    rc, screen, log = run_deck(sphere_commands(spheres, pair_style=style) + ["run 0"], tmp_path)
    if stops:
        # at run set-up, before any step: the input's fault, not an instability
        assert rc != 0, screen[-1500:]
        error = [line for line in screen.splitlines() if "ERROR" in line][0]
        assert "overlap between atoms 1 and 2" in error and "gap h = -0.12" in error
        assert "at the set-up of the run at step 0" in error and "unstable" not in error
        assert "overlap_limit = 0.1 of the smaller diameter" in error
    else:
        assert rc == 0, screen[-1500:]


def test_overlap_growing_past_the_limit_during_a_run_stops_it(tmp_path):
    # overlap 0.09 of the diameter, closing at 40: past 0.1 at step 1, a step
    # that tallies nothing (so the x86-64 builds meet it in their lane form)
    spheres = [dict(x=(0.0, 0.0, 0.0), d=1.0, v=(20.0, 0.0, 0.0)),
               dict(x=(0.91, 0.0, 0.0), d=1.0, v=(-20.0, 0.0, 0.0))]
    deck = sphere_commands(spheres) + ["timestep 0.001", "fix 1 all nve/sphere", "run 10"]
    rc, screen, _ = run_deck(deck, tmp_path)
    assert_stopped_as_unstable(rc, screen)
    error = [line for line in screen.splitlines() if "ERROR" in line][0]
    assert "overlap between atoms" in error and "at step 1:" in error, error


def log_of_a_nan_velocity(tmp_path, commands):
    """The log of two spheres whose first velocity Python makes NaN (no LAMMPS
    command makes one) by the given lines of script, which also run; the run
    must stop."""
    log = str(tmp_path / "log.lammps")
    deck = sphere_commands([dict(x=(0.0, 0.0, 0.0), d=1.0), dict(x=(1.01, 0.0, 0.0), d=1.0)])
    script = "\n".join([
        "import sys, math",
        f"sys.path.insert(0, {os.path.join(REPO, 'tests', 'python')!r})",
        "from conftest import new_lammps",
        f"lmp = new_lammps(extra=['-log', {log!r}])",
        f"lmp.commands_list({deck!r})",
    ] + commands + ["print('SURVIVED', flush=True)"])
    proc = subprocess.run([sys.executable, "-c", script], env=subprocess_env(),
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode != 0 and "SURVIVED" not in proc.stdout
    with open(log) as f:
        return f.read()


def test_non_finite_force_during_a_run_stops_it(tmp_path):
    # the velocity made NaN after the forces of step 2 (fix external's
    # callback): the force of step 3, which tallies nothing, is the first to see it
    text = log_of_a_nan_velocity(tmp_path, [
        "def poison(lmp, step, nlocal, tag, x, f):",
        "    if step == 2:",
        "        lmp.numpy.extract_atom('v')[0][0] = math.nan",
        "lmp.commands_list(['timestep 0.001', 'fix 1 all nve/sphere',",
        "                   'fix 2 all external pf/callback 1 1'])",
        "lmp.set_fix_external_callback('2', poison, lmp)",
        "lmp.command('run 10')"])
    assert "pair lubcontact: non-finite force between atoms" in text, text[-1500:]
    assert "at step 3:" in text, text[-700:]


def test_non_finite_force_stops_the_run(tmp_path):
    text = log_of_a_nan_velocity(tmp_path, ["lmp.numpy.extract_atom('v')[0][0] = math.nan",
                                            "lmp.command('run 0')"])
    assert "pair lubcontact: non-finite force between atoms" in text
    # at run set-up: the input (the NaN) is at fault, not the integration
    assert "at the set-up of the run at step 0, before any step: the input, not the " \
        "integration, is at fault" in text
