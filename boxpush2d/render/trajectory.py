"""Moved to `boxpush2d.episodes` (the format and the one recorder); this name stays only so that branches
written before the move still import. New code imports `boxpush2d.episodes`."""

from boxpush2d.episodes.format import *  # noqa: F403
from boxpush2d.episodes.format import TrajectoryError, _migrate_v1  # noqa: F401
from boxpush2d.episodes.recorder import EpisodeRecorder, RecordEpisodes  # noqa: F401
