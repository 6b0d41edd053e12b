"""``python -m train.curve DIR``: the training curve of a run as ``DIR/curve.png``, from
its Monitor CSVs (``train_<start>.monitor.csv``): episode return, success and
loss-of-control rates (rolling over 2,000 episodes) against training steps.

These are the *stochastic* training episodes; the deterministic policy that
``agents.evaluate`` drives can differ either way (the README gives both for the
shipped models).
"""

from __future__ import annotations

import argparse
import csv
import sys
from pathlib import Path

import numpy as np

WINDOW = 2000  # episodes in the rolling means


def read_monitor(run: Path) -> dict[str, np.ndarray]:
    """Every episode of every segment, in order: return, length (steps), success, loss."""
    files = sorted(
        run.glob("train_*.monitor.csv"), key=lambda p: int(p.stem.split("_")[1].split(".")[0])
    )
    if not files:
        raise FileNotFoundError(f"no train_*.monitor.csv in {run}")
    r, steps, succ, loss = [], [], [], []
    for f in files:
        with f.open() as fh:
            next(fh)  # the JSON header line
            for row in csv.DictReader(fh):
                r.append(float(row["r"]))
                steps.append(int(row["l"]))
                succ.append(row["is_success"] == "True")
                loss.append(row["loss_of_control"] not in ("", "None"))
    return {
        "r": np.array(r),
        "l": np.array(steps),
        "success": np.array(succ),
        "loss": np.array(loss),
    }


def rolling(x: np.ndarray, n: int) -> np.ndarray:
    c = np.cumsum(np.insert(x.astype(float), 0, 0.0))
    k = np.minimum(np.arange(1, x.size + 1), n)
    return (c[1:] - c[np.arange(1, x.size + 1) - k]) / k


def plot(run: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    m = read_monitor(run)
    steps = np.cumsum(m["l"])  # approximate: episodes end in parallel over the batch
    fig, (a, b) = plt.subplots(2, 1, figsize=(7, 5.5), sharex=True)
    a.plot(steps, rolling(m["r"], WINDOW), color="tab:blue")
    a.set_ylabel("episode return")
    a.grid(alpha=0.3)
    b.plot(steps, 100 * rolling(m["success"], WINDOW), label="success", color="tab:green")
    b.plot(steps, 100 * rolling(m["loss"], WINDOW), label="loss of control", color="tab:red")
    b.set_ylabel("% of episodes")
    b.set_xlabel("training steps (episode steps summed)")
    b.set_ylim(0, 100)
    b.grid(alpha=0.3)
    b.legend()
    a.set_title(f"{run.name}: stochastic training episodes, rolling over {WINDOW}")
    fig.tight_layout()
    out = run / "curve.png"
    fig.savefig(out, dpi=100)
    plt.close(fig)
    return out


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m train.curve", description=__doc__.split("\n\n")[0])
    p.add_argument("run", type=Path, metavar="RUN_DIR", help="a python -m train.ppo --out DIR")
    args = p.parse_args(argv)
    try:
        print(f"wrote {plot(args.run)}")
    except FileNotFoundError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
