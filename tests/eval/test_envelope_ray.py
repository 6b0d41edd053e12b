"""``eval.envelope --backend ray`` on a small local cluster (the session's, shared with
tests/runtime/test_ray_cluster.py) gives the serial search's envelope and blocks byte
for byte (the backend is eval.loc's). Marked ``ray``; skipped when Ray is not
installed."""

from __future__ import annotations

from pathlib import Path

import pytest

ray = pytest.importorskip("ray")

from eval.envelope.cli import main  # noqa: E402

pytestmark = [pytest.mark.ray, pytest.mark.integration, pytest.mark.xdist_group("ray")]

ARGS = ["--driver", "path", "--grid", "friction=0.3", "radius=15", "--speeds", "4:12"]
ARGS += ["--episodes", "10", "--threshold", "0.3", "--env-kwargs", "max_episode_steps=200"]
ARGS += ["--no-progress"]


def _blocks(out: Path) -> dict[str, bytes]:
    return {str(p.relative_to(out)): p.read_bytes() for p in sorted(out.rglob("blocks/**/*.json"))}


def test_a_ray_search_equals_the_serial_search(ray_cluster, tmp_path):
    serial, on_ray = tmp_path / "serial", tmp_path / "ray"
    assert main([*ARGS, "--out", str(serial)]) == 0
    argv = [*ARGS, "--backend", "ray", "--task-episodes", "20", "--out", str(on_ray)]
    assert main(argv) == 0
    assert ray_cluster.is_initialized()  # the search ran on the session's cluster
    assert (on_ray / "envelope.csv").read_bytes() == (serial / "envelope.csv").read_bytes()
    assert _blocks(on_ray) == _blocks(serial) and len(_blocks(serial)) >= 5
