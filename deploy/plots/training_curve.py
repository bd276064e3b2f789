#!/usr/bin/env python3
"""Plots a dcada pretraining curve (CSV written by `dcada pretrain`) to a PNG.

usage: training_curve.py CURVE.csv OUT.png [TITLE]
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main() -> int:
    if len(sys.argv) < 3:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    rows = list(csv.DictReader(open(sys.argv[1], newline="")))
    if not rows:
        print(f"{sys.argv[1]}: no rows", file=sys.stderr)
        return 1
    steps = [int(r["env_steps"]) for r in rows]
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.6))
    for ax, key, label in zip(axes, ["recent_return", "recent_success", "recent_progress"],
                              ["episode return", "success rate", "progress"]):
        ax.plot(steps, [float(r[key]) for r in rows], lw=1.2)
        ax.set_xlabel("joint environment steps")
        ax.set_ylabel(label + " (last 50 episodes)")
        ax.grid(alpha=0.3)
    fig.suptitle(sys.argv[3] if len(sys.argv) > 3 else "A2C pretraining under H0")
    fig.tight_layout()
    fig.savefig(sys.argv[2], dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main())
