"""phi_scan.png of the volume-fraction scan (phi_scan.py): each quantity against
phi with its standard errors, the paper's values marked, drawn with Matplotlib
as figures.py draws the driver's figures."""

from .criteria import Paper
from .phi_scan import PAPER_CROSSINGS, QUANTITIES


def draw(est, cal, path):
    """Each quantity against phi with its standard errors, the paper's values marked."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    phis = sorted(est)
    fig, axes = plt.subplots(2, 3, figsize=(12, 7), constrained_layout=True)
    for ax, q in zip(axes.flat, QUANTITIES):
        points = [(p, est[p][q.key]) for p in phis if est[p].get(q.key) is not None]
        ax.errorbar([p for p, _ in points], [e.mean for _, e in points],
                    yerr=[e.se for _, e in points], fmt="o-", capsize=3, label="ours")
        if q.key == "contact_share":
            ax.plot(*zip(*PAPER_CROSSINGS), "r*", ms=12, label="paper")
            for c in cal.crossings[PAPER_CROSSINGS[1][0]][:1]:
                ax.errorbar([c.phi], [PAPER_CROSSINGS[1][1]], xerr=[c.se], fmt="s", color="grey",
                            capsize=3, label=f"ours at the paper's {PAPER_CROSSINGS[1][1]:g}")
        elif isinstance(q.value, Paper):
            ax.axhspan(q.value.value - q.value.precision, q.value.value + q.value.precision,
                       color="r", alpha=0.15)
            ax.axhline(q.value.value, color="r", ls="--", label=f"paper: {q.paper}")
        elif q.value is not None:
            ax.axhline(q.value, color="r", ls=":", label=f"paper: {q.paper}")
        for c in cal.crossings[PAPER_CROSSINGS[0][0]][:1]:
            ax.axvspan(c.phi - c.se, c.phi + c.se, color="grey", alpha=0.2)
            ax.axvline(c.phi, color="grey", lw=1,
                       label=f"ours at the paper's {PAPER_CROSSINGS[0][1]:g}")
        if q.key == "eta_r":
            ax.set_yscale("log")    # it grows steeply towards jamming
        ax.set_xlabel("phi")
        ax.set_ylabel(q.heading)
        ax.legend(fontsize=7)
    fig.savefig(path, dpi=90)
    plt.close(fig)
