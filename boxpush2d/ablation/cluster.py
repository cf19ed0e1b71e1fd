"""A Ray cluster of several nodes on this one machine: a head and worker raylets on 127.0.0.1
(`ray.cluster_utils.Cluster`), for the multi-node tests (tests/ablation/test_ray_cluster.py) and the
cluster benchmark (experiments/benchmarks/ray_cluster_speedup.py). Runs go to the nodes that declare
the custom resource WORKER (the runner's `resource=` / `--ray-resource`), as on a real cluster."""

from __future__ import annotations

import os
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

WORKER = "boxpush2d_worker"  # the custom resource a node declares to take runs
LOOPBACK = "127.0.0.1"
NODE_WAIT = 120.0  # [s] the bound on a raylet's start: three of them on two busy cores take a while
# Ray's own switches, set while the cluster lives (its processes read them at start, and this one's
# ENABLE_RAY_CLUSTER at import): every node on the loopback address, and the task workers at the
# driver's priority (Ray's default nice 15 starves them behind anything else on the machine, which
# makes a test slow and a benchmark's wall clock a measure of the other load), and idle task workers
# kept up to 4 per node, so that a second driver's workers on a 1-CPU node do not push out the first
# driver's warm ones (each new one imports torch again: seconds).
ENVIRON = {"RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER": "0", "RAY_worker_niceness": "0", "RAY_num_workers_soft_limit": "4"}


def add_worker(cluster, cpus: int, resource: str = WORKER):
    """A worker raylet of `cpus` CPUs and as many units of `resource`, up and registered."""
    node = cluster.add_node(num_cpus=cpus, resources={resource: cpus}, node_ip_address=LOOPBACK)
    cluster.wait_for_nodes(timeout=NODE_WAIT)
    return node


@contextmanager
def local_cluster(head_cpus: int = 1, workers: tuple[int, ...] = (), head_runs: bool = False) -> Iterator[Any]:
    """A head of `head_cpus` CPUs (declaring WORKER only if `head_runs`: else it drives and runs
    nothing) and one worker raylet per entry of `workers`, its CPU count. Every process it started is
    stopped on exit, the driver's connection (if any) first."""
    import ray
    from ray._private import ray_constants
    from ray.cluster_utils import Cluster

    saved = {k: os.environ.get(k) for k in ENVIRON}
    os.environ.update(ENVIRON)
    ray_constants.ENABLE_RAY_CLUSTER = False
    cluster = None
    try:
        head = {"num_cpus": head_cpus, "include_dashboard": False, "node_ip_address": LOOPBACK}
        if head_runs:
            head["resources"] = {WORKER: head_cpus}
        cluster = Cluster(initialize_head=True, head_node_args=head)
        for cpus in workers:
            add_worker(cluster, cpus)
        yield cluster
    finally:
        if ray.is_initialized():
            ray.shutdown()
        if cluster is not None:
            cluster.shutdown()  # every raylet and the address file the head wrote
        ray_constants.ENABLE_RAY_CLUSTER = True
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


def connect(cluster) -> None:
    """This process as a driver of `cluster` (on the loopback address, its workers' output not shown)."""
    import ray

    ray.init(address=cluster.address, include_dashboard=False, log_to_driver=False, _node_ip_address=LOOPBACK)
