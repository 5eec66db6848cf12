#!/usr/bin/env python3
"""Bishop's simplified method of slices for a simple dry slope (a limit-equilibrium
reference, the method behind Geostudio's SLOPE/W figure that the paper compares with).

The paper's simple slope (16 m high, 24 m long, 45 deg) gives Geostudio 2.855, but the
paper does not print the material. `studies/paper/simple_slope.yaml` assumes the
paper's rock ratios (phi = 35 deg, sigma_t / c = 3.2) and chooses the cohesion so that
this script's Bishop factor on the same section is 2.855:

    python3 bench/bishop.py --height 16 --angle 45 --crest 4 --toe 4 --gamma 19620 \
        --phi 35 --target 2.855        # prints the cohesion that gives FS = 2.855
    python3 bench/bishop.py ... --cohesion C   # prints FS and the critical circle

The gravity-increase factor of a slope is the F for which Bishop gives FS = 1 with the
cohesion c/F (the same as gravity F·g): `--target 1.0` prints that cohesion c*, and
F_g = c/c*. `--fine` (400 slices, a fine search of toe circles) is needed on flat
slopes, where the coarse grid misses the critical toe circle, e.g. the flat c-phi slope
of `studies/validation/slope_cphi.yaml` (F_g = 9810/c* = 3.40):

    python3 bench/bishop.py --height 10 --angle 26.565 --crest 10 --toe 5 --base 0 \
        --gamma 19620 --phi 20 --target 1.0 --fine

Geometry: ground y = 0 for x < 0 (toe flat of length `toe`), the face rising at
`angle` from the toe (0, 0) to the crest edge, then flat to the right for `crest`;
a firm base at y = -base. Circles are searched on a grid of centres and radii; each
must cut the ground surface twice inside the section and stay above the base.
"""
import argparse
import math


def surface(x, h, angle, toe, crest):
    run = h / math.tan(math.radians(angle))
    if x <= 0.0:
        return 0.0
    if x >= run:
        return h
    return x * math.tan(math.radians(angle))


def bishop(xc, yc, r, a, c, phi):
    """FS of one circle, or None if the circle does not make a valid slip surface."""
    h, angle, toe, crest, base, gamma = a.height, a.angle, a.toe, a.crest, a.base, a.gamma
    run = h / math.tan(math.radians(angle))
    x0, x1 = -toe, run + crest
    n = 400 if getattr(a, "fine", False) else 100
    # The ground must leave the circle on its lower half at both ends, else the "slip
    # surface" would end in a vertical cut at x = xc ± r.
    if surface(xc - r, h, angle, toe, crest) > yc or surface(xc + r, h, angle, toe, crest) > yc:
        return None
    xs = [x0 + (x1 - x0) * (k + 0.5) / n for k in range(n)]
    b = (x1 - x0) / n
    slices = []
    for x in xs:
        if abs(x - xc) >= r:
            continue
        yb = yc - math.sqrt(r * r - (x - xc) ** 2)
        ys = surface(x, h, angle, toe, crest)
        if yb < ys:
            if yb < -base - 1e-9:
                return None
            slices.append((x, yb, ys))
    if len(slices) < 10:
        return None
    # The slip mass must end inside the section (not cut the side boundaries).
    first, last = slices[0][0], slices[-1][0]
    if first - b < x0 or last + b > x1:
        return None
    tphi = math.tan(math.radians(phi))
    driving = 0.0
    parts = []
    for x, yb, ys in slices:
        w = gamma * (ys - yb) * b
        alpha = math.asin((x - xc) / r)
        driving += w * math.sin(alpha)
        parts.append((w, alpha))
    if driving <= 0.0:
        return None
    fs = 1.5
    for _ in range(100):
        resist = 0.0
        for w, alpha in parts:
            m = math.cos(alpha) + math.sin(alpha) * tphi / fs
            if m <= 0.2:
                return None
            resist += (c * b + w * tphi) / m
        new = resist / driving
        if abs(new - fs) < 1e-7:
            break
        fs = new
    return fs


def critical(a, c, phi):
    h = a.height
    run = h / math.tan(math.radians(a.angle))
    best = (float("inf"), None)
    for i in range(25):
        xc = -a.toe + (run + a.crest + a.toe) * i / 24
        for j in range(17):
            yc = h * (0.5 + 2.0 * j / 16)
            for k in range(25):
                r = 0.3 * h + 2.5 * h * k / 24
                fs = bishop(xc, yc, r, a, c, phi)
                if fs is not None and fs < best[0]:
                    best = (fs, (xc, yc, r))
    if getattr(a, "fine", False):
        # Toe circles (through (0, 0), +-0.4 m) on a finer grid of centres around the
        # best one: on flat slopes the coarse grid above misses the critical toe circle.
        # A second pass refines around the first pass's best.
        for wx, wy, dr_max in ((0.5 * h, 1.5 * h, 0.4), (0.05 * h, 0.15 * h, 0.1)):
            bx, by = (best[1][0], best[1][1]) if best[1] else (0.0, h)
            for i in range(41):
                xc = bx - wx + 2.0 * wx * i / 40
                for j in range(41):
                    yc = max(0.5 * h, by - wy + 2.0 * wy * j / 40)
                    for k in range(5):
                        r = math.hypot(xc, yc) + dr_max * (k - 2) / 2
                        fs = bishop(xc, yc, r, a, c, phi)
                        if fs is not None and fs < best[0]:
                            best = (fs, (xc, yc, r))
    return best


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--height", type=float, default=16.0)
    p.add_argument("--angle", type=float, default=45.0)
    p.add_argument("--crest", type=float, default=4.0)
    p.add_argument("--toe", type=float, default=4.0)
    p.add_argument("--base", type=float, default=0.0)
    p.add_argument("--gamma", type=float, default=19620.0, help="unit weight (N/m3)")
    p.add_argument("--phi", type=float, default=35.0)
    p.add_argument("--cohesion", type=float)
    p.add_argument("--target", type=float, help="find the cohesion giving this FS")
    p.add_argument("--fine", action="store_true", help="400 slices and a fine search of toe circles (flat slopes)")
    a = p.parse_args()
    if a.target is not None:
        lo, hi = 1.0, 1.0e8
        for _ in range(24):
            mid = math.sqrt(lo * hi)
            fs, _ = critical(a, mid, a.phi)
            lo, hi = (mid, hi) if fs < a.target else (lo, mid)
        c = math.sqrt(lo * hi)
        fs, circle = critical(a, c, a.phi)
        print(f"cohesion {c:.1f} Pa gives FS {fs:.4f}; critical circle centre ({circle[0]:.2f}, {circle[1]:.2f}) r {circle[2]:.2f}")
    else:
        fs, circle = critical(a, a.cohesion, a.phi)
        print(f"FS {fs:.4f}; critical circle {circle}")


if __name__ == "__main__":
    main()
