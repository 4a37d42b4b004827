"""The shear-reversal protocol: the scales, the sweeps of Figs. 2 and 3, the
Stokes number of a shear rate, and the steps of one realisation of in.reversal
as the deck rounds them."""

import os

# The parameter sets of pair lubcontact (the package data's copy of
# potentials/ness_sun.lubcontact), one a line: name, then PARAMETERS.
PARAMETER_FILE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data", "potentials",
                              "ness_sun.lubcontact")
PARAMETERS = ("eta", "h_min", "h_max", "k_n", "k_t", "mu_p", "k_rep")


def parameter_sets(path=PARAMETER_FILE):
    """{set name: {parameter: value}} of a parameter file (pair_coeff * * FILE NAME)."""
    sets = {}
    with open(path) as f:
        for line in f:
            words = line.split("#")[0].split()
            if words:
                sets[words[0]] = dict(zip(PARAMETERS, (float(w) for w in words[1:])))
    return sets


def parameter_set(name="base", path=PARAMETER_FILE):
    """{parameter: value} of one set of the parameter file."""
    return parameter_sets(path)[name]


# The units of the decks: lengths in d (examples/packing/in.packing), mass
# density 1; the fluid viscosity eta_f of set base (that of every set).
DENSITY, DIAMETER, ETA_F = 1.0, 1.0, parameter_set("base")["eta"]


def stokes_number(rate, density=DENSITY, diameter=DIAMETER, viscosity=ETA_F):
    """St = rho gdot d^2 / eta_f (docs/physics.rst) of the shear rate gdot;
    10 gdot in the decks' units."""
    return rate * (density * diameter ** 2 / viscosity)


def shear_rate(stokes, density=DENSITY, diameter=DIAMETER, viscosity=ETA_F):
    """The shear rate gdot of the Stokes number St (the inverse of stokes_number)."""
    return stokes / stokes_number(1.0, density, diameter, viscosity)


# The rate after reversal (in.reversal): ramp, the rate following the strain s
# since reversal as gdot clamp(s/ramp_strain, ramp_floor, 1); ramp_stiffness,
# k_n and k_t scaled with it; post_rate, the rate of the whole reversed phase
# over gdot.
RAMP_OFF = dict(ramp=False, ramp_strain=0.01, ramp_floor=0.001, ramp_stiffness=False,
                post_rate=1.0)
DECK_SWITCHES = ("ramp", "ramp_stiffness")    # yes/no in the deck

# The cheaper pre-shear and rest (in.reversal): fast_pre_strain of the pre-shear
# at fast_pre_rate times gdot (no points), and rest_until_still, the rest ended
# once the largest sphere speed times the rest's time left is below still_tol d.
# These are the deck's defaults: the driver passes them only when they differ.
PROTOCOL_OFF = dict(fast_pre_strain=0.0, fast_pre_rate=1.0, rest_until_still=False,
                    still_tol=1e-5)

# The rest's length with rest_until_still yes, for the step count: the time (in the
# decks' time unit; rate-independent, as the speeds left at cessation scale with gdot
# and the rest's length with 1/gdot) after which a realisation at N 5000, gdot 1e-3,
# still_tol 1e-5 was still, after the scale's own pre-shear: the mean over the four
# realisations of the N 5000 ensemble (their logs' 'the rest was still after' line;
# docs/performance.md section 7): a measured value, not computed.  protocol_steps()
# takes settings["rest_still_time"] instead when given.  It holds for k_rep 0: a
# repulsion keeps the rest moving (Fig. 3's sets).
REST_STILL_TIME = 396.645

# Settings of the two scales. quick: Fig. 1 on a 2-core machine in minutes;
# paper: the paper's protocol (N 5000, St 1e-2, 20 realisations) for a cluster.
SCALES = {
    # quick: the settings bench/run accuracy found free (dt 1e-3, k_n 2e4, h_max 0.05, full
    # lubrication), the budget spent on a low St (0.03, 0.015), and after reversal the rate
    # ramp, which gives the Stokes-limit transient for a few per cent more steps
    # (performance.md); the pre-shear the shortest whose steady window (its second half)
    # starts after the running mean has settled, so that its steady values are the
    # plateau's within the scale's noise (bench/quick_preshear.py; docs/tutorial_reversal.md
    # section 6)
    "quick": dict(N=400, phi=0.54, rates=(0.003, 0.0015), dt=0.001, pre_strain=3.0,
                  rest_strain=0.5, post_strain=1.0, realisations=2, npoints=30, per_decade=6,
                  **dict(RAMP_OFF, ramp=True), **PROTOCOL_OFF),
    # paper: its protocol lengths (pre-shear 6, rest 2/gdot, reversed to strain 1, as far as
    # its figures go), the first 4 of the pre-shear at 5 gdot and the rest ended once still
    # (bench/protocol_cost.py measured both at N 400: docs/performance.md section 7)
    "paper": dict(N=5000, phi=0.54, rates=(0.001, 0.0005), dt=0.001, pre_strain=6.0,
                  rest_strain=2.0, post_strain=1.0, realisations=20, npoints=60, per_decade=8,
                  **RAMP_OFF, **dict(PROTOCOL_OFF, fast_pre_strain=4.0, fast_pre_rate=5.0,
                                     rest_until_still=True)),
}

# The sweeps of Figs. 2 and 3: one ensemble per case (parameter set of
# potentials/ness_sun.lubcontact, label, changed settings), at the scale's
# fastest rate.  column: what the panel draws; norm: each case scaled by its
# own steady total stress ("own") or by the base case's ("base").
# Repulsion: the same sigma_r/sigma_c needs k_rep in proportion to the rate
# (see the parameter file), hence a list per scale.  Small h_min needs a smaller
# timestep (squeeze damping at h_min), below the 0.4 of its stable-timestep
# estimate above which pair lubcontact warns that accuracy is lost (at half
# the estimate the sampled sigma^l swings by several times its mean:
# docs/fidelity.md); both run at about a quarter of it.
SWEEPS = {
    "2a": dict(name="hmin", title="asperity length scale h_min (in d)", column="s_l",
               norm="own", xlog=True,
               cases=[("hmin_1e-4", "1e-4", {"dt": 0.0001}), ("hmin_3e-4", "3e-4", {"dt": 0.00025}),
                      ("base", "1e-3", {}),
                      ("hmin_3e-3", "3e-3", {}), ("hmin_1e-2", "1e-2", {})]),
    "2b": dict(name="mu", title="friction coefficient mu_p", column="s", norm="base", xlog=False,
               cases=[("mu_0", "0", {}), ("mu_0.1", "0.1", {}), ("base", "0.2", {}),
                      ("mu_0.5", "0.5", {}), ("mu_1", "1", {})]),
    "2c": dict(name="repulsion", title="repulsion k_rep", column="s", norm="base", xlog=False,
               cases={"quick": [("base", "0", {}), ("rep_1e-8", "1e-8", {}),
                                ("rep_1e-7", "1e-7", {}), ("rep_1e-6", "1e-6", {})],
                      "paper": [("base", "0", {}), ("rep_1e-8", "1e-8", {}),
                                ("rep_1e-7", "1e-7", {}), ("rep_1e-6", "1e-6", {})]}),
    "3": dict(name="stabilised", title="large k_rep: full rest (a), rest 0.01 (b)", column="s",
              norm="own", xlog=False,
              cases={"quick": [("rep_1e-6", "full rest", {}),
                               ("rep_1e-6", "rest 0.01", {"rest_strain": 0.01})],
                     "paper": [("rep_1e-6", "full rest", {}),
                               ("rep_1e-6", "rest 0.01", {"rest_strain": 0.01})]}),
}
SWEEP_ALIASES = {spec["name"]: fig for fig, spec in SWEEPS.items()}


def sweep_cases(figure, scale):
    """[(key, set, label, settings changes)] of a sweep at a scale; keys are unique."""
    cases = SWEEPS[figure]["cases"]
    if isinstance(cases, dict):
        cases = cases[scale]
    out = []
    for set_name, label, changes in cases:
        key = set_name + "".join(f"_{k}{v:g}" for k, v in sorted(changes.items()))
        out.append((key, set_name, label, dict(changes)))
    return out


def reversed_rate(settings, strain):
    """Shear rate over gdot of the interval after reversal that starts at strain
    (in.reversal's rate_from)."""
    if not settings["ramp"]:
        return settings["post_rate"]
    return settings["post_rate"] * min(1.0, max(settings["ramp_floor"],
                                                 strain / settings["ramp_strain"]))


def protocol_option(settings, key):
    """A setting of PROTOCOL_OFF, its default when the settings lack it."""
    return settings.get(key, PROTOCOL_OFF[key])


def phase_steps(settings, rate):
    """{phase: timesteps} of one realisation of in.reversal at a rate, as the deck
    rounds them: fast (the fast part of the pre-shear), pre (the rest of it), rest
    (with rest_until_still its measured length: REST_STILL_TIME), post."""
    per = rate * settings["dt"]
    n = settings["npoints"]
    fast_strain = protocol_option(settings, "fast_pre_strain")
    fast = round(fast_strain / (per * protocol_option(settings, "fast_pre_rate"))) \
        if fast_strain > 0 else 0
    pre = n * round((settings["pre_strain"] - fast_strain) / (per * n))
    rest = n * round(settings["rest_strain"] / (per * n))
    if protocol_option(settings, "rest_until_still"):
        still = settings.get("rest_still_time", REST_STILL_TIME)
        if still is None:
            raise ValueError("rest_until_still: the rest's length is measured, not known here: "
                             "give rest_still_time (REST_STILL_TIME is not set)")
        rest = min(rest, round(still / settings["dt"]))
    # the log-spaced points run up to strain 0.1, each interval at its own rate
    strain, log_part = 0.0, 0
    for k in range(4 * settings["per_decade"] + 1):
        f = reversed_rate(settings, strain)
        steps = round((1e-5 * 10 ** (k / settings["per_decade"]) - strain) / (per * f))
        if steps > 0:
            log_part += steps
            strain += steps * per * f
    f = settings["post_rate"]
    post = log_part + n * round((settings["post_strain"] - 0.1) / (per * f * n))
    return dict(fast=fast, pre=pre, rest=rest, post=post)


def protocol_steps(settings, rate):
    """Timesteps of one realisation of in.reversal at a rate, as the deck rounds them."""
    return sum(phase_steps(settings, rate).values())
