"""The shear-reversal driver after Ness & Sun: run realisations of in.reversal,
average them, draw the paper's figures and report the shapes they show.

    python3 -m lubcontact.reversal --help        (or the lubcontact-reversal command)

Modules: protocol (scales, sweeps, steps of the deck, the parameter file),
runner (lmp_lubcontact runs, J at a time, and their means), figures (the panels
as tables, drawn), measure (the numbers of one realisation, mean ± SE over
realisations), criteria (the paper's shapes: values, tolerances and checks),
report (the Markdown reports), cost (core-hour estimate), accuracy (what
bench/run accuracy measured), cli (the command line), convergence (ensembles at several St
against the Stokes limit, python3 -m lubcontact.reversal.convergence) and
fidelity (the study of docs/fidelity.md, python3 -m
lubcontact.reversal.fidelity) with significance (its bold rule: Welch's t-test
and Holm's procedure).  The names below are the package's interface.
"""

from .accuracy import benchmark_accuracy, benchmark_accuracy_text
from .cli import apply_overrides, main, run_figure1, run_sweep
from .cost import core_hours, cost_text, loop_time, measure_cost
from .figures import FIG1_PANELS, case_pdfs, draw, fig3_panels, line_data, sweep_panels
from .protocol import (DECK_SWITCHES, PROTOCOL_OFF, RAMP_OFF, REST_STILL_TIME, SCALES,
                       SWEEP_ALIASES, SWEEPS, phase_steps, protocol_steps, reversed_rate,
                       sweep_cases)
from .criteria import CRITERIA, Paper, agrees, figure1_shapes, sweep_shapes
from .measure import Estimate, estimates, measurements, ratio
from .report import figure1_report, sweep_report, wall_text
from .runner import average_cases, finished, launcher, run_cases, run_deck, run_one, write_csv

__all__ = ["CRITERIA", "DECK_SWITCHES", "Estimate", "FIG1_PANELS", "PROTOCOL_OFF", "Paper", "RAMP_OFF",
           "REST_STILL_TIME", "SCALES", "SWEEPS",
           "SWEEP_ALIASES", "agrees", "apply_overrides", "average_cases", "benchmark_accuracy",
           "benchmark_accuracy_text", "case_pdfs", "core_hours", "cost_text", "draw", "estimates",
           "fig3_panels", "figure1_report", "figure1_shapes",
           "finished", "launcher", "line_data", "loop_time", "main", "measure_cost",
           "measurements", "phase_steps", "protocol_steps", "ratio", "reversed_rate", "run_cases",
           "run_deck",
           "run_figure1", "run_one", "run_sweep", "sweep_cases", "sweep_panels", "sweep_report",
           "sweep_shapes", "wall_text", "write_csv"]
