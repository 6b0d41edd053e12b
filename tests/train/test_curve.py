"""``python -m train.curve``: the Monitor CSVs of a run's segments, read in step order,
rolled and drawn."""

from __future__ import annotations

import numpy as np

from train import curve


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
    assert m["success"].tolist() == [False, True, True]
    assert m["loss"].tolist() == [True, False, False]
    assert curve.main([str(tmp_path)]) == 0
    assert (tmp_path / "curve.png").stat().st_size > 1000


def test_rolling_mean_over_the_last_n():
    x = np.array([1, 0, 1, 1], dtype=bool)
    assert np.allclose(curve.rolling(x, 2), [1.0, 0.5, 0.5, 1.0])


def test_a_directory_without_monitor_files_is_named(tmp_path, capsys):
    assert curve.main([str(tmp_path)]) == 2
    assert "no train_*.monitor.csv" in capsys.readouterr().err
