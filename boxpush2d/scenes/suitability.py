"""Which registered tasks can run a scene: `scenes validate` builds each env on it and reports."""

from __future__ import annotations

from boxpush2d.scenes.spec import SceneSpec


def task_fit(spec: SceneSpec) -> dict[str, str | None]:
    """Env id -> None where the env builds and resets on `spec`, else the reason it refuses."""
    import gymnasium as gym

    from boxpush2d.envs import ENV_IDS

    fit: dict[str, str | None] = {}
    for env_id in ENV_IDS:
        try:
            env = gym.make(env_id, scene=spec)  # the constructor builds the world, sensors and goal
            try:
                env.reset(seed=0)
                env.step(env.action_space.sample())  # the reward terms read the task's bodies
            finally:
                env.close()
            fit[env_id] = None
        except Exception as err:  # noqa: BLE001 - a report: every refusal is a reason, not a crash
            fit[env_id] = str(err).splitlines()[0] or type(err).__name__
    return fit
