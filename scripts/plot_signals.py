#!/usr/bin/env python3
"""Draws signals over time into a PNG, one panel per signal, runs overlaid.

`mrqp plot` decodes the LCM logs and calls this script with one CSV file per (log, signal)
(header `time,<signal>`, then one sample per line). It can be called by hand too:

    plot_signals.py --out fig.png [--title T] --series FILE LABEL SIGNAL UNIT [--series ...]
                    [--event TIME LABEL ...] [--phase START END LABEL ...]

Each panel is titled by its signal; one log's label becomes the figure's title (several logs
get a legend). Events (the controller's contact events) are dashed vertical lines labelled
at the top panel; phases (FSM states other than tracking) are shaded spans named there too.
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


PHASE_COLORS = ["#fde0c5", "#d5e8f8", "#dcf0d5", "#f3d9ef", "#fff3b0"]


def draw_marks(ax, events, phases, top):
    """Phases shaded and events as dashed lines; their labels on the top panel only."""
    for k, (start, end, label) in enumerate(phases):
        start, end = float(start), float(end)
        ax.axvspan(start, end, color=PHASE_COLORS[k % len(PHASE_COLORS)], alpha=0.6, lw=0)
        if top:  # inside the span, at its foot: the events' labels are above the panel
            ax.text(start, 0.03, " " + label, transform=ax.get_xaxis_transform(),
                    fontsize="x-small", ha="left", va="bottom", color="0.3", clip_on=True)
    for time, label in events:
        time = float(time)
        ax.axvline(time, color="0.3", linestyle="--", linewidth=0.8)
        if top:
            ax.text(time, 1.02, label, transform=ax.get_xaxis_transform(), rotation=35,
                    fontsize="x-small", ha="left", va="bottom")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", required=True, help="PNG file to write")
    parser.add_argument("--title", default="", help="figure title")
    parser.add_argument("--series", nargs=4, action="append", required=True,
                        metavar=("CSV", "LABEL", "SIGNAL", "UNIT"), help="one curve")
    parser.add_argument("--event", nargs=2, action="append", default=[],
                        metavar=("TIME", "LABEL"), help="a labelled vertical line")
    parser.add_argument("--phase", nargs=3, action="append", default=[],
                        metavar=("START", "END", "LABEL"), help="a shaded, labelled span")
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

    labels = {label for _, label, _, _ in args.series}
    marks = bool(args.event or args.phase)
    fig, axes = plt.subplots(len(panels), 1, sharex=True, squeeze=False,
                             figsize=(8, 2.6 * len(panels) + (1.6 if marks else 0.6)))
    for row, (ax, (signal, panel)) in enumerate(zip(axes[:, 0], panels.items())):
        draw_marks(ax, args.event, args.phase, top=row == 0)
        for csv_file, label in panel["curves"]:
            t, v = read_csv(csv_file)
            ax.plot(t, v, label=label, linewidth=1.2)
        ax.set_ylabel(panel["unit"])
        ax.grid(True, alpha=0.3)
        # Absolute values on the axis: an offset ("+1.9e2") hides the force a foot carries.
        ax.ticklabel_format(axis="y", useOffset=False)
        if len(panel["curves"]) > 1:
            ax.legend(loc="best", fontsize="small")
        # Titled by what it shows, inside the panel: above it are the event labels.
        ax.text(0.01, 0.96, signal, transform=ax.transAxes, va="top", ha="left",
                fontweight="bold", fontsize="small",
                bbox=dict(facecolor="white", alpha=0.75, linewidth=0))
    axes[-1, 0].set_xlabel("time (s)")
    title = args.title or (next(iter(labels)) if len(labels) == 1 else "")
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(args.out, dpi=args.dpi)
    return 0


if __name__ == "__main__":
    sys.exit(main())
