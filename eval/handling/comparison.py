"""The comparison the paper motivates: the gear driver's loss-of-control rates on each
steering system, over eval.loc's ``standard`` set and the double lane change, with
Wilson 95% intervals, run by ``eval.loc``'s own command (its files under
``DIR/loc/<system>/<study>``, so a run resumes and its blocks are seeded as eval.loc's)."""

from __future__ import annotations

import contextlib
import io
import json
import re
from pathlib import Path

from eval.loc import cli as loc
from eval.loc.conditions import LAYOUTS
from eval.loc.results import pooled

DRIVER = "gear"


def _kwargs(steer_kwargs: dict) -> list[str]:
    return [f"{k}={v}" for k, v in steer_kwargs.items()]


def studies(frictions: list[float]) -> dict[str, list[str]]:
    """eval.loc's arguments (but the driver, episodes and out) of each study."""
    grid = "friction=" + ",".join(f"{m:g}" for m in frictions)
    return {
        "standard": ["--set", "standard"],
        "lane_change": [
            "--env",
            "CVRT-LaneChange-v0",
            "--grid",
            grid,
            "layout=" + ",".join(LAYOUTS),
        ],
    }


def slug(label: str) -> str:
    return re.sub(r"[^A-Za-z0-9.=_-]+", "_", label)


def compare(
    setups: list[tuple[str, dict]], frictions: list[float], episodes: int, seed: int, out: Path
) -> list[dict]:
    """Per steering system and study, the pooled loss-of-control rate and interval of
    the gear driver, from ``python -m eval.loc`` (its printout kept quiet)."""
    rows = []
    for label, steer_kwargs in setups:
        for study, args in studies(frictions).items():
            where = out / "loc" / slug(label) / study
            kw = _kwargs(steer_kwargs) + (["action_mode=gear"] if study == "lane_change" else [])
            argv = [
                "--driver",
                DRIVER,
                *args,
                "--episodes",
                str(episodes),
                "--seed",
                str(seed),
                "--out",
                str(where),
                "--no-progress",
                "--env-kwargs",
                *kw,
            ]
            with contextlib.redirect_stdout(io.StringIO()):
                code = loc.main(argv)
            if code != 0:
                raise RuntimeError(f"eval.loc {' '.join(argv)} exited {code}")
            got = json.loads((where / "results.json").read_text())
            p = pooled(got["rows"])[DRIVER]
            rows.append(
                {
                    "steering": label,
                    "study": study,
                    "episodes": p["episodes"],
                    "losses_of_control": p["losses_of_control"],
                    "loc_rate": p["loc_rate"],
                    "wilson_low": p["loc_ci"][0],
                    "wilson_high": p["loc_ci"][1],
                    "cone_strike": p["cone_strike"],
                    "success_rate": p["success_rate"],
                    "mean_speed_m_s": p["mean_speed"],
                    "out": str(where),
                }
            )
    return rows
