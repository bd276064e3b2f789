#!/usr/bin/env python3
"""Renders docs/RESULTS.md from docs/RESULTS.md.in and the committed per-run results.

Every figure in the results document is computed here from results/<world>/report/runs.csv
(one row per run, written by `dcada report`), so that the prose cannot drift from the data.
The template is Markdown with {{ expression }} placeholders; an expression calls the functions
of class Doc below (mean, contrast, tables, wall times).

  deploy/results_doc.py            # writes docs/RESULTS.md
  deploy/results_doc.py --check    # exits 1 (with a diff) when docs/RESULTS.md is not current

Statistics: means over seeds with the sample standard deviation; contrasts are seed-paired
differences with two-sided 95% Student t intervals. Numbers are rounded once, from the CSV's
full precision.
"""
import argparse
import csv
import difflib
import json
import math
import os
import re
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
WORLDS = ("default", "paper")
ENVS = ("warehouse", "search_rescue", "mapping")
METHODS = ("dcada", "shared", "obs_norm", "local_ft", "random_perturb")
LEVELS = ("H0", "H1", "H2", "H3")
STRESSES = ("clean", "noise", "dropout", "delay", "combined")
ABLATIONS = ("no_crn", "m1", "m4", "always_best", "short_tc", "long_tc")
MAIN_SEEDS = tuple(range(5))
TEN_SEEDS = tuple(range(10))

# two-sided 95% Student t quantiles (0.975) for 1..30 degrees of freedom
T975 = [12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179,
        2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064,
        2.060, 2.056, 2.052, 2.048, 2.045, 2.042]

METRICS = {"reward": "mean_reward", "success": "success_rate", "progress": "mean_progress",
           "episodes": "episodes", "accepted": "accepted_updates"}


def decimals_for(metric, env):
    """one precision per metric and environment, so that a column reads alike"""
    if metric == "progress":
        return 3
    if metric in ("episodes", "accepted"):
        return 0
    if metric == "reward" and env == "mapping":
        return 0
    return 1


def scale_for(metric):
    return 100.0 if metric == "success" else 1.0


def fixed(value, decimals, sign=False):
    text = f"{value:+.{decimals}f}" if sign else f"{value:.{decimals}f}"
    if float(text) == 0:  # no "-0.0"
        text = text.replace("-", "+" if sign else "")
    return text


def md_table(header, rows, align=None):
    """a Markdown table: header cells, rows of cells, per-column alignment ('---' or '---:')"""
    align = align or ["---"] * len(header)
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join(align) + "|"]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


def mean_std(values):
    n = len(values)
    m = sum(values) / n
    s = math.sqrt(sum((v - m) ** 2 for v in values) / (n - 1)) if n > 1 else 0.0
    return m, s


def paired_ci(diffs):
    n = len(diffs)
    m, s = mean_std(diffs)
    if n < 2:
        return m, None, None
    half = T975[min(n - 1, len(T975)) - 1] * s / math.sqrt(n)
    return m, m - half, m + half


class Doc:
    def __init__(self, root, allow_missing=False):
        self.root = root
        self.allow_missing = allow_missing
        self.runs = {}
        # "before": the default world's runs of the previous release (LayerNorm gain in phi,
        # short_tc 0.125 T), kept to show what the adapter fix changed
        paths = {w: os.path.join(root, "results", w, "report", "runs.csv") for w in WORLDS}
        paths["before"] = os.path.join(root, "results", "default", "before_adapter_fix", "runs.csv")
        for world, path in paths.items():
            if os.path.exists(path):
                with open(path, newline="") as f:
                    self.runs[world] = list(csv.DictReader(f))

    # -- selection ---------------------------------------------------------------------------
    def values(self, world, env, method, level="H3", stress="clean", ablation="none",
               metric="reward", seeds=MAIN_SEEDS, require=True):
        """{seed: value} of the runs of one cell: every one of `seeds` (else an error, unless
        require is False), one run each"""
        col = METRICS[metric]
        out = {}
        for r in self.runs.get(world, []):
            if (r["env"], r["method"], r["level"], r["stress"], r["ablation"]) != (
                    env, method, level, stress, ablation):
                continue
            seed = int(r["seed"])
            if seed not in seeds:
                continue
            if seed in out:
                raise SystemExit(f"results_doc: {world}: two runs of {env} {level} {method} "
                                 f"{ablation} {stress} seed {seed}")
            if r[col] == "":
                raise SystemExit(f"results_doc: {world}: {env} {level} {method} {ablation} "
                                 f"{stress} seed {seed} has no {col}")
            out[seed] = float(r[col]) * scale_for(metric)
        if require and len(out) != len(seeds) and not self.allow_missing:
            missing = sorted(set(seeds) - set(out))
            raise SystemExit(f"results_doc: {world}: {env} {level} {method} {ablation} {stress}: "
                             f"no run for seeds {missing} (the suite is incomplete)")
        return out

    def has(self, world, **cell):
        return bool(self.values(world, require=False, **cell))

    # -- numbers -----------------------------------------------------------------------------
    def mean(self, world, env, method, metric="reward", **cell):
        v = self.values(world, env, method, metric=metric, **cell)
        if not v:
            return "–"
        m, _ = mean_std(list(v.values()))
        return fixed(m, decimals_for(metric, env))

    def cell(self, world, env, method, metric="reward", **cell):
        """mean ± std over seeds"""
        v = self.values(world, env, method, metric=metric, **cell)
        if not v:
            return "–"
        m, s = mean_std(list(v.values()))
        d = decimals_for(metric, env)
        return f"{fixed(m, d)} ± {fixed(s, d)}"

    def diff(self, world, env, method, baseline, metric="reward", base_cell=None, **cell):
        """seed-paired mean difference method minus baseline: (mean, lo, hi, n)"""
        a = self.values(world, env, method, metric=metric, **cell)
        bc = dict(cell)
        bc.update(base_cell or {})
        b = self.values(world, env, baseline, metric=metric, **bc)
        seeds = sorted(set(a) & set(b))
        if not seeds:
            return None
        return paired_ci([a[s] - b[s] for s in seeds]) + (len(seeds),)

    def contrast(self, world, env, method="dcada", baseline="shared", metric="reward",
                 base_cell=None, bold=True, **cell):
        """'+822 [543, 1101]' (bold when the interval excludes 0)"""
        d = self.diff(world, env, method, baseline, metric, base_cell, **cell)
        if d is None:
            return "–"
        m, lo, hi, n = d
        dec = decimals_for(metric, env)
        if lo is None:
            return f"{fixed(m, dec, True)} (n=1)"
        text = f"{fixed(m, dec, True)} [{fixed(lo, dec)}, {fixed(hi, dec)}]"
        return f"**{text}**" if bold and (lo > 0 or hi < 0) else text

    def stress_range(self, world, env, baseline="shared", metric="reward"):
        """'from <smallest contrast> (condition) to <largest> (condition)' over the conditions"""
        ds = [(self.diff(world, env, "dcada", baseline, metric, stress=c)[0], c) for c in STRESSES]
        lo, hi = min(ds), max(ds)
        return (f"from {self.contrast(world, env, 'dcada', baseline, metric, stress=lo[1])} "
                f"({lo[1]}) to {self.contrast(world, env, 'dcada', baseline, metric, stress=hi[1])} "
                f"({hi[1]})")

    def stress_span(self, world, env, method, metric="reward"):
        """'lo–hi': the smallest and largest mean over the five stress conditions"""
        ms = [mean_std(list(self.values(world, env, method, metric=metric, stress=c).values()))[0]
              for c in STRESSES]
        d = decimals_for(metric, env)
        return f"{fixed(min(ms), d)}–{fixed(max(ms), d)}"

    def recovered(self, world, env, level, method="dcada"):
        """how much of the shared policy's loss from H0 to `level` the method wins back, in %"""
        h0 = mean_std(list(self.values(world, env, "shared", level="H0").values()))[0]
        lv = mean_std(list(self.values(world, env, "shared", level=level).values()))[0]
        m = mean_std(list(self.values(world, env, method, level=level).values()))[0]
        return f"{100.0 * (m - lv) / (h0 - lv):.0f}%"

    def sign(self, world, env, method="dcada", baseline="shared", metric="reward", **cell):
        """'higher', 'lower' or 'not distinguishable from'"""
        d = self.diff(world, env, method, baseline, metric, **cell)
        if d is None or d[1] is None:
            return "not measured against"
        _, lo, hi, _ = d
        return "higher than" if lo > 0 else "lower than" if hi < 0 else "not distinguishable from"

    # -- tables ------------------------------------------------------------------------------
    def main_table(self, world, metric="reward"):
        return md_table(["env", "method", *LEVELS],
                        [[env, method, *(self.cell(world, env, method, metric, level=l)
                                         for l in LEVELS)]
                         for env in ENVS for method in METHODS])

    def contrast_table(self, world, baseline="shared"):
        return md_table(["env", "level", "Δ reward [95% CI]", "Δ success, pp [95% CI]"],
                        [[env, level,
                          self.contrast(world, env, "dcada", baseline, "reward", level=level),
                          self.contrast(world, env, "dcada", baseline, "success", level=level)]
                         for env in ENVS for level in LEVELS])

    def ten_seed_table(self, world):
        rows = ["| env | baseline | seeds | Δ reward [95% CI] | Δ success, pp [95% CI] |",
                "|---|---|---:|---|---|"]
        for env in ENVS:
            for base in ("shared", "obs_norm", "local_ft", "random_perturb"):
                d = self.diff(world, env, "dcada", base, "reward", seeds=TEN_SEEDS)
                n = d[3] if d else 0
                rows.append(f"| {env} | {base} | {n} | "
                            f"{self.contrast(world, env, 'dcada', base, 'reward', seeds=TEN_SEEDS)} | "
                            f"{self.contrast(world, env, 'dcada', base, 'success', seeds=TEN_SEEDS)} |")
        return "\n".join(rows)

    def ablation_table(self, world):
        rows = ["| env | variant | seeds | episodes/run | reward | success (%) | accepted/run | "
                "Δ reward [95% CI] | Δ success, pp [95% CI] |",
                "|---|---|---:|---:|---|---|---:|---|---|"]
        for env in ("mapping", "search_rescue"):
            for ab in ("none",) + ABLATIONS:
                if not self.has(world, env=env, method="dcada", ablation=ab):
                    continue
                n = len(self.values(world, env, "dcada", ablation=ab))
                base = {"ablation": "none"}
                delta_r = "" if ab == "none" else self.contrast(
                    world, env, "dcada", "dcada", "reward", base_cell=base, ablation=ab)
                delta_s = "" if ab == "none" else self.contrast(
                    world, env, "dcada", "dcada", "success", base_cell=base, ablation=ab)
                rows.append(
                    f"| {env} | {'full' if ab == 'none' else ab} | {n} | "
                    f"{self.mean(world, env, 'dcada', 'episodes', ablation=ab)} | "
                    f"{self.cell(world, env, 'dcada', 'reward', ablation=ab)} | "
                    f"{self.cell(world, env, 'dcada', 'success', ablation=ab)} | "
                    f"{self.mean(world, env, 'dcada', 'accepted', ablation=ab)} | "
                    f"{delta_r} | {delta_s} |")
        return "\n".join(rows)

    def stress_table(self, world, metric="reward"):
        rows = ["| env | method | " + " | ".join(STRESSES) + " |", "|---|---|" + "---|" * 5]
        for env in ("mapping", "search_rescue"):
            for method in ("dcada", "shared", "local_ft", "obs_norm"):
                cells = [self.cell(world, env, method, metric, stress=s) for s in STRESSES]
                rows.append(f"| {env} | {method} | " + " | ".join(cells) + " |")
        return "\n".join(rows)

    def stress_contrast_table(self, world):
        rows = ["| env | stress | Δ reward vs shared [95% CI] | Δ success vs shared, pp | "
                "Δ reward vs obs_norm [95% CI] |", "|---|---|---|---|---|"]
        for env in ("mapping", "search_rescue"):
            for s in STRESSES:
                rows.append(f"| {env} | {s} | "
                            f"{self.contrast(world, env, 'dcada', 'shared', 'reward', stress=s)} | "
                            f"{self.contrast(world, env, 'dcada', 'shared', 'success', stress=s)} | "
                            f"{self.contrast(world, env, 'dcada', 'obs_norm', 'reward', stress=s)} |")
        return "\n".join(rows)

    def world_table(self, metric="reward", level="H3"):
        """the two worlds side by side at one level"""
        return md_table(["env", "method", "default", "paper"],
                        [[env, method, self.cell("default", env, method, metric, level=level),
                          self.cell("paper", env, method, metric, level=level)]
                         for env in ENVS for method in METHODS])

    def bytes_table(self, world):
        """scalar feedback per run, both conventions, mapping H3 clean"""
        rows = ["| env | method | team-channel returns (bytes/run) | published convention, 8 B per "
                "rollout (bytes/run) |", "|---|---|---:|---:|"]
        for env in ENVS:
            for method in METHODS:
                rec = [r for r in self.runs.get(world, []) if (r["env"], r["method"], r["level"],
                       r["stress"], r["ablation"]) == (env, method, "H3", "clean", "none")
                       and int(r["seed"]) in MAIN_SEEDS]
                if not rec and self.allow_missing:
                    continue
                if len(rec) != len(MAIN_SEEDS):
                    raise SystemExit(f"results_doc: {world}: {env} H3 {method}: "
                                     f"{len(rec)} runs of seeds 0-4")
                tb = sum(float(r["scalar_feedback_bytes"]) for r in rec) / len(rec)
                pub = ("–" if "published_feedback_bytes" not in rec[0] else
                       f"{sum(float(r['published_feedback_bytes']) for r in rec) / len(rec):,.0f}")
                rows.append(f"| {env} | {method} | {tb:,.0f} | {pub} |")
        return "\n".join(rows)

    def diff_text(self, env, method, level, metric="reward"):
        """the default world now minus before the adapter fix, paired by seed"""
        a = self.values("default", env, method, level=level, metric=metric)
        b = self.values("before", env, method, level=level, metric=metric)
        m, lo, hi = paired_ci([a[x] - b[x] for x in sorted(a)])
        d = decimals_for(metric, env)
        text = f"{fixed(m, d, True)} [{fixed(lo, d)}, {fixed(hi, d)}]"
        return f"**{text}**" if lo > 0 or hi < 0 else text

    def change_table(self, methods=("dcada", "random_perturb", "shared")):
        """the default world now minus before the adapter fix, same seeds (paired)"""
        rows = ["| env | method | level | reward before | reward now | Δ reward [95% CI] | "
                "Δ success, pp [95% CI] |", "|---|---|---|---|---|---|---|"]
        for env in ENVS:
            for method in methods:
                for level in LEVELS:
                    a = self.values("default", env, method, level=level)
                    b = self.values("before", env, method, level=level)
                    seeds = sorted(set(a) & set(b))
                    cells = []
                    for metric in ("reward", "success"):
                        va = self.values("default", env, method, level=level, metric=metric)
                        vb = self.values("before", env, method, level=level, metric=metric)
                        m, lo, hi = paired_ci([va[x] - vb[x] for x in seeds])
                        d = decimals_for(metric, env)
                        if all(va[x] == vb[x] for x in seeds):
                            cells.append(f"{fixed(m, d, True)} (identical)")
                        elif lo is None:
                            cells.append(fixed(m, d, True))
                        else:
                            t = f"{fixed(m, d, True)} [{fixed(lo, d)}, {fixed(hi, d)}]"
                            cells.append(f"**{t}**" if lo > 0 or hi < 0 else t)
                    rows.append(f"| {env} | {method} | {level} | "
                                f"{self.cell('before', env, method, level=level)} | "
                                f"{self.cell('default', env, method, level=level)} | "
                                f"{cells[0]} | {cells[1]} |")
        return "\n".join(rows)

    # -- files -------------------------------------------------------------------------------
    def wall(self, world, plan):
        """wall time of a committed sweep record: '1,480 s (296 runs)'"""
        path = os.path.join(self.root, "results", world, "sweeps", plan + ".json")
        if not os.path.exists(path):
            return "(not run)"
        with open(path) as f:
            j = json.load(f)
        t = j["totals"]
        return f"{j['wall_seconds']:,.0f} s ({t['finished']} runs run, {t['skipped']} already there)"

    def include(self, path):
        full = os.path.join(self.root, path)
        if not os.path.exists(full):
            return f"({path}: not generated)"
        with open(full) as f:
            return f.read().strip()


def self_test():
    """the statistics and the rounding on known values"""
    m, lo, hi = paired_ci([1.0, 2.0, 3.0, 4.0, 5.0])
    assert m == 3.0 and abs(lo - 1.0368) < 1e-3 and abs(hi - 4.9632) < 1e-3, (m, lo, hi)
    assert mean_std([2.0, 4.0]) == (3.0, math.sqrt(2.0))
    assert fixed(309.249, 1) == "309.2" and fixed(-0.04, 1, True) == "+0.0"
    assert fixed(7.75, 1, True) == "+7.8" and fixed(-3.0, 0) == "-3"
    print("results_doc: self test passed")
    return 0


def render(root, template, allow_missing=False):
    doc = Doc(root, allow_missing)
    names = {k: getattr(doc, k) for k in dir(doc) if not k.startswith("_")}
    names.update({"ENVS": ENVS, "METHODS": METHODS, "LEVELS": LEVELS, "TEN_SEEDS": TEN_SEEDS,
                  "MAIN_SEEDS": MAIN_SEEDS})

    def substitute(m):
        try:
            return str(eval(m.group(1), {"__builtins__": {}}, names))  # noqa: S307 (our template)
        except Exception as e:  # a broken placeholder names itself
            raise SystemExit(f"results_doc: {{{{ {m.group(1).strip()} }}}}: {e}")

    header = ("<!-- generated by deploy/results_doc.py from docs/RESULTS.md.in and "
              "results/*/report/runs.csv: edit the template, then run the script -->\n")
    return header + re.sub(r"\{\{(.*?)\}\}", substitute, template, flags=re.S)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--check", action="store_true",
                    help="exit 1 with a diff when the output file is not what the template gives")
    ap.add_argument("--template", default=os.path.join(ROOT, "docs", "RESULTS.md.in"))
    ap.add_argument("--out", default=os.path.join(ROOT, "docs", "RESULTS.md"))
    ap.add_argument("--root", default=ROOT, help="source tree holding results/")
    ap.add_argument("--self-test", action="store_true", help="check the statistics and exit")
    ap.add_argument("--draft", action="store_true",
                    help="render cells without runs as '–' instead of failing (not with --check)")
    args = ap.parse_args()
    if args.self_test:
        return self_test()
    if args.draft and args.check:
        ap.error("--draft renders an incomplete page; it cannot be checked")
    with open(args.template) as f:
        text = render(args.root, f.read(), args.draft)
    if args.check:
        with open(args.out) as f:
            current = f.read()
        if current != text:
            sys.stdout.writelines(difflib.unified_diff(
                current.splitlines(True), text.splitlines(True), args.out, "rendered"))
            print(f"results_doc: {args.out} is not current; run deploy/results_doc.py")
            return 1
        print(f"results_doc: {args.out} is current")
        return 0
    tmp = args.out + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, args.out)
    print(f"results_doc: wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
