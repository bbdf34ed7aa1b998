#!/usr/bin/python3
"""Plots of a `dep bench` sweep, called by `dep report` (docs/benchmarking.md).

Reads results.jsonl and each episode's coverage.csv and timing.json, writes into --out:
  exploration_rate.png  coverage against time, one panel per scenario, mean over seeds with a
                        min-max band, one line per planner (the paper's Fig. 7)
  replan_time.png       box plot of replanning CPU time per planner in the scenarios where any
                        planner replanned (Fig. 8 right)
  optimization.png      exploration time of dep against dep-noopt per scenario (Fig. 8 left),
                        when both were run
  plots.json            [{"file", "caption"}] for the report
Needs Debian's python3-matplotlib and python3-numpy.
"""

import argparse
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402
import numpy as np  # noqa: E402

ORDER = ["dep", "dep-noopt", "rhnbv", "aep", "frontier", "oracle"]
COLOURS = {"dep": "#d62728", "dep-noopt": "#ff9896", "rhnbv": "#1f77b4", "aep": "#2ca02c",
           "frontier": "#9467bd", "oracle": "#7f7f7f"}


def planner_key(p):
    return (ORDER.index(p) if p in ORDER else len(ORDER), p)


def read_coverage(path):
    t, c = [], []
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            t.append(float(row["time_s"]))
            c.append(float(row["coverage"]))
    return np.array(t), np.array(c)


def exploration_rate(rows, base, out):
    scenarios = sorted({r["scenario"] for r in rows})
    cols = min(3, len(scenarios))
    lines = math.ceil(len(scenarios) / cols)
    fig, axes = plt.subplots(lines, cols, figsize=(5.2 * cols, 3.6 * lines), squeeze=False)
    for k, scenario in enumerate(scenarios):
        ax = axes[k // cols][k % cols]
        mine = [r for r in rows if r["scenario"] == scenario]
        for planner in sorted({r["planner"] for r in mine}, key=planner_key):
            runs = [read_coverage(os.path.join(base, r["dir"], "coverage.csv"))
                    for r in mine if r["planner"] == planner]
            end = max(t[-1] for t, _ in runs)
            grid = np.linspace(0.0, end, 400)
            # After an episode ends its coverage stays where it was.
            curves = np.array([np.interp(grid, t, c, right=c[-1]) for t, c in runs])
            colour = COLOURS.get(planner)
            ax.plot(grid, 100 * curves.mean(axis=0), color=colour,
                    label=f"{planner} ({len(runs)})")
            ax.fill_between(grid, 100 * curves.min(axis=0), 100 * curves.max(axis=0),
                            color=colour, alpha=0.18, linewidth=0)
        ax.set_title(scenario)
        ax.set_xlabel("time [s]")
        ax.set_ylabel("coverage [%]")
        ax.set_ylim(0, 101)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="lower right")
    for k in range(len(scenarios), lines * cols):
        axes[k // cols][k % cols].axis("off")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "exploration_rate.png"), dpi=110)
    plt.close(fig)
    return {"file": "exploration_rate.png",
            "caption": "Exploration rate: coverage of the observable set against simulated time, "
                       "mean over seeds (line) and min-max band; (n) = runs."}


def replan_time(rows, base, out):
    data = {}
    for r in rows:
        with open(os.path.join(base, r["dir"], "timing.json")) as f:
            calls = json.load(f)["plan_calls"]
        ms = [c["cpu_ms"] for c in calls if c["replan"]]
        if ms:
            data.setdefault((r["scenario"], r["planner"]), []).extend(ms)
    if not data:
        return None
    scenarios = sorted({s for s, _ in data})
    # One panel per scenario (four to a row), one box per planner, on a shared log axis.
    cols = min(4, len(scenarios))
    lines = math.ceil(len(scenarios) / cols)
    fig, axes = plt.subplots(lines, cols, figsize=(3.6 * cols, 3.2 * lines), squeeze=False,
                             sharey=True)
    for k, s in enumerate(scenarios):
        ax = axes[k // cols][k % cols]
        planners = sorted({p for sc, p in data if sc == s}, key=planner_key)
        box = ax.boxplot([data[(s, p)] for p in planners], labels=planners, showfliers=True,
                         patch_artist=True, flierprops={"markersize": 2})
        for patch, p in zip(box["boxes"], planners):
            patch.set_facecolor(COLOURS.get(p, "#bcbd22"))
            patch.set_alpha(0.5)
        ax.set_yscale("log")
        ax.yaxis.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda v, _: f"{v:g}"))
        ax.yaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        ax.set_title(s)
        if k % cols == 0:
            ax.set_ylabel("replanning CPU time [ms]")
        ax.grid(alpha=0.3, axis="y")
        plt.setp(ax.get_xticklabels(), fontsize=8)
    for k in range(len(scenarios), lines * cols):
        axes[k // cols][k % cols].axis("off")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "replan_time.png"), dpi=110)
    plt.close(fig)
    return {"file": "replan_time.png",
            "caption": "Replanning time: measured CPU time of every replan call, all seeds "
                       "together (box: quartiles, whiskers: 1.5 IQR)."}


def optimization(rows, out):
    def times(planner, scenario):
        return [r["exploration_time_s"] if r["exploration_time_s"] is not None
                else r["duration_s"]
                for r in rows if r["planner"] == planner and r["scenario"] == scenario]
    scenarios = sorted({r["scenario"] for r in rows
                        if times("dep", r["scenario"]) and times("dep-noopt", r["scenario"])})
    if not scenarios:
        return None
    fig, ax = plt.subplots(figsize=(max(6.0, 1.2 * len(scenarios) + 2), 4.0))
    x = np.arange(len(scenarios))
    for k, planner in enumerate(["dep", "dep-noopt"]):
        vals = [times(planner, s) for s in scenarios]
        ax.bar(x + (k - 0.5) * 0.38, [np.mean(v) for v in vals], 0.38,
               yerr=[np.std(v, ddof=1) if len(v) > 1 else 0.0 for v in vals],
               color=COLOURS[planner], capsize=3,
               label="with refinement" if planner == "dep" else "without refinement")
    ax.set_xticks(x)
    ax.set_xticklabels(scenarios, fontsize=8)
    ax.set_ylabel("exploration time [s]")
    ax.grid(alpha=0.3, axis="y")
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, "optimization.png"), dpi=110)
    plt.close(fig)
    return {"file": "optimization.png",
            "caption": "DEP with and without the ESDF refinement: exploration time, mean and "
                       "standard deviation over seeds."}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--results", required=True, help="results.jsonl written by dep report")
    ap.add_argument("--out", required=True, help="folder for the PNGs and plots.json")
    a = ap.parse_args()
    base = os.path.dirname(os.path.abspath(a.results))
    with open(a.results) as f:
        rows = [json.loads(line) for line in f if line.strip()]
    os.makedirs(a.out, exist_ok=True)
    made = []
    if rows:
        for plot in (exploration_rate(rows, base, a.out), replan_time(rows, base, a.out),
                     optimization(rows, a.out)):
            if plot:
                made.append(plot)
    tmp = os.path.join(a.out, "plots.json.tmp")
    with open(tmp, "w") as f:
        json.dump(made, f, indent=2)
    os.replace(tmp, os.path.join(a.out, "plots.json"))
    print(f"bench_plots: {len(made)} plots in {a.out}", file=sys.stderr)


if __name__ == "__main__":
    main()
