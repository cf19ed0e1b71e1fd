"""Rendering: frames (and later trajectories, video and the browser viewer)."""
