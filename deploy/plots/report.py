#!/usr/bin/env python3
"""Figures of a dcada sweep report, from the CSV files that `dcada report` writes.

usage: report.py --csv-dir DIR --out DIR

Reads reward.csv, success.csv and threshold.csv (whichever exist) and writes
reward_vs_level.png, success_vs_level.png, reward_heatmap.png, success_heatmap.png,
h3_bars.png and threshold_curves.png. Exits with status 3 when matplotlib is missing
(Debian: apt-get install python3-matplotlib), so that the caller can say so.
"""
import argparse
import csv
import os
import sys

NO_MATPLOTLIB = 3
ENVS = ["warehouse", "search_rescue", "mapping"]
METHODS = ["dcada", "random_perturb", "obs_norm", "local_ft", "shared"]
LEVELS = ["H0", "H1", "H2", "H3"]


def ordered(found, canonical):
    """The names found: those of canonical first in its order, then the others sorted."""
    return [n for n in canonical if n in found] + sorted(set(found) - set(canonical))


def read_csv(path):
    if not os.path.exists(path):
        return []
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def cells(rows, scale=1.0):
    """{(env, method, level): (mean, std)} of a reward/success/progress table."""
    out = {}
    for r in rows:
        if r["mean"] == "":
            continue
        std = float(r["std"]) if r["std"] else 0.0
        out[(r["env"], r["method"], r["level"])] = (float(r["mean"]) * scale, std * scale)
    return out


def level_curves(plt, data, ylabel, path):
    envs = ordered({k[0] for k in data}, ENVS)
    fig, axes = plt.subplots(1, len(envs), figsize=(4.6 * len(envs), 3.8), squeeze=False)
    for ax, env in zip(axes[0], envs):
        levels = ordered({k[2] for k in data if k[0] == env}, LEVELS)
        for method in ordered({k[1] for k in data if k[0] == env}, METHODS):
            xs, ys, es = [], [], []
            for i, level in enumerate(levels):
                if (env, method, level) in data:
                    mean, std = data[(env, method, level)]
                    xs.append(i)
                    ys.append(mean)
                    es.append(std)
            ax.errorbar(xs, ys, yerr=es, marker="o", capsize=3, lw=1.4, label=method)
        ax.set_xticks(range(len(levels)))
        ax.set_xticklabels(levels)
        ax.set_xlabel("heterogeneity level")
        ax.set_ylabel(ylabel)
        ax.set_title(env)
        ax.grid(alpha=0.3)
    axes[0][0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def heatmaps(plt, data, label, fmt, path):
    envs = ordered({k[0] for k in data}, ENVS)
    fig, axes = plt.subplots(1, len(envs), figsize=(4.8 * len(envs), 3.9), squeeze=False)
    for ax, env in zip(axes[0], envs):
        methods = ordered({k[1] for k in data if k[0] == env}, METHODS)
        levels = ordered({k[2] for k in data if k[0] == env}, LEVELS)
        grid = [[data.get((env, m, lv), (float("nan"), 0.0))[0] for lv in levels] for m in methods]
        image = ax.imshow(grid, aspect="auto", cmap="viridis")
        for i, row in enumerate(grid):
            for j, v in enumerate(row):
                if v == v:  # not nan
                    ax.text(j, i, fmt.format(v), ha="center", va="center", color="w", fontsize=8)
        ax.set_xticks(range(len(levels)))
        ax.set_xticklabels(levels)
        ax.set_yticks(range(len(methods)))
        ax.set_yticklabels(methods)
        ax.set_title(env)
        fig.colorbar(image, ax=ax, label=label)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def h3_bars(plt, data, path):
    envs = ordered({k[0] for k in data if k[2] == "H3"}, ENVS)
    if not envs:
        return
    fig, axes = plt.subplots(1, len(envs), figsize=(4.6 * len(envs), 3.6), squeeze=False)
    for ax, env in zip(axes[0], envs):
        methods = ordered({k[1] for k in data if k[0] == env and k[2] == "H3"}, METHODS)
        means = [data[(env, m, "H3")][0] for m in methods]
        stds = [data[(env, m, "H3")][1] for m in methods]
        ax.bar(range(len(methods)), means, yerr=stds, capsize=3, color="tab:blue", alpha=0.8)
        ax.set_xticks(range(len(methods)))
        ax.set_xticklabels(methods, rotation=30, ha="right")
        ax.set_ylabel("reward at H3 (mean ± std over seeds)")
        ax.set_title(env)
        ax.grid(alpha=0.3, axis="y")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def threshold_curves(plt, rows, path):
    from matplotlib.ticker import MaxNLocator

    rows = [r for r in rows if r["mean"] != ""]
    envs = ordered({r["env"] for r in rows}, ENVS)
    if not envs:
        return
    fig, axes = plt.subplots(1, len(envs), figsize=(4.6 * len(envs), 3.6), squeeze=False)
    for ax, env in zip(axes[0], envs):
        env_rows = [r for r in rows if r["env"] == env]
        for method in ordered({r["method"] for r in env_rows}, METHODS):
            pts = sorted((float(r["threshold"]), 100.0 * float(r["mean"]))
                         for r in env_rows if r["method"] == method)
            ax.plot([p[0] for p in pts], [p[1] for p in pts], marker="o", lw=1.4, label=method)
        metric = env_rows[0]["metric"]
        if metric != "coverage":
            ax.xaxis.set_major_locator(MaxNLocator(integer=True))
        ax.set_xlabel(f"threshold on {metric}")
        ax.set_ylabel("episodes at or above (%)")
        ax.set_ylim(-3, 103)
        ax.set_title(f"{env} (H3)")
        ax.grid(alpha=0.3)
    axes[0][0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--csv-dir", required=True)
    parser.add_argument("--out", required=True)
    args = parser.parse_args()
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("report.py: matplotlib is not installed (Debian: apt-get install "
              "python3-matplotlib); no figures", file=sys.stderr)
        return NO_MATPLOTLIB

    os.makedirs(args.out, exist_ok=True)
    out = lambda name: os.path.join(args.out, name)  # noqa: E731
    reward = cells(read_csv(os.path.join(args.csv_dir, "reward.csv")))
    success = cells(read_csv(os.path.join(args.csv_dir, "success.csv")), scale=100.0)
    if reward:
        level_curves(plt, reward, "reward (mean ± std over seeds)", out("reward_vs_level.png"))
        heatmaps(plt, reward, "mean reward", "{:.1f}", out("reward_heatmap.png"))
        h3_bars(plt, reward, out("h3_bars.png"))
    if success:
        level_curves(plt, success, "success rate (%)", out("success_vs_level.png"))
        heatmaps(plt, success, "success rate (%)", "{:.0f}", out("success_heatmap.png"))
    threshold_curves(plt, read_csv(os.path.join(args.csv_dir, "threshold.csv")),
                     out("threshold_curves.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
