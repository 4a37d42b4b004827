"""How the paper's volume fraction could have been counted: each way of counting
the spheres' volume that a code of the 1:1.4 mixture could have used, and the
fraction of ours (in.packing's: the spheres' own volumes, equal numbers of
each size) that the paper's phi then is.

    PYTHONPATH=python /usr/bin/python3 -m lubcontact.reversal.phi_conventions [--phi 0.54]

docs/phi_scan.md ("Why the fractions differ") compares them with the offset the
phi scan measured.  Lengths in the harmonic-mean diameter d, as in the decks.
"""

import argparse

RATIO = 1.4                                  # large to small diameter
SMALL = (1.0 + 1.0 / RATIO) / 2.0            # the harmonic mean of SMALL and RATIO SMALL is 1
LARGE = RATIO * SMALL
# the number share of small spheres: equal numbers, or equal volumes of each size
SMALL_SHARE = {"number": 0.5, "volume": RATIO ** 3 / (1.0 + RATIO ** 3)}


def mean_cube(mixture):
    """The mean of d^3 over the spheres of a mixture (number or volume)."""
    s = SMALL_SHARE[mixture]
    return s * SMALL ** 3 + (1.0 - s) * LARGE ** 3


# (what the code would have counted, its volume per sphere over the true one)
CONVENTIONS = [
    ("each sphere's own volume (ours)", lambda: 1.0),
    ("every sphere of diameter d (the harmonic mean)", lambda: 1.0 / mean_cube("number")),
    ("every sphere of the arithmetic-mean diameter",
     lambda: ((SMALL + LARGE) / 2.0) ** 3 / mean_cube("number")),
    ("every sphere of the large diameter", lambda: LARGE ** 3 / mean_cube("number")),
    ("spheres mixed by volume, counted as if by number",
     lambda: mean_cube("number") / mean_cube("volume")),
    ("spheres mixed by number, counted as if by volume",
     lambda: mean_cube("volume") / mean_cube("number")),
]


def true_fraction(reported, counted_over_true):
    """The fraction of the spheres' own volumes when a code reports `reported`
    counting counted_over_true times each sphere's volume."""
    return reported / counted_over_true


def radius_excess(reported, ours):
    """The relative excess of the radius counted for the volume over the radius
    that touches which makes a reported fraction behave as ours."""
    return (reported / ours) ** (1.0 / 3.0) - 1.0


def table_lines(reported):
    lines = [f"| how the volume is counted | counted / own volume | phi of ours at the "
             f"paper's {reported:g} |", "|---|---|---|"]
    for label, ratio in CONVENTIONS:
        r = ratio()
        lines.append(f"| {label} | {r:.3f} | {true_fraction(reported, r):.3f} |")
    return lines


def main(argv=None):
    parser = argparse.ArgumentParser(
        prog="python3 -m lubcontact.reversal.phi_conventions", description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--phi", type=float, default=0.54,
                        help="the paper's reported fraction (default 0.54)")
    parser.add_argument("--ours", type=float, default=None,
                        help="our fraction with the paper's contact share: prints the "
                             "radius excess that maps the one onto the other")
    args = parser.parse_args(argv)
    if not 0.0 < args.phi < 1.0:
        parser.error(f"--phi {args.phi}: expected a fraction in (0, 1)")
    print("\n".join(table_lines(args.phi)))
    if args.ours is not None:
        if not 0.0 < args.ours < 1.0:
            parser.error(f"--ours {args.ours}: expected a fraction in (0, 1)")
        excess = radius_excess(args.phi, args.ours)
        print(f"\nradius for the volume over the radius of contact - 1: {excess:.4f} "
              f"({excess * SMALL / 2:.4f} d on a small sphere, {excess * LARGE / 2:.4f} d on a "
              f"large one)")


if __name__ == "__main__":
    main()
