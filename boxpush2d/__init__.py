"""boxpush2d: top-down 2D box-pushing worlds for agent animation and robot learning."""

from boxpush2d.envs import ENV_IDS, register_envs

__version__ = "0.1.0"

register_envs()

__all__ = ["ENV_IDS", "__version__"]
