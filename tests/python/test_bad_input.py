"""Bad input of every style, one table row per case: each deck must stop
through LAMMPS's error path (exit code 1, no signal, no C++ exception, no
hang) with exactly the error text of its row, or, where LAMMPS would only
warn (a row's text made Warns(...)), run to its end and give exactly that
warning, once.

A row is (id, deck, error text); a deck is built by one of the helpers
below from a valid deck with one thing changed.  Another command's rows need
one helper for its valid deck and then one line per row.  An error ends the
process (Debian's LAMMPS has no exceptions; on those of later ones the
launcher exits), so every deck runs in a child process (conftest.run_deck)
with a timeout."""

import collections
import os
import re

import pytest

from conftest import BASE_COEFFS, POTENTIALS, run_deck, sphere_commands

TIMEOUT = 60    # seconds per deck: far above the second each takes
INF = "(a number beyond the range of a double)"

# two unit spheres 0.01 apart (the 1.01 of test_pair_errors.py)
SPHERES = [dict(x=(0.0, 0.0, 0.0), d=1.0), dict(x=(1.01, 0.0, 0.0), d=1.0)]
NAMES = ["eta", "h_min", "h_max", "k_n", "k_t", "mu_p", "k_rep"]

Deck = collections.namedtuple("Deck", "lines files")    # files: name -> text, written first


class Warns(str):
    """The expected text of a row that warns (and runs on) instead of stopping."""


def deck(pair_style="pair_style lubcontact", pair_coeff=None, extra=(), spheres=SPHERES,
         files=None, run="run 0"):
    """The two-sphere deck with a pair style, coefficients and extra commands."""
    lines = sphere_commands(spheres, pair_style=pair_style, pair_coeff=pair_coeff,
                            extra=list(extra)) + [run]
    return Deck(lines, files or {})


def style(args):
    return deck(pair_style="pair_style lubcontact " + args)


def coeff(**changes):
    """pair_coeff * * with some coefficients given as text."""
    words = [repr(float(c)) for c in BASE_COEFFS]
    for name, text in changes.items():
        words[NAMES.index(name)] = text
    return deck(pair_coeff="pair_coeff * * " + " ".join(words))


BASE_LINE = "base 0.1 0.001 0.05 20000.0 5714.285714 0.2 0.0"


def param_file(*lines, name="base", header="# UNITS: lj"):
    """pair_coeff * * bad.lubcontact <name>, the file holding the lines."""
    text = "\n".join((header,) + lines) + "\n"
    return deck(pair_coeff=f"pair_coeff * * bad.lubcontact {name}",
                files={"bad.lubcontact": text})


def micro(args):
    return deck(extra=[f"compute C all lubcontact/micro {args}"])


def stress(args):
    return deck(extra=[f"compute C all lubcontact/stress {args}"])


def drag(args, *before):
    """fix lubcontact/drag with args (the eta of pair lubcontact by default)."""
    return deck(extra=list(before) + [f"fix drag all lubcontact/drag {args}"], run="run 1")


def adapt(name, formula, reset="no", every=1):
    """fix adapt of a coefficient of pair lubcontact, as an equal-style formula, for 3 steps."""
    return deck(extra=[f"variable c equal {formula}",
                       f"fix ad all adapt {every} pair lubcontact {name} * * v_c reset {reset}"],
                run="run 3")


def integrate(fix, pair_style="pair_style lubcontact", coeffs=None):
    """Two runs with the time-integration fix given, of a box stretched along x."""
    return deck(pair_style=pair_style, pair_coeff=coeffs,
                extra=["timestep 1e-4", f"fix I all {fix}",
                       "fix D all deform 1 x erate 0.01 remap v", "run 1"], run="run 1")


SS_WIRING = ["variable tilt equal f_ss[3]", "variable hrate equal f_ss[4]"]
SS_DEFORM = "fix D all deform 1 xy variable v_tilt v_hrate remap v"


def shear_stress(args, *before, deform=SS_DEFORM, triclinic=True, pair=True):
    """fix lubcontact/shear_stress with args, driving fix deform (valid as given);
    pair False: pair_style zero, for the fix's own check of remap (pair
    lubcontact's comes first)."""
    lines = ["change_box all triclinic"] if triclinic else []
    lines += list(before) + ["fix nve all nve/sphere", f"fix ss all lubcontact/shear_stress {args}"]
    lines += SS_WIRING + ([deform] if deform else [])
    if not pair:
        return deck(pair_style="pair_style zero 3.0", pair_coeff="pair_coeff * *", extra=lines,
                    run="run 3")
    return deck(extra=lines, run="run 3")


def with_commands(*commands):
    return deck(extra=list(commands))


@pytest.fixture(autouse=True)
def no_potentials_directory(monkeypatch):
    # a parameter file not found names the directories of LAMMPS_POTENTIALS
    monkeypatch.delenv("LAMMPS_POTENTIALS", raising=False)


def run_case(tmp_path, case_deck, nprocs=1):
    for name, text in case_deck.files.items():
        (tmp_path / name).write_text(text)
    return run_deck(case_deck.lines, tmp_path, nprocs=nprocs, timeout=TIMEOUT)


def remap_error(setting):
    return (f"pair lubcontact needs 'remap v' in fix deform D, not remap {setting}: the "
            "relative velocities across the deforming boundaries need the ghost atoms' "
            "velocities shifted by the box velocity")


PC = "pair_coeff (lubcontact)"
PS = "pair_style lubcontact"
CM = "compute lubcontact/micro"
FD = "fix lubcontact/drag"
FS = "fix lubcontact/shear_stress"
SS_OK = "0.01 tau 0.01 rate0 0.01"
FILE = f"{PC}: file bad.lubcontact"
COLUMNS = "'name eta h_min h_max k_n k_t mu_p k_rep'"
OVERLAP = "a fraction of the smaller diameter"
NO_ROTATION = ("pair lubcontact: fix I ({}) integrates the positions but not the rotations, so "
               "it ignores the torques of the shear and pump lubrication and of the tangential "
               "contacts: use fix nve/sphere (or another sphere integrator) to integrate both")
CHANGED = ("a command has changed it since pair_coeff (fix adapt, or another writer through the "
           "pair style's extract()): keep it in range")

CASES = [
    # ---- pair_style: every keyword's values
    ("style overlap_limit 0", style("overlap_limit 0"),
     f"{PS}: overlap_limit must be in (0, 1] ({OVERLAP}), got 0"),
    ("style overlap_limit -0.1", style("overlap_limit -0.1"),
     f"{PS}: overlap_limit must be in (0, 1] ({OVERLAP}), got -0.1"),
    ("style overlap_limit 1.5", style("overlap_limit 1.5"),
     f"{PS}: overlap_limit must be in (0, 1] ({OVERLAP}), got 1.5"),
    ("style overlap_limit 1e400", style("overlap_limit 1e400"),
     f"{PS}: overlap_limit must be finite and in (0, 1] ({OVERLAP}), got inf {INF}"),
    ("style overlap_limit lots", style("overlap_limit lots"),
     f"{PS}: overlap_limit must be a number, got 'lots'"),
    ("style overlap_limit 0.1.2", style("overlap_limit 0.1.2"),
     f"{PS}: overlap_limit must be a number, got '0.1.2'"),
    ("style overlap_limit nan", style("overlap_limit nan"),
     f"{PS}: overlap_limit must be a number, got 'nan'"),
    ("style lubrication", style("lubrication half"),
     f"{PS}: lubrication must be none, squeeze or full, not half"),
    ("style pump", style("pump kim"), f"{PS}: pump must be seed or kim/karrila, not kim"),
    ("style series", style("series jo"),
     f"{PS}: series must be paper or jeffrey/onishi, not jo"),
    ("style shear_velocity", style("shear_velocity center"),
     f"{PS}: shear_velocity must be surface or centre, not center"),
    ("style gap_scale", style("gap_scale pair"),
     f"{PS}: gap_scale must be absolute or diameter, not pair"),
    ("style lubricate_overlaps", style("lubricate_overlaps 1"),
     f"{PS}: lubricate_overlaps must be yes or no, not 1"),
    ("style legacy_spin_offset", style("legacy_spin_offset on"),
     f"{PS}: legacy_spin_offset must be yes or no, not on"),
    ("style kernel", style("kernel sse"),
     f"{PS}: kernel must be auto, generic or simd, not sse"),
    ("style estimate", style("estimate maybe"), f"{PS}: estimate must be yes or no, not maybe"),
    ("style no value", style("pump seed lubrication"), f"{PS}: keyword lubrication needs a value"),
    ("style unknown", style("squish yes"),
     f"{PS}: unknown keyword squish (expected lubrication, pump, series, shear_velocity, "
     "gap_scale, lubricate_overlaps, legacy_spin_offset, overlap_limit, kernel or estimate)"),

    # ---- pair_coeff on the command line: every coefficient's range, finiteness, number
    ("coeff eta -0.5", coeff(eta="-0.5"), f"{PC}: eta must be >= 0, got -0.5"),
    ("coeff eta 1e400", coeff(eta="1e400"), f"{PC}: eta must be finite and >= 0, got inf {INF}"),
    ("coeff eta thick", coeff(eta="thick"), f"{PC}: eta must be a number, got 'thick'"),
    ("coeff h_min 0", coeff(h_min="0"),
     f"{PC}: h_min must be > 0 (it regularises 1/h), got 0"),
    ("coeff h_min -0.001", coeff(h_min="-0.001"),
     f"{PC}: h_min must be > 0 (it regularises 1/h), got -0.001"),
    ("coeff h_min 1e400", coeff(h_min="1e400"),
     f"{PC}: h_min must be finite and > 0 (it regularises 1/h), got inf {INF}"),
    ("coeff h_max -0.5", coeff(h_max="-0.5"), f"{PC}: h_max must be > 0, got -0.5"),
    ("coeff h_max 1e400", coeff(h_max="1e400"),
     f"{PC}: h_max must be finite and > 0, got inf {INF}"),
    ("coeff h_max below h_min", coeff(h_min="0.05", h_max="0.01"),
     f"{PC}: h_min (0.05) must be smaller than h_max (0.01)"),
    ("coeff h_max = h_min", coeff(h_min="0.02", h_max="0.02"),
     f"{PC}: h_min (0.02) must be smaller than h_max (0.02)"),
    ("coeff k_n 0", coeff(k_n="0"), f"{PC}: k_n must be > 0, got 0"),
    ("coeff k_n -1", coeff(k_n="-1"), f"{PC}: k_n must be > 0, got -1"),
    ("coeff k_n 1e400", coeff(k_n="1e400"), f"{PC}: k_n must be finite and > 0, got inf {INF}"),
    ("coeff k_n inf", coeff(k_n="inf"), f"{PC}: k_n must be a number, got 'inf'"),
    ("coeff k_t -1", coeff(k_t="-1"), f"{PC}: k_t must be >= 0, got -1"),
    ("coeff k_t 1e400", coeff(k_t="1e400"), f"{PC}: k_t must be finite and >= 0, got inf {INF}"),
    ("coeff mu_p -0.2", coeff(mu_p="-0.2"), f"{PC}: mu_p must be >= 0, got -0.2"),
    ("coeff mu_p 1e400", coeff(mu_p="1e400"),
     f"{PC}: mu_p must be finite and >= 0, got inf {INF}"),
    ("coeff k_rep -1e-6", coeff(k_rep="-1e-6"), f"{PC}: k_rep must be >= 0, got -1e-06"),
    ("coeff k_rep -1e400", coeff(k_rep="-1e400"),
     f"{PC}: k_rep must be finite and >= 0, got -inf {INF}"),
    ("coeff k_rep 1e2e", coeff(k_rep="1e2e"), f"{PC}: k_rep must be a number, got '1e2e'"),
    # h_max against the radii, before the neighbour lists use it
    ("coeff h_max 0.6", coeff(h_max="0.6"),
     "pair lubcontact: h_max 0.6 must be smaller than the smallest sphere radius 0.5 (the "
     "lubrication series hold for gaps small against the radius)"),
    ("coeff h_max 1e300", coeff(h_max="1e300"),
     "pair lubcontact: h_max 1e+300 must be smaller than the smallest sphere radius 0.5 (the "
     "lubrication series hold for gaps small against the radius)"),

    # ---- pair_coeff from a parameter file: every malformed line, with file, line and word
    ("file non-numeric", param_file(BASE_LINE.replace("20000.0", "stiff")),
     f"{FILE} line 2: k_n must be a number, got 'stiff'"),
    ("file too short", param_file("base 0.1 0.001 0.05 20000.0 5714.285714",
                                  "other 0.1 0.001 0.05 20000.0 5714.285714 0.2 0.0"),
     f"{FILE} line 2: expected {COLUMNS}, got 6 words (missing: mu_p k_rep)"),
    ("file too short at the end", param_file("base 0.1 0.001"),
     f"{FILE} line 2: expected {COLUMNS}, got 3 words (missing: h_max k_n k_t mu_p k_rep)"),
    ("file too long", param_file(BASE_LINE + " 0.5"),
     f"{FILE} line 2: expected {COLUMNS}, got 9 words (extra word '0.5')"),
    ("file name only", param_file("", "# a comment", "lonely"),
     f"{FILE} line 4: expected {COLUMNS}, got 1 word (missing: eta h_min h_max k_n k_t mu_p "
     "k_rep)"),
    ("file duplicate set", param_file(BASE_LINE, "# again", BASE_LINE.replace("0.2", "0.5")),
     f"{FILE} line 4: parameter set base is defined twice (first on line 2)"),
    ("file bad line of another set", param_file(BASE_LINE, "other 0.1 0.001 0.05 x 1 0.2 0"),
     f"{FILE} line 3: k_n must be a number, got 'x'"),
    ("file k_n 1e400", param_file(BASE_LINE.replace("20000.0", "1e400")),
     f"{FILE} line 2: k_n must be finite and > 0, got inf {INF}"),
    ("file h_min -0.001", param_file("# sets", BASE_LINE.replace("0.001", "-0.001")),
     f"{FILE} line 3: h_min must be > 0 (it regularises 1/h), got -0.001"),
    ("file h_max below h_min", param_file(BASE_LINE.replace("0.05", "0.0005")),
     f"{FILE} line 2: h_min (0.001) must be smaller than h_max (0.0005)"),
    ("file mu_p nan", param_file(BASE_LINE.replace("0.2", "nan")),
     f"{FILE} line 2: mu_p must be a number, got 'nan'"),
    ("file units", param_file(BASE_LINE, header="# UNITS: metal"),
     f"{PC}: parameter file bad.lubcontact is for units metal, but units lj are in use"),
    ("file no such set", param_file(BASE_LINE, name="hmin_7"),
     f"{PC}: no parameter set named hmin_7 in file bad.lubcontact"),
    ("file missing", deck(pair_coeff="pair_coeff * * nosuch.lubcontact base"),
     f"{PC}: cannot find parameter file nosuch.lubcontact (looked for as given; "
     "LAMMPS_POTENTIALS, whose directories are looked in next, is not set)"),

    # ---- compute lubcontact/micro
    ("micro fc_min -1", micro("fc_min -1"), f"{CM}: fc_min must be >= 0, got -1"),
    ("micro fc_min 1e400", micro("fc_min 1e400"),
     f"{CM}: fc_min must be finite and >= 0, got inf {INF}"),
    ("micro fc_min abc", micro("fc_min abc"), f"{CM}: fc_min must be a number, got 'abc'"),
    ("micro pdf h_lo -1e400", micro("pdf -1e400 0.05 10"),
     f"{CM}: pdf h_lo must be finite, got -inf {INF}"),
    ("micro pdf h_hi 1e400", micro("pdf 0 1e400 10"),
     f"{CM}: pdf h_hi must be finite, got inf {INF}"),
    ("micro pdf width overflows", micro("pdf -1e308 1e308 10"),
     f"{CM}: pdf h_hi - h_lo must be finite and > 0, got inf {INF}"),
    ("micro pdf h_hi below h_lo", micro("pdf 0.05 0.01 10"),
     f"{CM}: pdf h_hi (0.01) must be larger than h_lo (0.05)"),
    ("micro pdf h_hi = h_lo", micro("pdf 0.02 0.02 10"),
     f"{CM}: pdf h_hi (0.02) must be larger than h_lo (0.02)"),
    ("micro pdf h_lo word", micro("pdf low 0.05 10"),
     f"{CM}: pdf h_lo must be a number, got 'low'"),
    ("micro pdf nbins 0", micro("pdf 0 0.05 0"),
     f"{CM}: pdf nbins must be an integer in [1, 2147483647], got 0"),
    ("micro pdf nbins -3", micro("pdf 0 0.05 -3"),
     f"{CM}: pdf nbins must be an integer in [1, 2147483647], got -3"),
    ("micro pdf nbins 2.5", micro("pdf 0 0.05 2.5"),
     f"{CM}: pdf nbins must be an integer in [1, 2147483647], got 2.5"),
    ("micro pdf nbins 1e10", micro("pdf 0 0.05 1e10"),
     f"{CM}: pdf nbins must be an integer in [1, 2147483647], got 10000000000"),
    ("micro pdf nbins 1e400", micro("pdf 0 0.05 1e400"),
     f"{CM}: pdf nbins must be finite and an integer in [1, 2147483647], got inf {INF}"),
    ("micro pdf too few", micro("pdf 0 0.05"), f"{CM}: keyword pdf needs h_lo h_hi nbins"),
    ("micro fc_min no value", micro("fc_min"), f"{CM}: keyword fc_min needs a force value"),
    ("micro unknown", micro("foo 1"),
     f"{CM}: unknown keyword foo (expected fc_min, stress_min or pdf)"),
    ("micro stress_min -1", micro("stress_min -1"), f"{CM}: stress_min must be >= 0, got -1"),
    ("micro stress_min abc", micro("stress_min abc"),
     f"{CM}: stress_min must be a number, got 'abc'"),
    ("micro stress_min no value", micro("stress_min"),
     f"{CM}: keyword stress_min needs a stress value or v_name"),
    ("micro stress_min no variable", micro("stress_min v_nosuch"),
     f"{CM}: variable nosuch of keyword stress_min does not exist"),
    ("micro stress_min atom variable",
     with_commands("variable s atom 1e-6", "compute M all lubcontact/micro stress_min v_s",
                   "thermo_style custom step c_M[1]"),
     f"{CM}: variable s of keyword stress_min must be equal-style"),
    ("micro stress_min variable negative",
     with_commands("variable s equal -1e-6", "compute M all lubcontact/micro stress_min v_s",
                   "thermo_style custom step c_M[1]"),
     f"{CM}: stress_min (variable s) must be >= 0, got -1e-06"),

    # ---- compute lubcontact/stress
    ("stress kinetic maybe", stress("kinetic maybe"),
     "compute lubcontact/stress: kinetic must be yes or no, not maybe"),
    ("stress kinetic no value", stress("kinetic"),
     "compute lubcontact/stress: keyword kinetic needs yes or no"),
    ("stress unknown", stress("foo yes"),
     "compute lubcontact/stress: unknown keyword foo (expected kinetic)"),

    # ---- fix lubcontact/drag
    ("drag eta -1", drag("eta -1"),
     f"{FD}: eta must be > 0 (or 'pair' for pair lubcontact's), got -1"),
    ("drag eta 0", drag("eta 0"), f"{FD}: eta must be > 0 (or 'pair' for pair lubcontact's), got 0"),
    ("drag eta 1e400", drag("eta 1e400"),
     f"{FD}: eta must be finite and > 0 (or 'pair' for pair lubcontact's), got inf {INF}"),
    ("drag eta thick", drag("eta thick"), f"{FD}: eta must be a number, got 'thick'"),
    ("drag scale -0.5", drag("scale -0.5"), f"{FD}: scale must be >= 0 (or v_name), got -0.5"),
    ("drag scale 1e999", drag("scale 1e999"),
     f"{FD}: scale must be finite and >= 0 (or v_name), got inf {INF}"),
    ("drag scale lots", drag("scale lots"), f"{FD}: scale must be a number, got 'lots'"),
    ("drag scale v_missing", drag("scale v_missing"),
     f"{FD}: variable missing (keyword scale) does not exist"),
    ("drag scale atom variable", drag("scale v_s", "variable s atom 1.0"),
     f"{FD}: variable s (keyword scale) must be equal-style"),
    ("drag scale variable -1", drag("scale v_s", "variable s equal -1"),
     f"{FD}: scale (variable s) must be >= 0, got -1"),
    ("drag rotation maybe", drag("rotation maybe"), f"{FD}: rotation must be yes or no, not maybe"),
    ("drag origin middle", drag("origin middle"), f"{FD}: origin must be lower or center, not middle"),
    ("drag no value", drag("eta 0.1 origin"), f"{FD}: keyword origin needs a value"),
    ("drag unknown", drag("drag 2"),
     f"{FD}: unknown keyword drag (expected eta, scale, rotation or origin)"),

    # ---- during a run: fix adapt drives a coefficient out of its range
    ("adapt k_n negative", adapt("k_n", "20000-30000*step"),
     f"pair lubcontact: at step 1, type pair 1 1: k_n must be > 0, got -10000; {CHANGED}"),
    ("adapt h_min to h_max", adapt("h_min", "0.001+0.049*step"),
     f"pair lubcontact: at step 1, type pair 1 1: h_min (0.05) must be smaller than h_max "
     f"(0.05); {CHANGED}"),
    ("adapt mu_p negative", adapt("mu_p", "0.25-0.25*step", reset="yes", every=2),
     f"pair lubcontact: at step 2, type pair 1 1: mu_p must be >= 0, got -0.25; {CHANGED}"),

    # ---- time integration that ignores the torques
    ("fix nve", integrate("nve"), Warns(NO_ROTATION.format("nve"))),
    ("fix nvt/sllod", integrate("nvt/sllod temp 1.0 1.0 0.1"),
     Warns(NO_ROTATION.format("nvt/sllod"))),
    ("fix nve/limit, friction only", integrate("nve/limit 0.01", "pair_style lubcontact "
                                               "lubrication squeeze"),
     Warns(NO_ROTATION.format("nve/limit"))),

    # ---- fix lubcontact/shear_stress
    ("shear_stress no target", deck(extra=["fix ss all lubcontact/shear_stress"]),
     f"{FS}: expected 'fix ID group lubcontact/shear_stress target keyword value ...' "
     "(target: a number or v_name)"),
    ("shear_stress target 1e400", shear_stress("1e400 tau 0.01 rate0 0.01"),
     f"{FS}: target must be finite (or v_name), got inf {INF}"),
    ("shear_stress target soft", shear_stress("soft tau 0.01 rate0 0.01"),
     f"{FS}: target must be a number, got 'soft'"),
    ("shear_stress target variable inf", shear_stress("v_t tau 0.01 rate0 0.01",
                                                      "variable t equal 1e300*1e300"),
     f"{FS}: target (variable t) must be finite, got inf {INF}"),
    ("shear_stress target variable missing", shear_stress("v_none tau 0.01 rate0 0.01"),
     f"{FS}: variable none (the target) does not exist"),
    ("shear_stress target atom variable", shear_stress("v_t tau 0.01 rate0 0.01",
                                                       "variable t atom 1.0"),
     f"{FS}: variable t (the target) must be equal-style"),
    ("shear_stress no tau", shear_stress("0.01 rate0 0.01"),
     f"{FS}: keyword tau (the controller's time constant) is required"),
    ("shear_stress tau 0", shear_stress("0.01 tau 0 rate0 0.01"),
     f"{FS}: tau must be > 0 (a time), got 0"),
    ("shear_stress tau below dt", shear_stress("0.01 tau 0.002 rate0 0.01"),
     f"{FS}: tau 0.002 is below the timestep 0.005: each correction would overshoot (and "
     "diverge for tau <= dt/2); raise tau to at least the timestep (10 or more timesteps "
     "held the stress, docs/fix_lubcontact_shear_stress.rst)"),
    ("shear_stress no rate0 nor eta", shear_stress("0.01 tau 0.01"),
     f"{FS}: with rate0 0 (the default) the first step has no viscosity to go by: give rate0 "
     "(a non-zero starting rate) or eta (the expected sigma/rate)"),
    ("shear_stress eta -1", shear_stress(SS_OK + " eta -1"), f"{FS}: eta must be > 0, got -1"),
    ("shear_stress rate0 above rate_max", shear_stress("0.01 tau 0.01 rate0 2 rate_max 1"),
     f"{FS}: rate0 2 exceeds rate_max 1"),
    ("shear_stress component xx", shear_stress(SS_OK + " component xx"),
     f"{FS}: component must be a shear (tilt) component, xy, xz or yz, not xx"),
    ("shear_stress affine maybe", shear_stress(SS_OK + " affine maybe"),
     f"{FS}: affine must be yes or no, not maybe"),
    ("shear_stress unknown", shear_stress(SS_OK + " gain 2"),
     f"{FS}: unknown keyword gain (expected component, tau, rate0, eta, eta_min, rate_max or "
     "affine)"),
    ("shear_stress no value", shear_stress(SS_OK + " tau"), f"{FS}: keyword tau needs a value"),
    ("shear_stress orthogonal box", shear_stress(SS_OK, triclinic=False, deform=None),
     f"{FS}: the box must be triclinic (region prism, or change_box all triclinic): the shear "
     "is a change of its xy tilt"),
    ("shear_stress no fix deform", shear_stress(SS_OK, deform=None),
     f"{FS}: no fix deform: the rate is applied by 'fix deform 1 xy variable v_tilt v_hrate "
     "remap v' with 'variable tilt equal f_ss[3]' and 'variable hrate equal f_ss[4]'"),
    ("shear_stress remap x", shear_stress(SS_OK + " eta_min 0.1", pair=False,
                                            deform=SS_DEFORM.replace("remap v", "remap x")),
     f"{FS}: fix deform must use 'remap v' (not remap x or none): the shear reaches the spheres "
     "through the ghost atoms' velocities across the sheared boundary"),
    ("shear_stress deform not wired", shear_stress(SS_OK + " eta 1",
                                                   deform="fix D all deform 1 xy erate 0.02 remap v"),
     f"{FS}: fix deform does not take its xy tilt from this fix (at step 2 the tilt is "
     "0.0019999999999988916 where 0.001 was expected, its rate 0.2 where 0.3 was given): use 'fix deform 1 xy variable v_tilt v_hrate remap v' with 'variable tilt "
     "equal f_ss[3]' and 'variable hrate equal f_ss[4]', and no 'run ... start/stop'"),

    # ---- at run set-up
    ("deform remap x", with_commands("fix D all deform 1 x erate 0.01 remap x"),
     remap_error("x")),
    ("deform default remap", with_commands("fix D all deform 1 x scale 1.01"),
     remap_error("x")),
    ("deform remap none", with_commands("fix D all deform 1 x erate 0.01 remap none"),
     remap_error("none")),
    ("initial overlap", deck(spheres=[dict(x=(0.0, 0.0, 0.0), d=1.0),
                                      dict(x=(0.88, 0.0, 0.0), d=1.0)]),
     "pair lubcontact: overlap between atoms 1 and 2 (gap h = -0.12) at the set-up of the run "
     "at step 0, before any step: the input, not the integration, is at fault: the spheres "
     "overlap by more than overlap_limit = 0.1 of the smaller diameter; move them apart, make "
     "them smaller or raise overlap_limit"),
]

# a sample also run on 2 ranks, of each kind of error there is
ON_TWO_RANKS = ["coeff k_n 1e400", "file non-numeric", "file too short", "file duplicate set",
                "micro pdf h_lo -1e400", "deform remap x", "initial overlap", "drag eta 1e400",
                "drag scale variable -1", "adapt k_n negative", "shear_stress no fix deform",
                "shear_stress tau below dt"]

ERROR_LINE = re.compile(r"^ERROR(?: on proc \d+)?: (.*) \([^()]*:\d+\)$")
WARNING_LINE = re.compile(r"^WARNING: (.*) \([^()]*:\d+\)$")


def error_of(tmp_path, case_deck, nprocs=1):
    """The deck's one error text; asserts it stopped through LAMMPS's error path."""
    rc, screen, log = run_case(tmp_path, case_deck, nprocs)
    # exit(1) after error->all, MPI_Abort(1) after error->one; a signal or an
    # escaped C++ exception (std::terminate, abort) gives another code
    assert rc == 1, f"exit code {rc}:\n{screen[-2000:]}"
    for crash in ("terminate called", "Signal:", "Segmentation", "Aborted"):
        assert crash not in screen, screen[-2000:]
    errors = {m.group(1) for m in map(ERROR_LINE.match, screen.splitlines()) if m}
    assert len(errors) == 1, screen[-2000:]
    return errors.pop()


def warnings_of(tmp_path, case_deck):
    """The deck's warning texts; asserts it ran to its end."""
    rc, screen, log = run_case(tmp_path, case_deck)
    assert rc == 0 and "ERROR" not in screen, screen[-2000:]
    return [m.group(1) for m in map(WARNING_LINE.match, screen.splitlines()) if m]


@pytest.mark.parametrize("case_deck, text", [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_bad_input_stops_with_its_message(tmp_path, case_deck, text):
    if isinstance(text, Warns):
        assert warnings_of(tmp_path, case_deck).count(text) == 1
    else:
        assert error_of(tmp_path, case_deck) == text


@pytest.mark.parametrize("case_deck", [
    integrate("nve/sphere"),
    integrate("nvt/sphere temp 1.0 1.0 0.1"),
    integrate("move linear 0.0 0.0 0.0"),    # prescribed motion: no torque matters
    # nothing makes a torque: no shear lubrication (squeeze only) and no friction
    integrate("nve", "pair_style lubcontact lubrication squeeze",
              "pair_coeff * * 0.1 0.001 0.05 20000.0 5714.285714 0.0 0.0"),
    integrate("nve", "pair_style lubcontact lubrication none",
              "pair_coeff * * 0.1 0.001 0.05 20000.0 0.0 0.2 0.0"),
], ids=["nve/sphere", "nvt/sphere", "move", "squeeze frictionless", "no tangential spring"])
def test_no_rotation_warning_where_rotations_are_integrated_or_torque_free(tmp_path, case_deck):
    assert not [w for w in warnings_of(tmp_path, case_deck) if "not the rotations" in w]


@pytest.mark.ranks
@pytest.mark.parametrize("case_deck, text", [c[1:] for c in CASES if c[0] in ON_TWO_RANKS],
                         ids=[c[0] for c in CASES if c[0] in ON_TWO_RANKS])
def test_bad_input_on_two_ranks(tmp_path, case_deck, text):
    assert error_of(tmp_path, case_deck, nprocs=2) == text


def test_the_table():
    ids = [c[0] for c in CASES]
    assert len(set(ids)) == len(ids)
    assert set(ON_TWO_RANKS) <= set(ids)


def test_the_valid_decks_run(tmp_path):
    # each helper's deck, unchanged, runs: the rows differ from it by their error only
    base_file = param_file(BASE_LINE)
    for case_deck in (deck(), base_file, micro("fc_min 0.5 pdf 0 0.05 5"), stress("kinetic yes"),
                      drag("eta 0.1 scale v_s rotation no origin center", "variable s equal 2"),
                      with_commands("fix D all deform 1 x erate 0.01 remap v"),
                      shear_stress("v_t tau 0.01 rate0 0.01 eta 0.5 eta_min 0.01 rate_max 1 "
                                   "component xy affine no", "variable t equal 0.01*step"),
                      deck(pair_coeff=f"pair_coeff * * "
                                      f"{os.path.join(POTENTIALS, 'ness_sun.lubcontact')} base")):
        rc, screen, log = run_case(tmp_path, case_deck)
        assert rc == 0 and "ERROR" not in screen, screen[-2000:]
