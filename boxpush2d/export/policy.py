"""A trained policy as ONNX, for a game engine: the deterministic action and the logits behind it.

The graph takes `obs` (batch, N) float32, the observation exactly as the env builds it, and gives
`action` (what SB3's `predict(obs, deterministic=True)` returns) and `logits` (the policy head's
output: the Gaussian mean for continuous actions before clipping, the category logits for discrete
ones, the concatenated per-dimension logits for MultiDiscrete, the Q-values for DQN, the pre-tanh mean
for SAC). The model's metadata key `boxpush2d` holds a JSON document an engine user needs: the
observation layout (parts in order with sizes, offsets, bounds and meaning; ray layouts with angles,
offsets, length, tags and stacking) and the action mode with its decoding. `boxpush2d.export.engine`
assembles an observation in plain numpy from that layout (see docs/engine.md).
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from boxpush2d.errors import BoxPushError
from boxpush2d.files import atomic_path

METADATA_KEY = "boxpush2d"
OPSET = 18


def load_model(path: Path, env_id: str | None, algo: str | None):
    """(env id, env kwargs, SB3 model) of a run directory or model file.

    The one place the export loads a model: it goes through the training code's loader, so a safer
    loader there is the export's too."""
    from boxpush2d.training.evaluate import load_policy

    env_id, env_kwargs, policy = load_policy(Path(path), env_id, algo)
    return env_id, env_kwargs, policy.model


def _algo(model) -> str:
    name = type(model).__name__.lower()
    if name in ("ppo", "a2c"):
        return "ppo"
    if name in ("dqn", "sac"):
        return name
    raise BoxPushError(
        f"ONNX export supports PPO, DQN and SAC policies; this model is {type(model).__name__}"
        + (" (a recurrent policy needs its LSTM state fed by the engine: not exported)" if "recurrent" in name else "")
    )


def _module(model):
    """A torch module obs -> (action, logits) equal to the model's deterministic prediction."""
    import torch

    algo, policy, space = _algo(model), model.policy, model.action_space

    class Deterministic(torch.nn.Module):
        def __init__(self):
            super().__init__()
            self.policy = policy
            if isinstance(space, gym.spaces.Box):
                self.register_buffer("low", torch.as_tensor(space.low, dtype=torch.float32))
                self.register_buffer("high", torch.as_tensor(space.high, dtype=torch.float32))

        def forward(self, obs):
            p = self.policy
            if algo == "dqn":
                logits = p.q_net(obs)
                return torch.argmax(logits, dim=1), logits
            if algo == "sac":
                mean, _, _ = p.actor.get_action_dist_params(obs)
                scaled = torch.tanh(mean)  # SAC squashes, then predict rescales to the space
                return self.low + 0.5 * (scaled + 1.0) * (self.high - self.low), mean
            latent = p.mlp_extractor.forward_actor(p.extract_features(obs, p.pi_features_extractor))
            logits = p.action_net(latent)
            if isinstance(space, gym.spaces.Box):
                return torch.maximum(torch.minimum(logits, self.high), self.low), logits  # predict clips
            if isinstance(space, gym.spaces.Discrete):
                return torch.argmax(logits, dim=1), logits
            if isinstance(space, gym.spaces.MultiDiscrete):
                parts = torch.split(logits, [int(n) for n in space.nvec], dim=1)
                return torch.stack([torch.argmax(x, dim=1) for x in parts], dim=1), logits
            raise BoxPushError(f"ONNX export: unsupported action space {space}")

    return Deterministic().eval()


def env_layout(env_id: str, env_kwargs: dict[str, Any]) -> dict[str, Any]:
    """The observation layout and action mode of the env a policy was trained on, as plain data."""
    from boxpush2d.envs.observations import PARTS

    env = gym.make(env_id, **env_kwargs).unwrapped
    try:
        env.reset(seed=0)
        parts, offset = [], 0
        for name in env.config.observation:
            size = int(PARTS[name].size(env))
            part = {"name": name, "size": size, "offset": offset, "low": PARTS[name].low, "high": PARTS[name].high,
                    "doc": PARTS[name].doc}  # fmt: skip
            sensor = {"agent_rays": "agent", "box_rays": "box"}.get(name)
            if sensor is not None:
                part["rays"] = env.sensors[sensor].layout.to_dict()
            parts.append(part)
            offset += size
        mode = env.mode
        space = mode.space
        action: dict[str, Any] = {"mode": mode.name, "doc": " ".join((type(mode).__doc__ or "").split()),
                                  "max_speed": mode.max_speed, "max_angular_speed": mode.max_angular_speed}  # fmt: skip
        if isinstance(space, gym.spaces.Box):
            action |= {
                "space": "box",
                "shape": list(space.shape),
                "low": space.low.tolist(),
                "high": space.high.tolist(),
            }
        elif isinstance(space, gym.spaces.Discrete):
            action |= {"space": "discrete", "n": int(space.n),
                       "table": {str(i): np.asarray(mode.normalised(i)).reshape(-1).tolist() for i in range(int(space.n))}}  # fmt: skip
        else:
            action |= {"space": "multidiscrete", "nvec": [int(n) for n in space.nvec]}
        arena = env.scene.arena
        return {
            "observation": {
                "size": offset,
                "dtype": "float32",
                "parts": parts,
                "clip": "every value is clipped to its part's [low, high] after assembly",
                "stacking": "a ray part holds `stack` frames, oldest first; before a full history (after a "
                "reset) the first frame is repeated",
                "ray_encoding": "per ray: one-hot over `tags` of the first tagged shape hit, a miss flag "
                "(1 = hit nothing), the hit fraction of `length` (1.0 on a miss)",
                "frames": "x forward, y left in the agent's (or box's) frame; angles counter-clockwise",
                "diagonal": float(np.hypot(arena.width, arena.height)),  # [m] of the scene the layout was read in
            },
            "action": action,
            "decision_dt": float(env.config.physics_dt * env.config.decision_period),  # [s] between actions
        }
    finally:
        env.close()


def _plain(value):
    """numpy values (the batched core reports layouts as arrays) as JSON numbers and lists."""
    return value.tolist() if hasattr(value, "tolist") else float(value)


def export_onnx(model, env_id: str, env_kwargs: dict[str, Any], path: str | os.PathLike, source: str = "") -> Path:
    """Write the model's deterministic policy to `path` (.onnx) with its metadata; checks the graph."""
    import onnx
    import torch

    path = Path(path)
    if path.suffix.lower() != ".onnx":
        raise BoxPushError(f"--onnx {path}: name the file .onnx")
    module = _module(model)
    n_obs = int(np.prod(model.observation_space.shape))
    meta = {"format": "boxpush2d-policy", "version": 1, "source": source, "env_id": env_id,
            "env_kwargs": env_kwargs, "algo": _algo(model), "inputs": {"obs": ["batch", n_obs]},
            "outputs": {"action": "deterministic action, as SB3 predict(deterministic=True)",
                        "logits": "the policy head before decoding"}} | env_layout(env_id, env_kwargs)  # fmt: skip
    if meta["observation"]["size"] != n_obs:
        raise BoxPushError(
            f"{source}: the model takes {n_obs} observation values but {env_id} with the run's settings gives "
            f"{meta['observation']['size']}"
        )
    with atomic_path(path) as tmp:  # a reader never sees half a file; the umask's mode, not 0600
        tmp = str(tmp)
        dummy = torch.zeros((1, n_obs), dtype=torch.float32)
        with torch.no_grad():
            torch.onnx.export(module, (dummy,), tmp, input_names=["obs"], output_names=["action", "logits"],
                              dynamic_axes={"obs": {0: "batch"}, "action": {0: "batch"}, "logits": {0: "batch"}},
                              opset_version=OPSET, dynamo=False)  # fmt: skip
        proto = onnx.load(tmp)
        proto.doc_string = "boxpush2d policy: obs (batch, N) float32 -> action, logits; see metadata 'boxpush2d'"
        entry = proto.metadata_props.add()
        entry.key, entry.value = METADATA_KEY, json.dumps(meta, default=_plain)
        onnx.checker.check_model(proto)
        onnx.save(proto, tmp)
    return path


def read_metadata(path: str | os.PathLike) -> dict[str, Any]:
    """The `boxpush2d` metadata of an exported policy."""
    import onnx

    proto = onnx.load(str(path), load_external_data=False)
    for entry in proto.metadata_props:
        if entry.key == METADATA_KEY:
            return json.loads(entry.value)
    raise BoxPushError(f"{path}: no '{METADATA_KEY}' metadata; not a boxpush2d policy export")
