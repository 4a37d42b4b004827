"""Analysis of shear-reversal output (examples/reversal/in.reversal).

Pure NumPy: functions take arrays (or tables as dicts of arrays) and return
arrays or numbers; nothing here runs LAMMPS.
"""

import numpy as np

PHASE_PRESHEAR, PHASE_REST, PHASE_REVERSED = 1, 2, 3


def read_table(path):
    """A reversal output file as a dict of column name -> array."""
    with open(path) as f:
        header = f.readline().lstrip("#").split()
    data = np.loadtxt(path, comments="#", ndmin=2)
    if data.shape[1] != len(header):
        raise ValueError(f"{path}: {data.shape[1]} columns but {len(header)} names")
    return {name: data[:, k] for k, name in enumerate(header)}


def average_tables(tables, same_strain=True):
    """Mean and standard error over realisations run with the same output points.

    same_strain False: the points need only be the same rows of the same
    phases (stress control, whose points end at the first step past a strain,
    a strain that differs by less than a step between realisations); the
    strain column is then averaged as well."""
    lengths = {len(t["strain"]) for t in tables}
    if len(lengths) != 1:
        raise ValueError(f"realisations have different numbers of output points: {sorted(lengths)}")
    names = tables[0].keys()
    for t in tables[1:]:
        if (same_strain and not np.array_equal(t["strain"], tables[0]["strain"])) or \
                not np.array_equal(t["phase"], tables[0]["phase"]):
            raise ValueError("realisations have different output points")
    mean = {n: np.mean([t[n] for t in tables], axis=0) for n in names}
    sem = {n: standard_error([t[n] for t in tables]) for n in names}
    return mean, sem


def standard_error(values, axis=0):
    """The standard error of the mean of samples along axis: their standard deviation
    (ddof 1) over sqrt(n); zeros for a single sample."""
    values = np.asarray(values, dtype=float)
    n = values.shape[axis]
    if n < 2:
        return np.zeros_like(np.take(values, 0, axis=axis))
    return np.std(values, axis=axis, ddof=1) / np.sqrt(n)


def steady_mean(table, column, fraction=0.5):
    """Mean of a column over the last `fraction` of the pre-shear phase (steady state)."""
    pre = table["phase"] == PHASE_PRESHEAR
    values = table[column][pre]
    start = int(np.floor(len(values) * (1.0 - fraction)))
    return float(np.mean(values[start:]))


def paper_time(table, pre_strain, rest_strain):
    """The paper's gdot t axis: pre-shear ends at -rest_strain, reversal at 0."""
    t = np.array(table["strain"], dtype=float)
    phase = table["phase"]
    out = np.empty_like(t)
    out[phase == PHASE_PRESHEAR] = t[phase == PHASE_PRESHEAR] - pre_strain - rest_strain
    out[phase == PHASE_REST] = t[phase == PHASE_REST] - rest_strain
    out[phase == PHASE_REVERSED] = t[phase == PHASE_REVERSED]
    return out


def reversed_phase(table):
    """The rows after reversal, as a table."""
    keep = table["phase"] == PHASE_REVERSED
    return {n: v[keep] for n, v in table.items()}


def peak(strain, values, lo=None, hi=None):
    """(strain, value) of the maximum of values within [lo, hi] of strain."""
    strain, values = np.asarray(strain), np.asarray(values)
    mask = np.ones_like(strain, dtype=bool)
    if lo is not None:
        mask &= strain >= lo
    if hi is not None:
        mask &= strain <= hi
    if not mask.any():
        raise ValueError("no points in the strain window")
    if np.all(np.isnan(values[mask])):    # a column the run could not measure
        return float("nan"), float("nan")
    k = np.nanargmax(np.where(mask, values, -np.inf))
    return float(strain[k]), float(values[k])


def minimum(strain, values, lo=None, hi=None):
    """(strain, value) of the minimum of values within [lo, hi] of strain."""
    s, v = peak(strain, -np.asarray(values), lo, hi)
    return s, -v


def first_crossing(strain, values, level=0.0):
    """Strain at which values first cross level, interpolated linearly; nan if never."""
    strain, d = np.asarray(strain), np.asarray(values) - level
    k = np.nonzero(np.sign(d[:-1]) * np.sign(d[1:]) < 0)[0]
    if len(k) == 0:
        return float("nan")
    k = k[0]
    return float(strain[k] + (strain[k + 1] - strain[k]) * d[k] / (d[k] - d[k + 1]))


def value_at(strain, values, target):
    """Value at the output point nearest in log strain to target (> 0)."""
    strain = np.asarray(strain)
    k = np.argmin(np.abs(np.log(np.maximum(strain, 1e-300)) - np.log(target)))
    return float(np.asarray(values)[k])


def pdf_table(path):
    """Bin centres and PDF from a snapshot written by fix ave/time (mode vector)."""
    rows = []
    with open(path) as f:
        for line in f:
            words = line.split()
            if not words or line.startswith("#") or len(words) != 4:
                continue
            rows.append([float(w) for w in words[1:4]])
    data = np.array(rows)
    return data[:, 0], data[:, 1]
