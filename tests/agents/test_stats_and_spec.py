"""The Wilson interval against known values, and the driver spec grammar."""

from __future__ import annotations

import math

import pytest

from agents import parse_spec, wilson_interval
from agents.stats import Z95


@pytest.mark.parametrize(
    "k,n,low,high",
    [
        # 0 of n: [0, z^2 / (n + z^2)] = [0, 3.8415 / 13.8415]
        (0, 10, 0.0, Z95**2 / (10 + Z95**2)),
        # all events: the mirror image
        (10, 10, 1 - Z95**2 / (10 + Z95**2), 1.0),
        # 5 of 10: centre 0.5, half-width z sqrt(p q / n + z^2 / 4n^2) / (1 + z^2 / n)
        (5, 10, 0.236593, 0.763407),
        # 1 of 20 (Newcombe 1998, Table I, method 3: 0.0089-0.2361)
        (1, 20, 0.0089, 0.2361),
        # 81 of 263 (Newcombe 1998: 0.2553-0.3662)
        (81, 263, 0.2553, 0.3662),
    ],
)
def test_wilson_known_values(k, n, low, high):
    lo, hi = wilson_interval(k, n)
    tol = 5e-5 if n > 10 else 2e-6  # the published values have four decimals
    assert lo == pytest.approx(low, abs=tol) and hi == pytest.approx(high, abs=tol)


def test_wilson_contains_the_rate_and_narrows_with_n():
    widths = []
    for n in (10, 100, 1000):
        lo, hi = wilson_interval(n // 5, n)
        assert lo < 0.2 < hi
        widths.append(hi - lo)
    assert widths[0] > widths[1] > widths[2]
    # about 2 z sqrt(p q / n) for large n
    assert widths[2] == pytest.approx(2 * Z95 * math.sqrt(0.16 / 1000), rel=0.01)


@pytest.mark.parametrize("k,n", [(-1, 10), (11, 10), (0, 0)])
def test_wilson_bad_input(k, n):
    with pytest.raises(ValueError):
        wilson_interval(k, n)


def test_spec_grammar():
    assert parse_spec("path").kind == "path" and parse_spec("path").params == {}
    s = parse_spec("path:assumed_friction=0.3,margin=0.8")
    assert s.params == {"assumed_friction": 0.3, "margin": 0.8}
    assert str(s) == "path:assumed_friction=0.3,margin=0.8"
    assert parse_spec("random:seed=4").params == {"seed": 4}
    p = parse_spec("ppo:agents/pretrained/corner")
    assert p.kind == "ppo" and p.path == "agents/pretrained/corner"


@pytest.mark.parametrize(
    "spec,word",
    [
        ("pid", "pid"),
        ("", "non-empty"),
        ("path:margin", "key=value"),
        ("path:=3", "key=value"),
        ("ppo", "model path"),
        ("ppo:", "model path"),
    ],
)
def test_bad_specs_raise_naming_the_problem(spec, word):
    with pytest.raises(ValueError, match=word):
        parse_spec(spec)
