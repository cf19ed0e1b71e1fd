"""The one way boxpush2d loads an SB3 model file, without running anything the file carries.

SB3's `load` unpickles (cloudpickle) every entry of the zip's `data` JSON that it could not store
as JSON: the policy class, schedules, spaces, buffers. Unpickling runs code, so a model file from
someone else could run anything. Here every such entry is replaced through `custom_objects` by a
value rebuilt from what we already know (the algorithm, the env's spaces, the run config's
hyperparameters, the readable fields SB3 writes beside each pickle); a file with any other pickled
entry is refused. SB3 reads the weights with `torch.load(weights_only=True)`, which refuses pickled
code too; tests/training/test_models.py keeps it that way.
"""

from __future__ import annotations

import inspect
import json
import zipfile
from pathlib import Path
from typing import Any

from boxpush2d.errors import BoxPushError

MAX_DATA_BYTES = 16 * 2**20  # the `data` JSON of our models is a few kB
MAX_MODEL_BYTES = 2 * 2**30  # uncompressed, all entries together

# Rebuilt by SB3's own `_setup_model` or `_setup_learn` when left None.
_RESET_BY_SETUP = (
    "lr_schedule",
    "exploration_schedule",
    "_last_obs",
    "_last_episode_starts",
    "_last_original_obs",
    "ep_info_buffer",
    "ep_success_buffer",
    "rollout_buffer_class",
    "replay_buffer_class",
    "_last_lstm_states",
)
# Rebuilt from the algorithm's hyperparameters (the run config's value, else the algorithm's default).
_FROM_HYPERPARAMETERS = ("clip_range", "clip_range_vf", "train_freq")
_ACTIVATIONS = ("SiLU", "Tanh", "ReLU", "ELU", "LeakyReLU", "GELU")
# Policy kwargs rebuilt from their readable form: plain values, a layer list, a named activation and a
# named features extractor.
_POLICY_KWARGS = {
    "net_arch", "activation_fn", "use_sde", "ortho_init", "log_std_init", "full_std", "use_expln", "squash_output",
    "n_critics", "share_features_extractor", "normalize_images", "lstm_hidden_size", "n_lstm_layers",
    "shared_lstm", "enable_critic_lstm", "features_extractor_class",
}  # fmt: skip
# Features extractors a boxpush2d policy may name, by class name (the file's readable field).
_EXTRACTORS = {"RunningNorm": ("boxpush2d.training.normalize", "RunningNorm")}


# What an honest SB3 file's pickles name (measured on ppo, recurrent_ppo, sac and dqn files). The
# pickles are never loaded; a file whose pickles name anything else (os.system, builtins.eval) is
# refused outright rather than quietly loaded with that entry replaced.
_ALLOWED_GLOBALS = {
    ("collections", "deque"),
    ("numpy", "dtype"),
    ("numpy", "ndarray"),
    ("numpy.random._pickle", "__bit_generator_ctor"),
    ("numpy.random._pickle", "__generator_ctor"),
    ("numpy.random._pcg64", "PCG64"),
    ("numpy.random.bit_generator", "SeedSequence"),
    ("numpy.random.bit_generator", "__pyx_unpickle_SeedSequence"),
    *((f"numpy.{core}.{mod}", name) for core in ("core", "_core")
      for mod, name in (("multiarray", "scalar"), ("multiarray", "_reconstruct"), ("numeric", "_frombuffer"))),
}  # fmt: skip
_ALLOWED_CLASS_MODULES = ("stable_baselines3.", "sb3_contrib.", "gymnasium.spaces.", "torch.nn.modules.activation")
_STRING_OPS = {"SHORT_BINUNICODE", "BINUNICODE", "UNICODE", "BINUNICODE8", "SHORT_BINSTRING", "BINSTRING", "STRING"}


class ModelFileError(BoxPushError):
    """A model file that is not a readable SB3 model of the expected kind, or carries pickled code."""


def policy_name(algo: str, observation_space=None) -> str:
    """SB3's policy for the space: MLP for a vector, MultiInput (a CNN on the camera's `image`,
    an MLP on the rest) for a Dict; the LSTM variants for recurrent PPO."""
    from gymnasium import spaces

    if isinstance(observation_space, spaces.Dict):
        return "MultiInputLstmPolicy" if algo == "recurrent_ppo" else "MultiInputPolicy"
    return "MlpLstmPolicy" if algo == "recurrent_ppo" else "MlpPolicy"


def read_model_data(path: Path) -> dict[str, Any]:
    """The zip's `data` JSON, checked for size and shape; nothing unpickled."""
    path = Path(path)
    if not path.is_file():
        raise ModelFileError(f"{path}: no such model file")
    try:
        with zipfile.ZipFile(path) as archive:
            infos = {i.filename: i for i in archive.infolist()}
            if "data" not in infos:
                raise ModelFileError(f"{path}: not an SB3 model file (the zip has no 'data' entry)")
            if infos["data"].file_size > MAX_DATA_BYTES or sum(i.file_size for i in infos.values()) > MAX_MODEL_BYTES:
                raise ModelFileError(f"{path}: too large for a model file (a zip bomb?)")
            if not any(n.endswith(".pth") for n in infos):
                raise ModelFileError(f"{path}: not an SB3 model file (the zip holds no weights)")
            text = archive.read("data").decode("utf-8")
    except ModelFileError:
        raise
    except (zipfile.BadZipFile, EOFError, OSError, UnicodeDecodeError, ValueError) as err:
        raise ModelFileError(f"{path}: not a readable model file ({_why(err)})") from None
    try:
        data = json.loads(text)
    except (json.JSONDecodeError, RecursionError):
        raise ModelFileError(f"{path}: the model's 'data' entry is not valid JSON") from None
    if not isinstance(data, dict):
        raise ModelFileError(f"{path}: the model's 'data' entry is not a JSON object")
    return data


def _why(err: BaseException) -> str:
    return str(err) or type(err).__name__


def pickle_globals(blob: bytes) -> set[tuple[str, str]] | None:
    """The (module, name) pairs a pickle would import, read from its opcodes without running it;
    None when the pickle cannot be read that way."""
    import pickletools

    found: set[tuple[str, str]] = set()
    recent: list[str | None] = []  # what the last opcodes pushed, strings only
    memo: dict[Any, str | None] = {}
    try:
        for op, arg, _ in pickletools.genops(blob):
            name = op.name
            if name in ("GLOBAL", "INST"):
                module, _, attr = str(arg).partition(" ")
                found.add((module, attr))
                recent.append(None)
            elif name == "STACK_GLOBAL":
                if len(recent) < 2 or not isinstance(recent[-2], str) or not isinstance(recent[-1], str):
                    return None
                found.add((recent[-2], recent[-1]))
                recent[-2:] = [None]
            elif name in _STRING_OPS:
                recent.append(arg if isinstance(arg, str) else None)
            elif name == "MEMOIZE":
                memo[len(memo)] = recent[-1] if recent else None
            elif name in ("PUT", "BINPUT", "LONG_BINPUT"):
                memo[arg] = recent[-1] if recent else None
            elif name in ("GET", "BINGET", "LONG_BINGET"):
                recent.append(memo.get(arg))
            elif name not in ("FRAME", "PROTO", "STOP"):
                recent.append(None)
    except Exception:  # noqa: BLE001 - a damaged pickle: unreadable, so refused
        return None
    return found


def _allowed_global(module: str, name: str) -> bool:
    if (module, name) in _ALLOWED_GLOBALS or (module, name) in _EXTRACTORS.values():
        return True
    is_class = name[:1].isupper() and name.isidentifier()
    return is_class and module.startswith(_ALLOWED_CLASS_MODULES)


def _check_pickle(key: str, entry: dict[str, Any], path: Path) -> None:
    import base64
    import binascii

    try:
        blob = base64.b64decode(str(entry[":serialized:"]).encode(), validate=True)
    except (binascii.Error, ValueError):
        raise ModelFileError(f"{path}: the model's '{key}' entry is damaged") from None
    names = pickle_globals(blob)
    if names is None:
        raise ModelFileError(f"{path}: refusing to load: the model's '{key}' entry is a pickle that cannot be checked")
    bad = sorted(f"{m}.{n}" for m, n in names if not _allowed_global(m, n))
    if bad:
        raise ModelFileError(
            f"{path}: refusing to load: the model's '{key}' entry would call {', '.join(bad)}, which no SB3 "
            "model needs (unpickling it could run code); nothing from it was loaded"
        )


def _is_pickled(value: Any) -> bool:
    return isinstance(value, dict) and ":serialized:" in value


def _default(cls, name: str) -> Any:
    param = inspect.signature(cls.__init__).parameters.get(name)
    return None if param is None or param.default is inspect.Parameter.empty else param.default


def _policy_kwargs(entry: dict[str, Any], path: Path) -> dict[str, Any]:
    """The policy's kwargs from the readable fields SB3 writes beside the pickle."""
    import torch

    fields = {k: v for k, v in entry.items() if not k.startswith(":")}
    unknown = sorted(set(fields) - _POLICY_KWARGS)
    if unknown:
        raise ModelFileError(f"{path}: policy_kwargs holds {', '.join(unknown)}, which boxpush2d does not rebuild")
    out: dict[str, Any] = {}
    for key, value in fields.items():
        if key == "activation_fn":
            name = str(value).rsplit(".", 1)[-1].rstrip("'>")
            if name not in _ACTIVATIONS:
                raise ModelFileError(f"{path}: unknown activation {value!r}; allowed: {', '.join(_ACTIVATIONS)}")
            out[key] = getattr(torch.nn, name)
        elif key == "features_extractor_class":
            name = str(value).rsplit(".", 1)[-1].rstrip("'>")
            if name not in _EXTRACTORS:
                raise ModelFileError(f"{path}: unknown features extractor {value!r}; allowed: {', '.join(_EXTRACTORS)}")
            import importlib

            module, attr = _EXTRACTORS[name]
            out[key] = getattr(importlib.import_module(module), attr)
        elif key == "net_arch":
            if not _is_net_arch(value):
                raise ModelFileError(f"{path}: policy_kwargs.net_arch {value!r} is not a list of layer sizes")
            out[key] = value
        elif isinstance(value, bool | int | float) and not isinstance(value, str):
            out[key] = value
        else:
            raise ModelFileError(f"{path}: policy_kwargs.{key} {value!r} is not a plain value")
    return out


def _is_net_arch(value: Any) -> bool:
    def sizes(v):
        return isinstance(v, list) and len(v) <= 16 and all(isinstance(n, int) and 0 < n <= 65_536 for n in v)

    if isinstance(value, dict):
        return set(value) <= {"pi", "vf", "qf"} and all(sizes(v) for v in value.values())
    return sizes(value)


def safe_custom_objects(
    path: Path, algo: str, observation_space, action_space, hyperparameters: dict[str, Any] | None = None
) -> dict[str, Any]:
    """`custom_objects` for SB3's load that cover every pickled entry of the file; refuse the rest."""
    from boxpush2d.training.config import algo_class

    cls = algo_class(algo)
    data = read_model_data(path)
    hyper = hyperparameters or {}
    objects: dict[str, Any] = {}
    refused = []
    for key, value in data.items():
        if not _is_pickled(value):
            continue
        _check_pickle(key, value, path)
        if key == "policy_class":
            objects[key] = cls.policy_aliases[policy_name(algo, observation_space)]
        elif key == "policy_kwargs":
            objects[key] = _policy_kwargs(value, path)
        elif key == "observation_space":
            objects[key] = observation_space
        elif key == "action_space":
            objects[key] = action_space
        elif key in _FROM_HYPERPARAMETERS:
            objects[key] = hyper.get(key, _default(cls, key))
        elif key in _RESET_BY_SETUP:
            objects[key] = None
        else:
            refused.append(key)
    if refused:
        raise ModelFileError(
            f"{path}: refusing to load: the model file carries pickled objects boxpush2d does not rebuild "
            f"({', '.join(sorted(refused))}); unpickling them could run code"
        )
    return objects


def load_model(
    path: str | Path,
    algo: str,
    *,
    env=None,
    spaces: tuple[Any, Any] | None = None,
    hyperparameters: dict[str, Any] | None = None,
):
    """An SB3 model of `algo` from `path`, unpickling nothing from the file.

    The spaces come from `env` (a vec env to continue training on) or from `spaces`
    (observation, action) of an env built like the run's. A mismatch between the file's weights
    and these spaces, or a damaged file, is a ModelFileError naming the file.
    """
    from boxpush2d.training.config import algo_class

    path = Path(path)
    if env is not None:
        spaces = (env.observation_space, env.action_space)
    if spaces is None:
        raise ValueError("load_model needs env or spaces")
    objects = safe_custom_objects(path, algo, spaces[0], spaces[1], hyperparameters)
    try:
        # the config's hyperparameters replace the file's plain values too (learning rate, entropy
        # coefficient, batch size, ...): SB3 sets them before it rebuilds the schedules and buffers
        return algo_class(algo).load(path, env=env, device="cpu", custom_objects=objects, **(hyperparameters or {}))
    except ModelFileError:
        raise
    except Exception as err:  # noqa: BLE001 - anything a damaged or foreign file raises inside SB3 or torch
        if "state_dict" in str(err) or "spaces do not match" in str(err).lower():
            raise ModelFileError(
                f"{path}: the {algo} model's weights do not fit this env (observations {spaces[0].shape}, "
                f"actions {spaces[1]}); evaluate it on the env it was trained on"
            ) from None
        raise ModelFileError(f"{path}: cannot load this {algo} model ({_why(err).splitlines()[0][:300]})") from None
