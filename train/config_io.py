"""Hyperparameters in RL Baselines3 Zoo YAML, and the run's ``config.yml``.

A hyperparameter file maps env ids to PPO settings in the zoo's conventions, so
``python -m rl_zoo3.train --algo ppo -conf FILE`` reads the same file: ``n_envs``,
``n_timesteps``, ``policy`` and ``normalize`` are the zoo's keys, every other key a
``stable_baselines3.PPO`` argument; ``learning_rate`` and ``clip_range`` may be
``lin_<value>`` (linear from ``value`` to 0 over the planned timesteps); ``normalize``
is ``true``/``false`` or a string of ``VecNormalize`` arguments,
``"dict(norm_obs=True, norm_reward=False)"``; ``policy_kwargs`` a string
``"dict(net_arch=[64, 64], activation_fn=nn.Tanh)"``, evaluated safely (literals,
``dict(...)`` and ``nn.<Module>`` only).

A run's ``config.yml`` (written by :mod:`train.ppo`) holds the same settings after
defaults under ``hyperparams``; :func:`load_hyperparams` accepts it in place of the
zoo file, so a run can be repeated from its own config."""

from __future__ import annotations

import ast
import inspect
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import yaml

from tracked_env.config import parse_kwarg_items

#: The zoo's keys that are not PPO arguments.
ZOO_KEYS = ("n_envs", "n_timesteps", "policy", "normalize", "env_wrapper")
#: PPO arguments a hyperparameter file may set (the rest are the run's, not the file's).
NOT_HYPERPARAMS = (
    "self",
    "env",
    "tensorboard_log",
    "verbose",
    "seed",
    "device",
    "_init_setup_model",
)
#: Settings the zoo accepts as ``lin_<value>``.
SCHEDULES = ("learning_rate", "clip_range")


class Linear:
    """The zoo's linear schedule: ``initial`` at progress remaining 1, 0 at 0.

    Clamped at 0, a guard: a negative learning rate must never follow a run that
    overshoots its plan (a resumed run no longer does: it restarts at a whole rollout,
    ``train.settings.trained_steps``).
    """

    def __init__(self, initial: float):
        self.initial = float(initial)

    def __call__(self, progress_remaining: float) -> float:
        return max(float(progress_remaining), 0.0) * self.initial

    def __repr__(self) -> str:
        return f"lin_{self.initial:g}"

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Linear) and other.initial == self.initial


def ppo_arguments() -> dict[str, Any]:
    """Every PPO argument a hyperparameter file may set, with SB3's default."""
    from stable_baselines3 import PPO

    out = {}
    for name, p in inspect.signature(PPO.__init__).parameters.items():
        if name in NOT_HYPERPARAMS or p.kind in (p.VAR_KEYWORD, p.VAR_POSITIONAL):
            continue
        out[name] = None if p.default is inspect.Parameter.empty else p.default
    return out


# ---------------------------------------------------------------- safe evaluation


def safe_eval(text: str, what: str) -> Any:
    """Evaluate a zoo string such as ``"dict(net_arch=[64, 64], activation_fn=nn.Tanh)"``.

    Allowed: literals, lists, tuples, ``{...}``, ``dict(...)`` with keywords, and
    ``nn.<Name>`` for a ``torch.nn`` class. Anything else raises ``ValueError`` naming
    ``what``.
    """
    from torch import nn

    try:
        tree = ast.parse(text.strip(), mode="eval")
    except SyntaxError as e:
        raise ValueError(f"{what}: cannot parse {text!r} ({e.msg})") from None
    allowed = (
        ast.Expression, ast.Constant, ast.List, ast.Tuple, ast.Dict, ast.keyword,
        ast.UnaryOp, ast.USub, ast.UAdd, ast.Load,
    )  # fmt: skip
    for node in ast.walk(tree):
        if isinstance(node, ast.Call):
            if not (isinstance(node.func, ast.Name) and node.func.id == "dict" and not node.args):
                raise ValueError(f"{what}: only dict(key=value, ...) calls allowed in {text!r}")
        elif isinstance(node, ast.Attribute):
            ok = isinstance(node.value, ast.Name) and node.value.id == "nn"
            if not ok or not isinstance(getattr(nn, node.attr, None), type):
                raise ValueError(f"{what}: {ast.unparse(node)!r} is not a torch.nn class")
        elif isinstance(node, ast.Name):
            if node.id not in ("dict", "nn"):
                raise ValueError(f"{what}: unknown name {node.id!r} in {text!r}")
        elif not isinstance(node, allowed):
            raise ValueError(f"{what}: {type(node).__name__} not allowed in {text!r}")
    return eval(compile(tree, what, "eval"), {"__builtins__": {}, "dict": dict, "nn": nn})


def _schedule(name: str, value: Any) -> Any:
    if isinstance(value, str):
        if not value.startswith("lin_"):
            raise ValueError(f"{name}: a number or 'lin_<number>' expected, got {value!r}")
        try:
            return Linear(float(value[4:]))
        except ValueError:
            raise ValueError(f"{name}: 'lin_<number>' expected, got {value!r}") from None
    return float(value)


# ---------------------------------------------------------------- the file


def read_yaml(path: str | Path) -> dict:
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"hyperparameter file {str(path)!r} not found")
    with open(path) as f:
        data = yaml.safe_load(f)
    if not isinstance(data, dict):
        raise ValueError(f"{path}: expected a mapping of env ids to settings")
    return data


def load_hyperparams(path: str | Path, env_id: str) -> dict[str, Any]:
    """The zoo-format settings for ``env_id`` in ``path``, with SB3's defaults filled in.

    ``path`` is a zoo file keyed by env id, or a run's ``config.yml``. Unknown keys
    raise ``ValueError`` naming them. Values stay in the file's form (``lin_3e-4``,
    strings for ``policy_kwargs``) so they can be written back; :func:`ppo_kwargs`
    turns them into PPO arguments.
    """
    data = read_yaml(path)
    if "hyperparams" in data and "env_id" in data:  # a run's config.yml
        if data["env_id"] != env_id:
            raise ValueError(f"{path} is a run of {data['env_id']!r}, not {env_id!r}")
        entry = data["hyperparams"]
    elif env_id in data:
        entry = data[env_id]
    else:
        raise ValueError(f"{path} has no settings for {env_id!r}; it has {sorted(data)}")
    entry = dict(entry or {})
    defaults = ppo_arguments()
    unknown = sorted(set(entry) - set(defaults) - set(ZOO_KEYS))
    if unknown:
        raise ValueError(
            f"{path} [{env_id}]: unsupported keys {unknown}; use PPO arguments or {list(ZOO_KEYS)}"
        )
    out = {"n_envs": 1, "n_timesteps": None, "normalize": False}
    out.update(defaults)
    out.update(entry)
    out["policy"] = entry.get("policy", "MlpPolicy")
    if out["n_timesteps"] is not None:
        out["n_timesteps"] = int(float(out["n_timesteps"]))
    out["n_envs"] = int(out["n_envs"])
    ppo_kwargs(out)  # every value checked now, before any env or model is built
    return out


def normalize_kwargs(hyperparams: Mapping[str, Any]) -> dict[str, Any] | None:
    """``VecNormalize`` arguments, or None when the settings do not normalise."""
    value = hyperparams.get("normalize", False)
    if isinstance(value, str):
        value = safe_eval(value, "normalize")
    if isinstance(value, bool):
        return {} if value else None
    if isinstance(value, dict):
        return dict(value)
    raise ValueError(f"normalize: true, false or a dict string expected, got {value!r}")


def ppo_kwargs(hyperparams: Mapping[str, Any]) -> dict[str, Any]:
    """PPO constructor arguments (policy included) from zoo-format settings."""
    kw = {k: v for k, v in hyperparams.items() if k not in ZOO_KEYS}
    for name in SCHEDULES:
        if name in kw and kw[name] is not None:
            kw[name] = _schedule(name, kw[name])
    if isinstance(kw.get("policy_kwargs"), str):
        kw["policy_kwargs"] = safe_eval(kw["policy_kwargs"], "policy_kwargs")
    if kw.get("policy_kwargs") is not None and not isinstance(kw["policy_kwargs"], dict):
        raise ValueError(f"policy_kwargs: a dict expected, got {kw['policy_kwargs']!r}")
    normalize_kwargs(hyperparams)
    for name in ("n_steps", "batch_size", "n_epochs"):
        if not isinstance(kw.get(name), int) or kw[name] < 1:
            raise ValueError(f"{name}: a positive integer expected, got {kw.get(name)!r}")
    return {"policy": hyperparams.get("policy", "MlpPolicy"), **kw}


# ---------------------------------------------------------------- env kwargs


def parse_env_kwargs(items: list[str] | None) -> dict[str, Any]:
    """``--env-kwargs k=v ...`` as the zoo reads them
    (:func:`tracked_env.config.parse_kwarg_items`)."""
    return parse_kwarg_items(items)


def plain(value: Any) -> Any:
    """A value as YAML can write it safely (tuples as lists, numpy scalars as numbers)."""
    if isinstance(value, Mapping):
        return {str(k): plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [plain(v) for v in value]
    if hasattr(value, "item") and callable(value.item):
        return value.item()
    if value is None or isinstance(value, (bool, int, float, str)):
        return value
    return repr(value)


def write_yaml(path: str | Path, data: Mapping[str, Any]) -> None:
    """Write atomically (a crash never leaves half a config)."""
    path = Path(path)
    tmp = path.with_suffix(path.suffix + ".tmp")
    with open(tmp, "w") as f:
        yaml.safe_dump(plain(data), f, sort_keys=False)
    tmp.replace(path)
