"""The example of docs/python.md as a script: an emotion sweep of one sentence into a pandas DataFrame of stroke
offsets, and a matplotlib plot of one joint's trajectory with the word onsets (docs/images/python-trajectory.png).

    PYTHONPATH=build/python python3 docs/python_example.py              # prints the table, remakes the plot
    PYTHONPATH=build/python python3 docs/python_example.py --plot OUT.png

Needs pandas and matplotlib (Debian: python3-pandas, python3-matplotlib); tests/python/test_docs_example.py runs it.
"""

import argparse
import os

import matplotlib

matplotlib.use("Agg")  # no display: the plot goes to a file
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

import gesture

TEXT = "When I was young, we climbed a huge mountain, and the view from the top was absolutely wonderful."
PLOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "images", "python-trajectory.png")


def sweep(text=TEXT):
    """One row per gesture of `text` rendered in each of the 8 emotions: where its stroke landed."""
    rows = []
    for emotion in gesture.EMOTIONS:
        with gesture.render(text, emotion, video=False) as r:  # simulate and measure only; temporary folder
            for g in r.timing["gestures"]:
                rows.append({"emotion": emotion, "word": g["word"], "clip": g["clip"],
                             "onset_ms": g["word_onset_ms"], "offset_ms": g["delta_ms"], "band": g["band"]})
    return pd.DataFrame(rows)


def plot(path, text=TEXT, emotion="joy", joint="neck_pitch"):
    """The joint's simulated trajectory, a line at each word onset, a dot at each stroke on that joint."""
    with gesture.render(text, emotion, video=False) as r:
        angle = r.joint(joint)
        fig, ax = plt.subplots(figsize=(10, 3.4), dpi=100)
        ax.plot(r.times, angle, color="tab:blue", lw=1.6, label=f"{joint} (simulated)")
        top = angle.max() + 0.25 * np.ptp(angle)
        for w in r.words:
            onset = w.start_ms / 1000.0
            ax.axvline(onset, color="0.8", lw=0.8, zorder=0)
            ax.text(onset, top, w.text, rotation=60, fontsize=8, ha="left", va="bottom")
        strokes = [g for g in r.timing["gestures"] if g["stroke_joint"] == joint]
        times = np.array([g["sim_stroke_ms"] for g in strokes]) / 1000.0
        ax.plot(times, np.interp(times, r.times, angle), "o", color="tab:red", label="measured stroke")
        ax.set_xlabel("time (s)")
        ax.set_ylabel("angle (rad)")
        ax.set_ylim(angle.min() - 0.1 * np.ptp(angle), top + 0.45 * np.ptp(angle))
        ax.set_title(f"{emotion}: \u201c{text}\u201d", fontsize=9, pad=8)
        ax.legend(loc="lower right", fontsize=8)
        fig.tight_layout()
        # No software version in the file, so the same plot is the same bytes.
        fig.savefig(path, metadata={"Software": None})
        plt.close(fig)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--plot", default=PLOT, help="where to write the plot (default: %(default)s)")
    args = parser.parse_args()
    offsets = sweep()
    print(offsets.groupby("emotion", sort=False)["offset_ms"].agg(["count", "mean", "min", "max"]).round(1))
    plot(args.plot)
    print(f"wrote {args.plot}")


if __name__ == "__main__":
    main()
