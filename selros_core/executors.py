"""Where the homes of ``selros eval`` run: in this process, on a local process pool or on Ray.

Every executor takes the jobs, a worker count, an address (Ray only) and the task that runs
one job (it never raises), and yields one result dict per job as jobs finish.
"""

from __future__ import annotations

from typing import Any, Callable, Generator, Iterator

from .errors import SelrosError
from .registry import default_registry

Task = Callable[[dict[str, Any]], dict[str, Any]]
WORKER_DIED = "the worker process died while running this home (out of memory or a crash in native code)"


def run_in_process(jobs: list[dict[str, Any]], workers: int, address: str | None, task: Task) -> Iterator[dict[str, Any]]:
    """Jobs one after the other in this process (which also sees plugins registered in-process)."""
    for job in jobs:
        yield task(job)


def plugin_modules(recipes: list[dict[str, Any]], dataset_kind: str) -> list[str]:
    """Modules of the pipeline and its outputs, of every plugin the recipes use and of the dataset reader."""
    registry = default_registry()
    modules = {"selros_core.evaluate", "selros_core.pipeline", "selros_core.overview",
               registry.spec("dataset", dataset_kind).target.partition(":")[0]}
    for recipe in recipes:
        for kind in ("segmenter", "detector", "interpreter", "labeler", "backend", "merger"):
            config = recipe.get(kind)
            if config is not None and (kind != "backend" or recipe.get("labeler") is not None):
                modules.add(registry.spec(kind, config["name"]).target.partition(":")[0])
    return sorted(modules)


def start_fork_server(modules: list[str]) -> None:
    """Start the fork server now, importing these modules once for all workers, while this process goes on."""
    import multiprocessing
    from multiprocessing import forkserver

    if "forkserver" in multiprocessing.get_all_start_methods():
        multiprocessing.get_context("forkserver").set_forkserver_preload(modules)
        forkserver.ensure_running()


def _worker_context():
    """Workers fork from the fork server (spawned where there is no fork)."""
    import multiprocessing

    method = "forkserver" if "forkserver" in multiprocessing.get_all_start_methods() else "spawn"
    return multiprocessing.get_context(method)


def _init_worker() -> None:
    """Homes run in parallel processes: keep OpenCV to one thread per worker."""
    import cv2

    cv2.setNumThreads(1)


def run_process_pool(jobs: list[dict[str, Any]], workers: int, address: str | None,
                     task: Task) -> Iterator[dict[str, Any]]:
    """Jobs on a pool of spawned processes, at most two in flight per worker; ``task`` runs one job.

    When a worker process dies, every home in flight then is a suspect: the other homes go
    on on a new pool, then each suspect runs again alone, so that only a home that kills
    its worker on its own is reported failed.
    """
    queue = list(reversed(jobs))
    suspects: list[dict[str, Any]] = []
    while queue:
        suspects += yield from _pool_pass(queue, workers, task)
    for job in suspects:
        if (yield from _pool_pass([job], 1, task)):
            yield {"key": job["key"], "home": job["home"], "error": WORKER_DIED}


def _pool_pass(queue: list[dict[str, Any]], workers: int, task: Task) -> Generator[dict[str, Any], None, list]:
    """Run jobs popped from ``queue`` on a new pool until it is empty or a worker dies.

    Yields the results; returns the jobs that were in flight when a worker died (none if none did).
    """
    from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
    from concurrent.futures.process import BrokenProcessPool

    pool = ProcessPoolExecutor(max_workers=workers, mp_context=_worker_context(), initializer=_init_worker)
    in_flight: dict[Any, dict[str, Any]] = {}
    died: list[dict[str, Any]] = []
    try:
        while queue or in_flight:
            while queue and len(in_flight) < 2 * workers and not died:
                job = queue.pop()
                in_flight[pool.submit(task, job)] = job
            if not in_flight:
                break
            done, _ = wait(in_flight, return_when=FIRST_COMPLETED)
            for future in done:
                job = in_flight.pop(future)
                try:
                    yield future.result()
                except BrokenProcessPool:
                    died.append(job)
    finally:
        pool.shutdown(wait=not died, cancel_futures=True)
    return died


def _check_reachable(address: str, timeout_s: float = 5.0) -> None:
    """Fail fast when nothing listens at a ``host:port`` or ``ray://host:port`` address (Ray would retry for minutes)."""
    import socket

    host, sep, port = address.removeprefix("ray://").rpartition(":")
    if not sep or not port.isdigit():
        return  # "auto", "local" and other forms Ray resolves itself
    try:
        socket.create_connection((host, int(port)), timeout=timeout_s).close()
    except OSError as error:
        raise SelrosError(f"no Ray cluster answers at {address} ({error.strerror or error}); start one with "
                          "`ray start --head` and pass the address it prints, or leave out --address for a "
                          "local Ray instance") from None


def run_ray(jobs: list[dict[str, Any]], workers: int | None, address: str | None, task: Task) -> Iterator[dict[str, Any]]:
    """Jobs as Ray tasks (one CPU each) on the cluster at ``address``, or on a local Ray instance."""
    try:
        import ray
    except ImportError:
        raise SelrosError("--executor ray needs the ray package; install it with "
                          "pip install 'selros-core[ray]'") from None
    started_here = not ray.is_initialized()
    if started_here:
        if address:
            _check_reachable(address)
        try:
            if address:
                ray.init(address=address, log_to_driver=False)
            else:
                ray.init(num_cpus=workers, include_dashboard=False, log_to_driver=False)
        except Exception as error:
            where = f"the Ray cluster at {address}" if address else "a local Ray instance"
            raise SelrosError(f"could not connect to {where}: {type(error).__name__}: {error}") from None
    try:
        remote = ray.remote(num_cpus=1, max_retries=1)(task)
        capacity = workers or max(1, int(ray.cluster_resources().get("CPU", 1)))
        queue = list(reversed(jobs))
        in_flight: dict[Any, dict[str, Any]] = {}
        while queue or in_flight:
            while queue and len(in_flight) < 2 * capacity:
                job = queue.pop()
                in_flight[remote.remote(job)] = job
            ready, _ = ray.wait(list(in_flight), num_returns=1)
            for ref in ready:
                job = in_flight.pop(ref)
                try:
                    yield ray.get(ref)
                except Exception as error:  # a worker crash surfaces here as a Ray error
                    yield {"key": job["key"], "home": job["home"], "error": f"Ray task failed: {type(error).__name__}"}
    finally:
        if started_here:
            ray.shutdown()


EXECUTORS: dict[str, Callable[..., Iterator[dict[str, Any]]]] = {"process": run_process_pool, "ray": run_ray}
