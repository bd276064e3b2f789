#!/usr/bin/env python3
"""The figure of `dcada qos-sweep`, from its qos_sweep.csv.

usage: qos_sweep.py --csv DIR/qos_sweep.csv --out DIR/qos_sweep.png

Four panels, one bar per variant: joint steps per second; the simulator's step round trip
(p50 bar, p99 marker, log scale); RTPS bytes on the wire per step by channel group, with the
retransmitted bytes; the task metrics (progress, success) beside the share of actions the
simulator had to replace by its fallback. Exits with status 3 when matplotlib
is missing (Debian: apt-get install python3-matplotlib), so that the caller can say so.
"""
import argparse
import csv
import sys

NO_MATPLOTLIB = 3


def number(row, key):
    v = row.get(key, "")
    return float(v) if v not in ("", None) else None


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--csv", required=True)
    ap.add_argument("--out", required=True)
    args = ap.parse_args()
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return NO_MATPLOTLIB
    with open(args.csv, newline="") as f:
        rows = [r for r in csv.DictReader(f) if r["status"] == "ok"]
    if not rows:
        print("qos_sweep.py: no finished variant in " + args.csv, file=sys.stderr)
        return 1
    names = [r["variant"] for r in rows]
    xs = list(range(len(rows)))
    fig, axes = plt.subplots(2, 2, figsize=(13, 8.5))

    ax = axes[0][0]
    ax.bar(xs, [number(r, "steps_per_s") for r in rows], color="tab:blue")
    ax.set_yscale("log")
    ax.set_ylabel("joint steps / s (log)")
    ax.set_title("Throughput")

    ax = axes[0][1]
    p50 = [number(r, "rtt_p50_us") / 1000.0 for r in rows]
    p99 = [number(r, "rtt_p99_us") / 1000.0 for r in rows]
    ax.bar(xs, p50, color="tab:green", label="p50")
    ax.plot(xs, p99, "v", color="black", label="p99")
    ax.set_yscale("log")
    ax.set_ylabel("step round trip (ms)")
    ax.set_title("Step round trip (simulator)")
    ax.legend()

    ax = axes[1][0]
    steps = [max(number(r, "steps") or 1.0, 1.0) for r in rows]
    bottom = [0.0] * len(rows)
    have_wire = any(r["wire_total_bytes"] != "" for r in rows)
    if have_wire:
        for key, label, color in [
            ("wire_world_bytes", "world", "tab:blue"),
            ("wire_team_bytes", "team", "tab:orange"),
            ("wire_logger_bytes", "logger", "tab:gray"),
            ("wire_discovery_bytes", "discovery", "tab:purple"),
        ]:
            vals = [(number(r, key) or 0.0) / s for r, s in zip(rows, steps)]
            ax.bar(xs, vals, bottom=bottom, color=color, label=label)
            bottom = [b + v for b, v in zip(bottom, vals)]
    rexmit = [
        sum(number(r, k) or 0.0 for k in ("rexmit_world_bytes", "rexmit_team_bytes",
                                            "rexmit_logger_bytes")) / s
        for r, s in zip(rows, steps)
    ]
    ax.plot(xs, rexmit, "D", color="red", label="retransmitted")
    ax.set_ylabel("bytes per joint step")
    ax.set_title("On the wire (RTPS)" if have_wire else "Retransmitted (no capture)")
    ax.legend(fontsize=8)

    ax = axes[1][1]
    width = 0.27
    fallback = [(number(r, "fallback_actions") or 0) / (4 * s) for r, s in zip(rows, steps)]
    ax.bar([x - width for x in xs], [number(r, "mean_progress") or 0 for r in rows], width,
           label="progress", color="tab:olive")
    ax.bar(xs, [number(r, "success_rate") or 0 for r in rows], width,
           label="success", color="tab:cyan")
    ax.bar([x + width for x in xs], fallback, width, label="fallback actions / actions",
           color="tab:red")
    ax.set_ylim(0, 1)
    ax.set_title("Task, and fallback share")
    ax.legend(fontsize=8)

    for row in axes:
        for ax in row:
            ax.set_xticks(xs)
            ax.set_xticklabels(names, rotation=35, ha="right", fontsize=8)
            ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main())
