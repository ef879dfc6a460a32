#!/usr/bin/env python3
"""Plots a sweep's table (mrqp sweep): for each swept key, success (1) or not (0) of every
run against the key's value, and, with --figure, that column on a second axis."""
import argparse
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def number(s):
    try:
        return float(s)
    except ValueError:
        return None


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("csv")
    p.add_argument("png")
    p.add_argument("--key", action="append", default=[])
    p.add_argument("--figure")
    a = p.parse_args()
    with open(a.csv, newline="") as f:
        rows = list(csv.DictReader(f))
    keys = a.key or ["index"]
    fig, axes = plt.subplots(len(keys), 1, figsize=(7, 2.6 * len(keys)), squeeze=False)
    for ax, key in zip(axes[:, 0], keys):
        xs = [r[key] for r in rows]
        numeric = all(number(x) is not None for x in xs)
        # Words (a backend, a mode) are categories: one column each, the runs spread within it.
        cats = sorted(set(xs)) if not numeric else []
        pos = ([number(x) for x in xs] if numeric else
               [cats.index(x) + 0.3 * ((i % 7) / 6.0 - 0.5) for i, x in enumerate(xs)])
        ok = [1 if r["outcome"] == "success" else 0 for r in rows]
        colors = ["tab:green" if o else "tab:red" for o in ok]
        ax.scatter(pos, ok, c=colors, s=24, zorder=3)
        ax.set_ylim(-0.2, 1.2)
        ax.set_yticks([0, 1])
        ax.set_yticklabels(["failed", "success"])
        ax.set_xlabel(key)
        if not numeric:
            ax.set_xticks(range(len(cats)))
            ax.set_xticklabels(cats, fontsize=8)
        if a.figure and a.figure in rows[0]:
            vals = [number(r[a.figure]) for r in rows]
            pts = [(x, v) for x, v in zip(pos, vals) if v is not None]
            if pts:
                ax2 = ax.twinx()
                ax2.scatter([x for x, _ in pts], [v for _, v in pts], marker="x", color="tab:blue", s=20)
                ax2.set_ylabel(a.figure, color="tab:blue", fontsize=8)
        ax.set_title(f"{sum(ok)} of {len(ok)} succeeded against {key}", fontsize=9)
    fig.tight_layout()
    fig.savefig(a.png, dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main())
