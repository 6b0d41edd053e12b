"""``python -m train.curve DIR``: the training curve of a run as ``DIR/curve.png``, from
its Monitor CSVs (``train_<start>.monitor.csv``): episode return, and the rates of the
episodes' ends, success, loss of control, cone strike and time-out (rolling means, they
sum to 100%), against training steps. ``python -m train.ppo``
writes it at the end of every run.

The window follows the run's length (:func:`window_for`: a twentieth of its episodes,
50 to 2,000), and the curve starts where the first window is full, so a short run is
not drawn as a ramp from the mean of its first, untrained episodes.

These are the *stochastic* training episodes; the deterministic policy that
``agents.evaluate`` drives can differ either way (docs/training.md gives both for the
shipped models).
"""

from __future__ import annotations

import argparse
import csv
import sys
from pathlib import Path

import numpy as np

#: episodes in the rolling means: a twentieth of the run, within these bounds
WINDOW_SHARE, WINDOW_MIN, WINDOW_MAX = 1 / 20, 50, 2000


#: the ends drawn: (read_monitor's key, label, colour)
ENDS = (
    ("success", "success", "tab:green"),
    ("loss", "loss of control", "tab:red"),
    ("strike", "cone strike", "tab:orange"),
    ("timeout", "time-out", "tab:grey"),
)


def window_for(episodes: int) -> int:
    """Episodes in the rolling means of a run of ``episodes`` episodes: a twentieth of
    them (a resolution of 5% of the run), at least 50 (a rate's standard error at most
    0.071) and at most 2,000, never more than the run has."""
    share = round(episodes * WINDOW_SHARE)
    return max(1, min(episodes, max(WINDOW_MIN, min(WINDOW_MAX, share))))


def _segment_start(path: Path) -> int:
    return int(path.stem.split("_")[1].split(".")[0])


def read_monitor(run: Path) -> dict[str, np.ndarray]:
    """Every episode of every segment, in order: return, length (steps), how it ended
    (``success``, ``loss``, ``strike``: its last step's ``failure`` is a cone strike,
    never in CSVs written before that column; ``timeout``: none of them), and ``step``:
    the training step it ended at, approximately (its segment's first step, from the
    file name, plus the steps of the segment's episodes ended so far: the episodes still
    running in the batch are not counted)."""
    files = sorted(run.glob("train_*.monitor.csv"), key=_segment_start)
    if not files:
        raise FileNotFoundError(f"no train_*.monitor.csv in {run}")
    r, steps, succ, loss, strike, at = [], [], [], [], [], []
    for f in files:
        done = _segment_start(f)
        with f.open() as fh:
            next(fh)  # the JSON header line
            for row in csv.DictReader(fh):
                r.append(float(row["r"]))
                steps.append(int(row["l"]))
                succ.append(row["is_success"] == "True")
                loss.append(row["loss_of_control"] not in ("", "None"))
                strike.append(row.get("failure") == "cone_strike" and not loss[-1])
                done += steps[-1]
                at.append(done)
    ends = {k: np.array(v, dtype=bool) for k, v in (("success", succ), ("loss", loss))}
    ends["strike"] = np.array(strike, dtype=bool)
    ends["timeout"] = ~(ends["success"] | ends["loss"] | ends["strike"])
    return {"r": np.array(r), "l": np.array(steps, dtype=int), **ends, "step": np.array(at)}


def rolling(x: np.ndarray, n: int) -> np.ndarray:
    c = np.cumsum(np.insert(x.astype(float), 0, 0.0))
    k = np.minimum(np.arange(1, x.size + 1), n)
    return (c[1:] - c[np.arange(1, x.size + 1) - k]) / k


def plot(run: Path, window: int | None = None) -> Path:
    """Draw ``run/curve.png``, rolling over ``window`` episodes (default
    :func:`window_for` the run's episodes); returns its path."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    m = read_monitor(run)
    n = m["r"].size
    if n == 0:
        raise FileNotFoundError(f"no episode ended in the monitor files of {run}")
    window = min(window or window_for(n), n)
    full = slice(window - 1, None)  # from the first full window on
    steps = m["step"][full]
    fig, (a, b) = plt.subplots(2, 1, figsize=(7, 5.5), sharex=True)
    style = {"marker": "o"} if steps.size == 1 else {}
    a.plot(steps, rolling(m["r"], window)[full], color="tab:blue", **style)
    a.set_ylabel("episode return")
    a.grid(alpha=0.3)
    for key, label, colour in ENDS:
        b.plot(steps, 100 * rolling(m[key], window)[full], label=label, color=colour, **style)
    b.set_ylabel("% of episodes")
    b.set_xlabel("training steps")
    b.set_ylim(0, 100)
    b.grid(alpha=0.3)
    b.legend()
    a.set_title(f"{run.name}: stochastic training episodes ({n:,}), rolling over {window:,}")
    fig.tight_layout()
    out = run / "curve.png"
    fig.savefig(out, dpi=100)
    plt.close(fig)
    return out


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m train.curve", description=__doc__.split("\n\n")[0])
    p.add_argument("run", type=Path, metavar="RUN_DIR", help="a python -m train.ppo --out DIR")
    p.add_argument(
        "--window", type=int, help="episodes in the rolling means (default: from the run's length)"
    )
    args = p.parse_args(argv)
    if args.window is not None and args.window < 1:
        p.error(f"--window must be a positive integer, got {args.window}")
    try:
        print(f"wrote {plot(args.run, args.window)}")
    except FileNotFoundError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
