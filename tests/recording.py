"""One short recorded Push-v0 episode with rays, of random actions: shared by the format and render tests."""

import gymnasium as gym

import boxpush2d  # noqa: F401 - registers the envs
from boxpush2d.episodes import RecordEpisodes


def random_episode(seed: int, steps: int):
    """(the recording env, its one episode): `steps` random actions drawn from `seed`, until truncation."""
    env = RecordEpisodes(gym.make("boxpush2d/Push-v0", max_steps=steps), rays=True)
    env.reset(seed=seed)
    env.action_space.seed(seed)
    for _ in range(steps):
        env.step(env.action_space.sample())
    (ep,) = env.episodes
    return env, ep
