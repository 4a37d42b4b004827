"""Bad input stops LAMMPS with a message that names the keyword or
coefficient and what was expected.  The bad values of each argument (of
pair_style, pair_coeff, parameter files) are rows of test_bad_input.py's
table; here are the other mistakes.

Debian's LAMMPS is built without LAMMPS_EXCEPTIONS, so an error ends the
process (test_pair_timestep.py checks that); every deck here runs in a
child lmp_lubcontact and the test reads its screen output."""

import pytest

from conftest import BASE_COEFFS, coeff_line, run_deck, sphere_commands

SPHERES = [dict(x=(0.0, 0.0, 0.0), d=1.0), dict(x=(1.01, 0.0, 0.0), d=1.0)]


def coeffs_with(**changes):
    names = ["eta", "h_min", "h_max", "k_n", "k_t", "mu_p", "k_rep"]
    values = list(BASE_COEFFS)
    for name, value in changes.items():
        values[names.index(name)] = value
    return coeff_line(values)


def error_of(tmp_path, run="run 0", **deck):
    rc, screen, log = run_deck(sphere_commands(SPHERES, **deck) + [run], tmp_path)
    errors = [line for line in screen.splitlines() if "ERROR" in line]
    assert rc != 0, "LAMMPS did not stop:\n" + screen[-1500:]
    assert errors, screen[-1500:]
    return errors[0]


def check(message, *needles):
    for needle in needles:
        assert needle in message, f"{needle!r} not in {message!r}"


# ---- pair_coeff -------------------------------------------------------------


@pytest.mark.parametrize("nvalues", [3, 6, 8])
def test_wrong_number_of_pair_coeff_arguments(tmp_path, nvalues):
    line = "pair_coeff * * " + " ".join(["0.1"] * nvalues)
    check(error_of(tmp_path, pair_coeff=line),
          "pair_coeff (lubcontact)",
          "expected 'I J eta h_min h_max k_n k_t mu_p k_rep' or 'I J file name'",
          f"got {nvalues + 2} arguments")


def test_two_numbers_are_not_a_file_and_set(tmp_path):
    check(error_of(tmp_path, pair_coeff="pair_coeff * * 0.1 0.001"),
          "pair_coeff (lubcontact)", "got 2 numbers (0.1 0.001)",
          "'I J file name' or all 7 coefficients")


def test_type_out_of_range(tmp_path):
    check(error_of(tmp_path, pair_coeff=coeff_line(types="1 3")), "3", "out of bounds")


# ---- init -------------------------------------------------------------------


def test_missing_coefficients(tmp_path):
    check(error_of(tmp_path, pair_coeff=[]), "All pair coeffs are not set")


def test_missing_coefficients_of_one_type(tmp_path):
    spheres = [dict(SPHERES[0]), dict(SPHERES[1], type=2)]
    rc, screen, log = run_deck(
        sphere_commands(spheres, ntypes=2, pair_coeff=coeff_line(types="1 1")) + ["run 0"],
        tmp_path)
    assert rc != 0 and "All pair coeffs are not set" in screen


def test_wrong_atom_style(tmp_path):
    check(error_of(tmp_path, atom_style="atomic"), "pair lubcontact requires atom_style sphere")


def test_missing_ghost_velocities(tmp_path):
    check(error_of(tmp_path, comm_vel=False), "comm_modify vel yes")


def test_h_max_check_does_not_depend_on_the_estimate(tmp_path):
    check(error_of(tmp_path, pair_style="pair_style lubcontact estimate no",
                   pair_coeff=coeffs_with(h_max=0.6)),
          "h_max 0.6 must be smaller than the smallest sphere radius 0.5")


def test_rrespa_levels_are_refused(tmp_path):
    check(error_of(tmp_path, extra=["run_style respa 2 2 inner 1 1.0 1.2 outer 2"]),
          "rRESPA inner/middle/outer")


def test_pair_style_before_the_box_is_explained(tmp_path):
    rc, screen, log = run_deck(["units lj", "atom_style sphere", "pair_style lubcontact"],
                               tmp_path)
    assert rc != 0
    error = [line for line in screen.splitlines() if "ERROR" in line][0]
    check(error, "pair_style lubcontact", "after the simulation box is defined")
