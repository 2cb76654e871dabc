#!/usr/bin/env python3
"""Each gauge's mean level over each wave period of a flume run, against t = 0.

    validation/level-by-period.py RUN/probes.csv PERIOD DEPTH

Prints one row a period: the period-mean change of every `eta_*` column (mm)
and the level change the `volume` column gives, (V/V0 - 1) * DEPTH (mm), then
each gauge's least-squares drift rate (mm/s) over the second half of the run.
A wave's own oscillation averages out over a whole period; what is left is
the mean level: the set-down of generation, slow long waves, and any drift.
"""
import csv
import sys


def main():
    path, period, depth = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
    with open(path) as f:
        rows = list(csv.reader(f))
    head, data = rows[0], [[float(x) for x in r] for r in rows[1:]]
    gauges = [k for k, name in enumerate(head) if name.startswith("eta")]
    vol = head.index("volume") if "volume" in head else None
    t_end = data[-1][0]
    print("period (s)    " + " ".join(f"{head[g]:>10}" for g in gauges) + "  volume")
    mids, means = [], []
    p = 0
    while (p + 1) * period <= t_end + 1e-9:
        a, b = p * period, (p + 1) * period
        rs = [r for r in data if a <= r[0] < b]
        m = [(sum(r[g] for r in rs) / len(rs) - data[0][g]) * 1e3 for g in gauges]
        line = f"{a:5.1f}-{b:5.1f}  " + " ".join(f"{x:10.3f}" for x in m)
        if vol is not None:
            v = sum(r[vol] for r in rs) / len(rs)
            line += f"  {(v / data[0][vol] - 1) * depth * 1e3:6.3f}"
        print(line)
        mids.append(0.5 * (a + b))
        means.append(m)
        p += 1
    half = [k for k, t in enumerate(mids) if t >= t_end / 2]
    if len(half) >= 2:
        ts = [mids[k] for k in half]
        t_mean = sum(ts) / len(ts)
        rates = []
        for j in range(len(gauges)):
            ys = [means[k][j] for k in half]
            y_mean = sum(ys) / len(ys)
            num = sum((t - t_mean) * (y - y_mean) for t, y in zip(ts, ys))
            den = sum((t - t_mean) ** 2 for t in ts)
            rates.append(num / den)
        print(f"drift rate over t >= {t_end / 2:.1f} s (mm/s): "
              + " ".join(f"{head[g]} {r:+.3f}" for g, r in zip(gauges, rates)))


if __name__ == "__main__":
    main()
