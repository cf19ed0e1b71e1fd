"""Episodes: the trajectory format and the one recorder that training, evaluation and the animator use."""

from boxpush2d.episodes.format import (
    CONTACT_KINDS,
    FORMAT,
    TRAJECTORY_FILE,
    VERSION,
    Episode,
    TrajectoryError,
    load_trajectory,
    save_trajectory,
    trajectory_path,
)
from boxpush2d.episodes.recorder import EpisodeRecorder, RecordEpisodes

__all__ = [
    "CONTACT_KINDS",
    "FORMAT",
    "TRAJECTORY_FILE",
    "VERSION",
    "Episode",
    "EpisodeRecorder",
    "RecordEpisodes",
    "TrajectoryError",
    "load_trajectory",
    "save_trajectory",
    "trajectory_path",
]
