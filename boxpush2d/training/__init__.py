"""Training: learners, intrinsic rewards and task metrics."""
