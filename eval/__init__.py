"""Evaluation command lines over the public APIs of :mod:`tracked_env` (no physics here).

- ``python -m eval.paper --out DIR``: the paper's Figs 6-10 as PNGs, key numbers in JSON.
- ``python -m eval.bench physics``: kernel speed (real-time factor, batch throughput).
- ``python -m eval.bench env``: env steps per second, beside the physics step alone.
"""
