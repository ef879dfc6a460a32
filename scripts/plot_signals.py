#!/usr/bin/env python3
"""Draws signals over time into a PNG, one panel per signal, runs overlaid.

`mrqp plot` decodes the LCM logs and calls this script with one CSV file per (log, signal)
(header `time,<signal>`, then one sample per line). It can be called by hand too:

    plot_signals.py --out fig.png [--title T] --series FILE LABEL SIGNAL UNIT [--series ...]
"""
import argparse
import csv
import sys


def read_csv(path):
    times, values = [], []
    with open(path, newline="") as f:
        rows = csv.reader(f)
        next(rows, None)
        for row in rows:
            if len(row) >= 2:
                times.append(float(row[0]))
                values.append(float(row[1]))
    return times, values


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", required=True, help="PNG file to write")
    parser.add_argument("--title", default="", help="figure title")
    parser.add_argument("--series", nargs=4, action="append", required=True,
                        metavar=("CSV", "LABEL", "SIGNAL", "UNIT"), help="one curve")
    parser.add_argument("--dpi", type=int, default=120)
    args = parser.parse_args()

    try:
        import matplotlib
        matplotlib.use("Agg")  # files only: no display needed
        import matplotlib.pyplot as plt
    except ImportError as e:
        sys.exit(f"plot_signals.py: matplotlib is missing ({e}); install python3-matplotlib")

    # Panels in the order signals first appear; curves of one signal share a panel.
    panels = {}
    for csv_file, label, signal, unit in args.series:
        panels.setdefault(signal, {"unit": unit, "curves": []})["curves"].append((csv_file, label))

    fig, axes = plt.subplots(len(panels), 1, sharex=True, squeeze=False,
                             figsize=(8, 2.6 * len(panels) + 0.6))
    for ax, (signal, panel) in zip(axes[:, 0], panels.items()):
        for csv_file, label in panel["curves"]:
            t, v = read_csv(csv_file)
            ax.plot(t, v, label=label, linewidth=1.2)
        ax.set_ylabel(f"{signal} ({panel['unit']})" if panel["unit"] else signal)
        ax.grid(True, alpha=0.3)
        # Absolute values on the axis: an offset ("+1.9e2") hides the force a foot carries.
        ax.ticklabel_format(axis="y", useOffset=False)
        if len(panel["curves"]) > 1:
            ax.legend(loc="best", fontsize="small")
        else:
            ax.set_title(panel["curves"][0][1], fontsize="small")
    axes[-1, 0].set_xlabel("time (s)")
    if args.title:
        fig.suptitle(args.title)
    fig.tight_layout()
    fig.savefig(args.out, dpi=args.dpi)
    return 0


if __name__ == "__main__":
    sys.exit(main())
