#!/usr/bin/env python3
"""A body's first-harmonic response in waves over three windows: the suite's
(the record's last five periods), the clean window, and after the return.

The paddle does not absorb (docs/waves.md): the wave a body reflects runs
back to the paddle, is reflected there and reaches the body again. With
linear theory's group velocity c_g and the body's centre x_b from the
paddle, the steady incident wave reaches the body at x_b/c_g plus the
paddle's ramp, and the re-reflected one at 3 x_b/c_g. Between the two the
body sees the empty flume's wave alone: the *clean window*.

Usage: validation/clean-window.py BODY_RUN EMPTY_RUN
  BODY_RUN   a run of a body case in its flume (probes.csv, case.ron)
  EMPTY_RUN  the same flume without the body (its eta_body gauge)
Example: validation/clean-window.py runs/validation-in-waves-full/barge-pressure-0.01 \
           runs/validation-in-waves-full/barge-empty-0.01
Prints a_I (the empty flume's first-harmonic amplitude at the body's centre),
the RAO (roll over k a_I, or heave over a_I) and the motion's phase behind
the incident crest, in each window. Standard library only.
"""
import csv
import math
import re
import sys


def load(path):
    rows = list(csv.DictReader(open(path)))
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def number(text, name):
    m = re.search(rf"\b{name}:\s*([-0-9.eE+]+)", text)
    if not m:
        sys.exit(f"no `{name}` in the case")
    return float(m.group(1))


def wavelength(period, depth, g=9.81):
    """Linear dispersion, ω² = g k tanh(k d), by Newton's method."""
    w = 2 * math.pi / period
    k = w * w / g
    for _ in range(100):
        f = w * w - g * k * math.tanh(k * depth)
        df = -g * math.tanh(k * depth) - g * k * depth / math.cosh(k * depth) ** 2
        k -= f / df
    return 2 * math.pi / k


def fit(t, y, omega, t0, t1):
    """Least squares of a cos ωt + b sin ωt + c over t0 ≤ t ≤ t1: amplitude, phase."""
    rows = [(math.cos(omega * s), math.sin(omega * s), 1.0, v) for s, v in zip(t, y) if t0 <= s <= t1]
    m = [[sum(r[i] * r[j] for r in rows) for j in range(3)] + [sum(r[i] * r[3] for r in rows)] for i in range(3)]
    for i in range(3):
        p = max(range(i, 3), key=lambda r: abs(m[r][i]))
        m[i], m[p] = m[p], m[i]
        for r in range(3):
            if r != i:
                f = m[r][i] / m[i][i]
                m[r] = [a - f * b for a, b in zip(m[r], m[i])]
    a, b = m[0][3] / m[0][0], m[1][3] / m[1][1]
    return math.hypot(a, b), math.atan2(b, a)


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    body_dir, empty_dir = sys.argv[1:]
    case = open(f"{body_dir}/case.ron").read()
    period, depth = number(case, "period"), number(case, "depth")
    ramp = number(case, "ramp_periods")
    paddle_x = number(case[case.index("paddle:"):], "x")
    b, e = load(f"{body_dir}/probes.csv"), load(f"{empty_dir}/probes.csv")
    roll = "motion: Roll" in case
    centre = next(c for c in b if c.endswith(".x"))
    x_b = b[centre][0] - paddle_x
    motion = next(c for c in b if c.endswith(".angle" if roll else ".y"))
    length = wavelength(period, depth)
    k, omega = 2 * math.pi / length, 2 * math.pi / period
    cg = 0.5 * (1 + 2 * k * depth / math.sinh(2 * k * depth)) * length / period
    t_in, t_back, t_end = x_b / cg + ramp * period, 3 * x_b / cg, b["t"][-1]
    print(f"{body_dir}: {'roll' if roll else 'heave'} ({motion}), T = {period} s, d = {depth} m, "
          f"L = {length:.3f} m, c_g = {cg:.3f} m/s, body {x_b:.3f} m from the paddle")
    print(f"steady incident wave at the body from {t_in:.2f} s, the re-reflected one from "
          f"{t_back:.2f} s; record to {t_end:.2f} s")
    for name, t0, t1 in [
        ("last five periods (the suite's)", t_end - 5 * period, t_end),
        ("clean window", t_in, min(t_back, t_end)),
        ("after the return", t_back, t_end),
    ]:
        if t1 - t0 < 1.5 * period:
            print(f"  {name}: {t0:.2f}-{t1:.2f} s, shorter than 1.5 periods")
            continue
        a_i, p_i = fit(e["t"], e["eta_body"], omega, t0, t1)
        a_m, p_m = fit(b["t"], b[motion], omega, t0, t1)
        rao = a_m / (k * a_i if roll else a_i)
        lag = math.degrees(p_m - p_i) % 360
        print(f"  {name}: {t0:.2f}-{t1:.2f} s ({(t1 - t0) / period:.1f} periods): a_I {1e3 * a_i:.1f} mm, "
              f"RAO {rao:.3f}, lag {lag:.0f} deg")


main()
