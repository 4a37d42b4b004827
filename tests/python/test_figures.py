"""The figures of the shear-reversal driver (lubcontact.reversal.figures), drawn
from synthetic tables."""

import os
import re

import matplotlib
import numpy as np
import pytest
from matplotlib.collections import PolyCollection
from matplotlib.colors import to_rgba

from conftest import EXAMPLES
from lubcontact.reversal import figures

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def deck_columns():
    text = open(os.path.join(EXAMPLES, "reversal", "in.reversal")).read()
    return text.split('print "# phase strain ')[1].split('"')[0].split()


def table(seed=0, no_contacts_in_rest=True):
    """A table with every column of the deck: pre-shear, rest and reversed phases;
    Zc 0 over the rest (no contacts) when no_contacts_in_rest."""
    rng = np.random.default_rng(seed)
    phase = np.array([1] * 6 + [2] * 4 + [3] * 8, dtype=float)
    strain = np.concatenate([np.linspace(0.25, 1.5, 6), np.linspace(0.125, 0.5, 4),
                             np.logspace(-5, 0, 8)])
    out = {"phase": phase, "strain": strain}
    for column in deck_columns():
        out[column] = 1.0 + rng.random(len(phase))
    if no_contacts_in_rest:
        out["Zc"][phase == 2] = 0.0
        out["Ac_xy"][phase == 2] = 0.0        # what compute lubcontact/micro writes there
    return out


def sources(keys=("a", "b"), runs=2):
    settings = dict(pre_strain=1.5, rest_strain=0.5)
    out = {}
    for k, key in enumerate(keys):
        tables = [table(10 * k + r) for r in range(runs)]
        mean = {c: np.mean([t[c] for t in tables], axis=0) for c in tables[0]}
        centres = np.linspace(-0.0015, 0.0495, 52)
        density = np.exp(-centres / 0.01)
        density[0] = 0.0                         # an empty bin
        pdf = {m: (centres, density * (j + 1), 0.1 * np.ones(52))
               for j, m in enumerate(("steady", "rest", "reversed"))}
        out[key] = dict(table=mean, settings=settings, label=f"case {key}", runs=tables, pdf=pdf)
    out["base"] = dict(out[keys[-1]])
    return out


def all_panels():
    """Every panel table the driver draws, with the sources and order to draw it."""
    src = sources()
    fig3 = sources(("c", "d"))
    out = [(name, axes, src, ["a", "b"]) for name, axes in figures.FIG1_PANELS]
    out += [(name, axes, fig3, ["c", "d"]) for name, axes in figures.fig3_panels(["c", "d"])]
    for f in ("2a", "2b", "2c"):
        out += [(name, axes, src, ["a", "b"]) for name, axes in figures.sweep_panels(f, ["a", "b"])]
    return out


def drawn(axes, src, order, render=False):
    fig = figures.make_figure(axes, src, order)
    if render:                                   # lay out (legend positions)
        fig.canvas.draw()
    return fig


def data_lines(fig):
    """(axes, line) of every labelled curve of a figure (not the reversal marker)."""
    return [(ax, ln) for ax in fig.axes for ln in ax.get_lines()
            if not ln.get_label().startswith("_")]


def test_ac12_is_nan_where_there_are_no_contacts():
    src = sources()
    name, axes = [p for p in figures.FIG1_PANELS if p[0] == "figA1_Z_Ac.png"][0]
    fig = drawn(axes, src, ["a", "b"])
    ac = [ln for _, ln in data_lines(fig) if ln.get_label() == "A_c,12"]
    assert len(ac) == 2
    t = ac[0].get_xdata()
    rest = (t > -0.5) & (t <= 0.0)               # the rest: Zc 0 in every realisation
    y = np.asarray(ac[0].get_ydata(), dtype=float)
    assert rest.sum() == 4 and np.all(np.isnan(y[rest]))
    assert np.all(np.isfinite(y[~rest]))
    plt.close(fig)


def test_ac12_ensemble_counts_only_realisations_with_contacts():
    a, b = table(1), table(2)
    b["Zc"][0] = 0.0                             # b has no contacts at the first point
    b["Ac_xy"][0] = 0.0
    mean, se = figures.ensemble_column(dict(table=a, runs=[a, b]), "Ac_xy")
    assert mean[0] == pytest.approx(a["Ac_xy"][0])
    assert np.isnan(se[0])                       # one realisation: no spread
    w = np.array([a["Zc"][1], b["Zc"][1]])
    assert mean[1] == pytest.approx((w * [a["Ac_xy"][1], b["Ac_xy"][1]]).sum() / w.sum())
    assert np.all(np.isnan(mean[a["phase"] == 2]))
    # the mean table alone (no realisations): nan where its Zc is 0
    mean, se = figures.ensemble_column(dict(table=a), "Ac_xy")
    assert se is None and np.all(np.isnan(mean[a["phase"] == 2]))
    assert np.all(np.isfinite(mean[a["phase"] != 2]))


def test_pdf_axes_are_log_scaled():
    src = sources()
    for axes in ([dict(kind="pdf", src="base")], [dict(kind="pdf", src="a", title="a")]):
        fig = drawn(axes, src, ["a", "b"])
        ax = fig.axes[0]
        # log density; h on a symmetric log axis that keeps the contacts (h < 0)
        assert ax.get_xscale() == "symlog" and ax.get_yscale() == "log"
        lines = data_lines(fig)
        assert [ln.get_label() for _, ln in lines] == ["steady", "rest", "reversed"]
        for _, ln in lines:
            assert np.min(ln.get_xdata()) < 0 < np.max(ln.get_xdata())
            y = np.asarray(ln.get_ydata(), dtype=float)
            assert np.isnan(y[0]) and np.all(y[1:] > 0)      # the empty bin is a gap
            assert 0 < ax.get_ylim()[0] <= np.nanmin(y)        # no band sets the range
        plt.close(fig)


def test_every_panel_carries_a_letter():
    for name, axes, src, order in all_panels():
        fig = drawn(axes, src, order)
        letters = [ax.get_title(loc="left") for ax in fig.axes if ax.get_title(loc="left")]
        assert len(letters) == len(axes), name
        assert all(re.match(r"^\([a-z]\)'?( |$)", text) for text in letters), (name, letters)
        plt.close(fig)


def test_fig1_letters_follow_the_paper():
    titles = {name: [spec.get("letter") for spec in axes] for name, axes in figures.FIG1_PANELS}
    assert titles["fig1a_stress.png"] == ["(a)", "(a) inset"]
    assert titles["fig1b_lubrication.png"] == ["(b)", "(b) inset"]
    assert titles["fig1c_microstructure.png"] == ["(c)", "(c) inset"]
    fig3 = [spec["letter"] for spec in figures.fig3_panels(["c", "d"])[0][1]]
    assert fig3[0] == "(a)" and fig3[3] == "(b)"


def test_one_colour_one_meaning_in_every_panel():
    for name, axes, src, order in all_panels():
        fig = drawn(axes, src, order)
        seen, styles = {}, {}
        for ax, ln in data_lines(fig):
            key = (to_rgba(ln.get_color()), ln.get_linestyle())
            label = ln.get_label()
            # the same curve has the same colour and style in every panel ...
            assert seen.setdefault(label, key) == key, (name, label)
            # ... and no two curves of an axes and its twin look alike
            pair = [a for a in fig.axes if a.bbox.bounds == ax.bbox.bounds]
            twin = styles.setdefault(tuple(id(a) for a in pair), {})
            assert twin.setdefault(key, label) == label, (name, label, twin[key])
        plt.close(fig)


def test_fig1a_quantity_colours_and_the_rates():
    src = sources()
    name, axes = figures.FIG1_PANELS[0]
    fig = drawn(axes, src, ["a", "b"])
    colour = {(ln.get_label()): to_rgba(ln.get_color()) for _, ln in data_lines(fig)}
    # a contribution's sigma and P share a colour; the rates share sigma's, in two styles
    assert colour["sigma^c"] == colour["P^c"] != colour["sigma^l"] == colour["P^l"]
    assert colour["sigma, case a"] == colour["sigma, case b"] == colour["sigma"] == colour["P"]
    style = {ln.get_label(): ln.get_linestyle() for _, ln in data_lines(fig)}
    assert style["sigma, case b"] == style["sigma"] == "-" != style["sigma, case a"]
    plt.close(fig)


def test_sweep_cases_keep_their_colour_in_both_panels():
    src = sources(("a", "b", "c"))
    (_, axes), = figures.sweep_panels("2b", ["a", "b", "c"])
    fig = drawn(axes, src, ["a", "b", "c"])
    by_axes = [[(ln.get_label(), to_rgba(ln.get_color())) for ln in ax.get_lines()
                if not ln.get_label().startswith("_")] for ax in fig.axes]
    assert by_axes[0] == by_axes[1]
    assert len({c for _, c in by_axes[0]}) == 3
    plt.close(fig)


def test_se_bands_from_two_realisations_only():
    for runs in (2, 1):
        src = sources(runs=runs)
        for name, axes in figures.FIG1_PANELS[:4]:
            fig = drawn(axes, src, ["a", "b"])
            for ax in fig.axes:
                bands = [c for c in ax.collections if isinstance(c, PolyCollection)]
                curves = [ln for ln in ax.get_lines() if not ln.get_label().startswith("_")]
                assert len(bands) == (len(curves) if runs == 2 else 0), (name, runs)
            plt.close(fig)


def test_se_band_is_mean_plus_minus_standard_error():
    src = sources()
    a, b = src["a"]["runs"]
    (_, xs, ys, se), = figures.line_bands(src, ["a"], "rev", ("a", "Zc", None, "Z_c", "-"))
    rev = a["phase"] == 3
    np.testing.assert_allclose(ys, (a["Zc"][rev] + b["Zc"][rev]) / 2)
    np.testing.assert_allclose(se, np.abs(a["Zc"][rev] - b["Zc"][rev]) / 2)


def test_legends_are_off_the_curves():
    drawn_here = ("fig1a_stress.png", "figA1_Z_Ac.png", "fig3_stabilised.png", "fig2a_hmin.png")
    for name, axes, src, order in [p for p in all_panels() if p[0] in drawn_here]:
        fig = drawn(axes, src, order, render=True)
        renderer = fig.canvas.get_renderer()
        for ax in fig.axes:
            legend = ax.get_legend()
            if legend is None:
                continue
            box = legend.get_window_extent(renderer)
            # below the plotting area, where no curve is
            assert box.y1 <= ax.get_window_extent(renderer).y0, name
        plt.close(fig)


def test_snapshot_colour_key_is_the_decks_colour_map(tmp_path):
    lo, hi, nodes = figures.snapshot_colours(os.path.join(EXAMPLES, "reversal", "snapshot.lmp"))
    assert (lo, hi) == (0.0, 6.0)
    assert nodes == [(0.0, "blue"), (2.0, "green"), (4.0, "orange"), (6.0, "red")]
    assert figures.snapshots(str(tmp_path)) == []
    (tmp_path / "snapshot_rest.png").write_bytes(b"\x89PNG\r\n\x1a\n")
    found = figures.snapshots(str(tmp_path))
    assert [os.path.basename(p) for p, _ in found] == ["snapshot_rest.png", "snapshot_key.png"]
    assert found[-1][1] == figures.SNAPSHOT_KEY
    assert open(found[-1][0], "rb").read(8) == b"\x89PNG\r\n\x1a\n"
