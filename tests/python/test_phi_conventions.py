"""The ways of counting the mixture's volume (lubcontact.reversal.phi_conventions)."""

import pytest

from lubcontact.reversal import phi_conventions as pc


def test_the_sizes_have_the_harmonic_mean_diameter_one():
    assert 2 * pc.SMALL * pc.LARGE / (pc.SMALL + pc.LARGE) == pytest.approx(1.0)
    assert pc.LARGE / pc.SMALL == pytest.approx(1.4)


def test_mixture_by_volume_holds_equal_volumes_of_each_size():
    s = pc.SMALL_SHARE["volume"]
    assert s * pc.SMALL ** 3 == pytest.approx((1 - s) * pc.LARGE ** 3)


def test_counting_each_sphere_s_own_volume_changes_nothing():
    label, ratio = pc.CONVENTIONS[0]
    assert "ours" in label and ratio() == 1.0
    assert pc.true_fraction(0.54, ratio()) == 0.54


def test_counting_every_sphere_at_the_harmonic_mean_undercounts():
    ratio = dict(pc.CONVENTIONS)["every sphere of diameter d (the harmonic mean)"]()
    # 1 / ((0.857^3 + 1.2^3) / 2)
    assert ratio == pytest.approx(1 / ((pc.SMALL ** 3 + pc.LARGE ** 3) / 2))
    assert pc.true_fraction(0.54, ratio) > 0.54


def test_the_two_mixture_mistakes_are_each_other_s_inverse():
    c = dict(pc.CONVENTIONS)
    assert (c["spheres mixed by volume, counted as if by number"]()
            * c["spheres mixed by number, counted as if by volume"]()) == pytest.approx(1.0)


def test_radius_excess_maps_the_reported_fraction_onto_ours():
    excess = pc.radius_excess(0.54, 0.4872)
    assert 0.54 / (1 + excess) ** 3 == pytest.approx(0.4872)
    assert pc.radius_excess(0.5, 0.5) == 0.0


def test_bad_fraction_is_refused_naming_the_option(capsys):
    with pytest.raises(SystemExit):
        pc.main(["--phi", "1.5"])
    assert "--phi 1.5" in capsys.readouterr().err
