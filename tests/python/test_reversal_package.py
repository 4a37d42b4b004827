"""The reversal driver as a package: its helpers, its criteria table, and that it installs."""

import pytest

import lubcontact
from lubcontact.reversal import protocol


def test_stokes_number_of_the_decks_units_and_its_inverse():
    # St = rho gdot d^2 / eta_f with rho 1, d 1, eta_f 0.1
    assert protocol.stokes_number(0.003) == 0.03
    assert protocol.stokes_number(0.01, density=2.0, diameter=0.5, viscosity=0.05) == \
        pytest.approx(0.1)
    for st in (0.1, 0.03, 0.0015):
        assert protocol.shear_rate(st) == pytest.approx(st / 10.0, rel=1e-15)
        assert protocol.stokes_number(protocol.shear_rate(st)) == pytest.approx(st, rel=1e-15)


def test_launcher_path_follows_the_build_folder(tmp_path, monkeypatch):
    exe = tmp_path / "lmp_lubcontact"
    exe.write_text("")
    (tmp_path / "lubcontact-paths.txt").write_text(f"library=/x/lib.so\nlauncher={exe}\n")
    monkeypatch.setenv("LUBCONTACT_BUILD_DIR", str(tmp_path))
    assert lubcontact.launcher_path() == str(exe)
