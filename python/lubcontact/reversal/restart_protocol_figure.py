"""The restart protocol's figure: sigma^l / steady sigma after reversal, one panel
per (model, St), one line per protocol with the realisations' standard error."""

import os

import numpy as np

from .. import analysis
from . import restart_protocol


def curves(case, realisations):
    """(strain, mean, SE) of sigma^l / steady sigma after reversal over the realisations,
    at realisation 1's strains (the others' nearest points in log strain)."""
    per = []
    strain = None
    for seed in range(1, realisations + 1):
        table, pre = restart_protocol.steady_table(case, seed)
        rev = analysis.reversed_phase(table)
        keep = rev["strain"] > 0
        g, y = rev["strain"][keep], rev["s_l"][keep] / analysis.steady_mean(pre, "s")
        if strain is None:
            strain = g
        per.append([analysis.value_at(g, y, x) for x in strain])
    per = np.array(per)
    return strain, per.mean(axis=0), analysis.standard_error(per)


def draw(groups, realisations, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    n = len(groups)
    fig, axes = plt.subplots(1, n, figsize=(4.2 * n, 3.6), squeeze=False, sharey=True)
    for ax, (_, branches) in zip(axes[0], groups):
        for case in branches:
            g, mean, se = curves(case, realisations)
            line, = ax.plot(g, mean, label=case["protocol"])
            ax.fill_between(g, mean - se, mean + se, color=line.get_color(), alpha=0.25, lw=0)
        first = branches[0]
        ax.set_xscale("log")
        ax.set_title(f"{first['model']}, St {restart_protocol.st_name(first['st'])}")
        ax.set_xlabel("strain after reversal")
        ax.legend(fontsize=8)
    axes[0][0].set_ylabel(r"$\sigma^l$ / steady $\sigma$")
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
