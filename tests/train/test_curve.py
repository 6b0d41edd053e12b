"""``python -m train.curve``: the Monitor CSVs of a run's segments, read in step order,
rolled and drawn."""

from __future__ import annotations

import numpy as np

from tests.images import TAB, mask_of, read_png
from train import curve

#: curve.png: 7 x 5.5 in at 100 dpi
SIZE = (700, 550)


def _monitor(path, rows):
    lines = ['#{"t_start": 0, "env_id": "CVRT-Corner-v0"}', "r,l,t,is_success,loss_of_control"]
    lines += [f"{r},{n},0.0,{ok},{loss}" for r, n, ok, loss in rows]
    path.write_text("\n".join(lines) + "\n")


def test_segments_are_joined_in_step_order_and_drawn(tmp_path):
    # the second segment (from step 1000) sorts after the first despite its name
    _monitor(tmp_path / "train_1000.monitor.csv", [(5.0, 30, True, "None")])
    _monitor(tmp_path / "train_0.monitor.csv", [(-1.0, 10, False, "spin_out"), (2.0, 20, True, "")])
    m = curve.read_monitor(tmp_path)
    assert m["r"].tolist() == [-1.0, 2.0, 5.0]
    # each segment's steps from its first step (the file name) on
    assert m["step"].tolist() == [10, 30, 1030]
    assert m["success"].tolist() == [False, True, True]
    assert m["loss"].tolist() == [True, False, False]
    assert curve.main([str(tmp_path)]) == 0
    # one full window (3 episodes): the return in the upper panel, the two rates in the
    # lower one, each a marker
    img = read_png(tmp_path / "curve.png", SIZE)
    for colour, rows in (("blue", slice(0, SIZE[1] // 2)), ("green", slice(SIZE[1] // 2, None)),
                         ("red", slice(SIZE[1] // 2, None))):  # fmt: skip
        mask = mask_of(img, TAB[colour])
        assert mask[rows].sum() > 20 and mask.sum() == mask[rows].sum(), colour


def test_the_window_follows_the_runs_length():
    # a twentieth of the run: a 1M-step quickstart's ~7,000 episodes roll over 350, not
    # 2,000 (which made its curve a ramp: the mean over nearly all of it)
    assert curve.window_for(7000) == 350
    assert curve.window_for(100_000) == curve.WINDOW_MAX == 2000
    assert curve.window_for(400) == curve.WINDOW_MIN == 50
    assert curve.window_for(30) == 30  # never more than the run has
    assert curve.window_for(1) == 1


def test_the_curve_starts_at_the_first_full_window(tmp_path, monkeypatch):
    """A short run whose success steps from 0 to 1 halfway: the curve rolls over the
    window chosen from its length and is drawn from the first full window on."""
    rows = [(0.0, 100, k >= 500, "None" if k >= 500 else "spin_out") for k in range(1000)]
    _monitor(tmp_path / "train_0.monitor.csv", rows)
    drawn = []
    import matplotlib.axes

    original = matplotlib.axes.Axes.plot

    def record(self, x, y, *args, **kwargs):
        drawn.append((np.asarray(x), np.asarray(y), kwargs.get("label")))
        return original(self, x, y, *args, **kwargs)

    monkeypatch.setattr(matplotlib.axes.Axes, "plot", record)
    curve.plot(tmp_path)
    x, success = next((x, y) for x, y, label in drawn if label == "success")
    window = curve.window_for(1000)
    assert window == 50
    assert x[0] == 100 * window and x.size == 1000 - window + 1
    assert success[0] == 0.0 and success[-1] == 100.0  # no partial window at the start
    # the step lies within one window of the change: 5% of the run, not a ramp over it
    rising = x[(success > 0) & (success < 100)]
    assert rising.min() > 100 * 500 and rising.max() < 100 * (500 + window)
    # and so the picture: the return flat along the upper panel, from step 5,000 to
    # 100,000; the success rate crossing the lower panel's middle (40% to 60%) rising,
    # the loss rate falling, both where the data does (steps 52,000 to 53,000)
    img = read_png(tmp_path / "curve.png", SIZE)
    rows, cols = np.nonzero(mask_of(img, TAB["blue"]))
    assert rows.max() - rows.min() <= 3 and rows.max() < SIZE[1] // 2
    left, right = cols.min(), cols.max()
    for colour, sign in (("green", -1), ("red", 1)):
        rows, cols = np.nonzero(mask_of(img, TAB[colour]))
        top, bottom = rows.min(), rows.max()  # 100% and 0%: the flat ends
        assert top > SIZE[1] // 2
        middle = (rows > top + 0.4 * (bottom - top)) & (rows < top + 0.6 * (bottom - top))
        steps = x[0] + (cols[middle] - left) / (right - left) * (x[-1] - x[0])
        assert steps.min() > 51_500 and steps.max() < 53_500, (colour, steps.min(), steps.max())
        assert sign * np.corrcoef(cols[middle], rows[middle])[0, 1] > 0.9  # up: rows fall


def test_rolling_mean_over_the_last_n():
    x = np.array([1, 0, 1, 1], dtype=bool)
    assert np.allclose(curve.rolling(x, 2), [1.0, 0.5, 0.5, 1.0])


def test_a_directory_without_monitor_files_is_named(tmp_path, capsys):
    assert curve.main([str(tmp_path)]) == 2
    assert "no train_*.monitor.csv" in capsys.readouterr().err
    _monitor(tmp_path / "train_0.monitor.csv", [])
    assert curve.main([str(tmp_path)]) == 2
    assert "no episode ended" in capsys.readouterr().err


def test_cone_strikes_and_time_outs_are_their_own_ends(tmp_path):
    """With the ``failure`` column (runs since cone strikes were told apart): a strike is
    neither a loss of control nor a time-out, a loss of control with a strike on the
    same step is a loss of control; the four ends partition the episodes."""
    lines = ['#{"t_start": 0}', "r,l,t,is_success,loss_of_control,failure"]
    lines += ["1.0,10,0.0,True,,", "0.0,10,0.0,False,spin_out,spin_out",
              "0.0,10,0.0,False,,cone_strike", "0.0,10,0.0,False,,",
              "0.0,10,0.0,False,rollover,rollover"]  # fmt: skip
    (tmp_path / "train_0.monitor.csv").write_text("\n".join(lines) + "\n")
    m = curve.read_monitor(tmp_path)
    assert m["success"].tolist() == [True, False, False, False, False]
    assert m["loss"].tolist() == [False, True, False, False, True]
    assert m["strike"].tolist() == [False, False, True, False, False]
    assert m["timeout"].tolist() == [False, False, False, True, False]
    ends = np.stack([m[k] for k, _, _ in curve.ENDS])
    assert (ends.sum(axis=0) == 1).all()
