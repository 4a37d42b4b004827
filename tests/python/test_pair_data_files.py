"""What write_restart and write_data keep of pair lubcontact's state: restart
files the tangential contact history, data files not, which the first run
from one says in a warning (docs/pair_lubcontact.rst, "restart info")."""

import re

from conftest import BASE_COEFFS, coeff_line, lammps_version, run_deck, sphere_commands

# two touching spheres (overlap 0.01), one sliding past the other: after
# 100 steps the tangential spring is at its Coulomb cap mu_p k_n delta = 40
SLIDING = [dict(x=(0.0, 0.0, 0.0), d=1.0, v=(0.0, 0.1, 0.0)), dict(x=(0.99, 0.0, 0.0), d=1.0)]
WARNING = ("WARNING: pair lubcontact: touching pairs with friction (1) start without "
           "tangential contact history, so their tangential contact forces start from 0: "
           "data files (write_data, read_data) do not hold it, restart files (write_restart, "
           "read_restart) do")
# the largest tangential contact force of a pair, p4 of single() (later LAMMPS,
# 4Feb2025, reduces local values only when told 'inputs local')
TANGENTIAL = ["compute pairs all pair/local p4",
              "compute ft all reduce max c_pairs"
              + (" inputs local" if lammps_version() > 20210929 else ""),
              "thermo_style custom step c_ft", "thermo_modify format float %.10g"]


def tangential_force(screen):
    rows = re.findall(r"^\s*\d+\s+(\S+)\s*$", screen, re.M)
    return float(rows[-1])


def run(tmp_path, lines):
    rc, screen, log = run_deck(lines, tmp_path, timeout=60)
    assert rc == 0 and "ERROR" not in screen, screen[-2000:]
    return screen


def test_restart_files_keep_the_history_data_files_do_not(tmp_path):
    written = run(tmp_path, sphere_commands(SLIDING) + TANGENTIAL + [
        "timestep 0.001", "run 100", "write_restart slide.restart", "write_data slide.data"])
    before = tangential_force(written)
    assert before == 40.0
    # created touching: no history yet, said once at the first run set-up
    assert written.count(WARNING) == 1

    restarted = run(tmp_path, ["read_restart slide.restart"] + TANGENTIAL + ["run 0"])
    assert tangential_force(restarted) == before
    assert WARNING not in restarted

    from_data = run(tmp_path, ["units lj", "atom_style sphere", "atom_modify map array",
                               "comm_modify vel yes", "read_data slide.data",
                               "pair_style lubcontact", coeff_line()] + TANGENTIAL
                    + ["run 0", "timestep 0.001", "run 10"])
    assert tangential_force(from_data) > 0.0    # a history grows again,
    first = re.findall(r"^\s*0\s+(\S+)\s*$", from_data, re.M)
    assert float(first[0]) == 0.0               # from none at the start
    assert from_data.count(WARNING) == 1


def test_no_warning_without_friction_or_contact(tmp_path):
    # frictionless pairs keep no history; pairs apart have none to lose
    frictionless = coeff_line((0.1, 0.001, 0.05, 20000.0, 5714.285714, 0.0, 0.0))
    screen = run(tmp_path, sphere_commands(SLIDING, pair_coeff=frictionless) + ["run 0"])
    assert "tangential contact history" not in screen
    apart = [dict(SLIDING[0]), dict(SLIDING[1], x=(1.02, 0.0, 0.0))]
    screen = run(tmp_path, sphere_commands(apart) + ["run 0"])
    assert "tangential contact history" not in screen


def test_restart_of_another_coefficient_table_is_refused(tmp_path):
    # the pair section records how many coefficients a type pair has; a file
    # whose count differs (another version's table) stops read_restart
    import struct
    run(tmp_path, sphere_commands(SLIDING) + ["run 0", "write_restart slide.restart"])
    path = tmp_path / "slide.restart"
    data = path.read_bytes()
    count, coeffs = struct.pack("i", 7), struct.pack("i", 1) + struct.pack("7d", *BASE_COEFFS)
    assert data.count(count + coeffs) == 1
    path.write_bytes(data.replace(count + coeffs, struct.pack("i", 8) + coeffs))
    rc, screen, _ = run_deck(["read_restart slide.restart"], tmp_path, timeout=60)
    assert rc != 0
    assert ("pair lubcontact: the restart file holds 8 coefficients per type pair, "
            "this build has 7") in " ".join(screen.split())
