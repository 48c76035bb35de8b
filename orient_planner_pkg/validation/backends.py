"""Where a job's chunks run: this process, every core in processes, or a Ray cluster.

Every backend calls the same :func:`~.chunks.run_chunk` on the same chunks and the results are
put back in index order, so a seed gives the same outcomes whatever the backend, the worker
count and the chunk size.
"""

from __future__ import annotations

import multiprocessing
import os
import socket
import sys
import time
from collections.abc import Callable, Iterator
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from typing import Any, Literal

from .chunks import chunk_ranges, run_chunk
from .errors import BackendUnavailableError, ClusterUnreachableError, InvalidJobError
from .job import ValidationJob
from .outcomes import Outcomes

Backend = Literal["local", "ray"]
BACKENDS: tuple[Backend, ...] = ("local", "ray")
#: Seconds a cluster address gets to accept a TCP connection before it is called unreachable.
CONNECT_TIMEOUT = 5.0
#: Default ports: a Ray GCS (``host:port``) and a Ray client server (``ray://host:port``).
GCS_PORT = 6379
CLIENT_PORT = 10001

Progress = Callable[[int, int], None]
"""Called with (samples done, samples in all) after each chunk."""


def default_workers() -> int:
    """Every core this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not Linux
        return os.cpu_count() or 1


def default_chunk_size(job: ValidationJob, workers: int) -> int:
    """Math chunks are large array passes; physics chunks are a few trials, so that the
    progress bar moves and the workers stay evenly loaded."""
    if job.mode == "math":
        return max(256, min(4096, -(-job.samples // (4 * workers))))
    return max(1, min(8, -(-job.samples // (8 * workers))))


def run_job(
    job: ValidationJob,
    *,
    backend: Backend = "local",
    workers: int | None = None,
    address: str | None = None,
    chunk_size: int | None = None,
    progress: Progress | None = None,
) -> Outcomes:
    """Run every sample of ``job`` and return the outcomes in index order.

    Args:
        backend: ``local`` (processes on this machine) or ``ray``.
        workers: processes (local) or CPUs of a Ray instance started here; None = every core.
            With ``backend="ray"`` and an ``address`` the cluster decides.
        address: a Ray cluster (``host:port`` of its GCS, ``ray://host:port``, or ``auto``);
            None starts a local Ray instance.

    Raises:
        InvalidJobError: bad worker count or chunk size.
        BackendUnavailableError: Ray is not installed; ClusterUnreachableError: no cluster
            answered at ``address`` within :data:`CONNECT_TIMEOUT` s.
    """
    if backend not in BACKENDS:
        raise InvalidJobError(f"backend must be one of {', '.join(BACKENDS)}, got {backend!r}")
    if workers is not None and not (isinstance(workers, int) and workers >= 1):
        raise InvalidJobError(f"workers must be a positive integer, got {workers!r}")
    if address is not None and backend != "ray":
        raise InvalidJobError("--address needs --backend ray", field="address")
    count = workers or default_workers()
    size = chunk_size or default_chunk_size(job, count)
    if size < 1:
        raise InvalidJobError(f"chunk size must be positive, got {size}")
    chunks = chunk_ranges(job.samples, size)
    done = 0
    results: list[Outcomes] = []
    if backend == "ray":
        stream = _ray_chunks(job, chunks, count, address)
    elif count == 1 or len(chunks) == 1:
        stream = (run_chunk(job, a, b) for a, b in chunks)
    else:
        stream = _process_chunks(job, chunks, count)
    try:
        for outcome in stream:
            results.append(outcome)
            done += len(outcome)
            if progress is not None:
                progress(done, job.samples)
    finally:
        if backend == "local" and job.mode == "physics":
            from orient_sim_pkg.plan_trials import shutdown

            shutdown()  # the in-process simulator of a one-worker run
    return Outcomes.concat(results)


def _process_chunks(
    job: ValidationJob, chunks: list[tuple[int, int]], workers: int
) -> Iterator[Outcomes]:
    # fork: workers start at once with the parent's imports (nothing here holds a pybullet
    # connection or a thread pool before the fork); spawn where fork does not exist.
    methods = multiprocessing.get_all_start_methods()
    context = multiprocessing.get_context("fork" if "fork" in methods else "spawn")
    with ProcessPoolExecutor(max_workers=min(workers, len(chunks)), mp_context=context) as pool:
        pending: set[Future[Outcomes]] = {pool.submit(run_chunk, job, a, b) for a, b in chunks}
        try:
            while pending:
                finished, pending = wait(pending, return_when=FIRST_COMPLETED)
                for future in finished:
                    yield future.result()
        finally:
            for future in pending:
                future.cancel()


#: What an HTTP/2 client sends first (RFC 9113 §3.4), then an empty SETTINGS frame.
_H2_PREFACE = b"PRI * HTTP/2.0\r\n\r\nSM\r\n\r\n" + bytes([0, 0, 0, 4, 0, 0, 0, 0, 0])
_H2_SETTINGS = 4


def check_reachable(address: str, timeout: float = CONNECT_TIMEOUT) -> None:
    """Raise ClusterUnreachableError unless a gRPC server (a Ray GCS or client server) answers
    at ``address`` within ``timeout`` s in all: the port must accept a TCP connection and
    answer the HTTP/2 preface with a SETTINGS frame, so a port that accepts and stays silent is
    caught here too, not after ``ray.init``'s own long wait. ``auto`` is left to Ray (it looks
    for a cluster started on this host)."""
    if address in ("auto", "local"):
        return
    text = address
    port = GCS_PORT
    if text.startswith("ray://"):
        text, port = text[len("ray://") :], CLIENT_PORT
    host, sep, port_text = text.rpartition(":")
    if not sep:
        host = text
    else:
        try:
            port = int(port_text)
        except ValueError as err:
            raise ClusterUnreachableError(
                f"cluster address {address!r} is not host:port", field="address"
            ) from err
    deadline = time.monotonic() + timeout
    try:
        with socket.create_connection((host.strip("[]"), port), timeout=timeout) as conn:
            conn.settimeout(max(0.05, deadline - time.monotonic()))
            conn.sendall(_H2_PREFACE)
            head = b""
            while len(head) < 9:
                chunk = conn.recv(9 - len(head))
                if not chunk:
                    break
                head += chunk
    except OSError as err:  # refused, unroutable, timed out
        reason = "no answer" if isinstance(err, TimeoutError) else (err.strerror or str(err))
        raise ClusterUnreachableError(
            f"no Ray cluster answers at {address} (port {port}): {reason} "
            f"(waited at most {timeout:g} s)",
            field="address",
        ) from err
    if len(head) < 9 or head[3] != _H2_SETTINGS:
        raise ClusterUnreachableError(
            f"no Ray cluster answers at {address} (port {port}): the port is open but does "
            f"not speak gRPC (waited at most {timeout:g} s)",
            field="address",
        )


def _import_ray() -> Any:
    try:
        import ray
    except ImportError as err:
        raise BackendUnavailableError(
            "Ray is not installed here: pip install 'orient-cell[cluster]' (ray==2.61.0)"
        ) from err
    return ray


def _ray_chunks(
    job: ValidationJob, chunks: list[tuple[int, int]], workers: int, address: str | None
) -> Iterator[Outcomes]:
    ray = _import_ray()
    started = False
    if not ray.is_initialized():
        if address is not None:
            check_reachable(address)
        try:
            ray.init(
                address=address,
                num_cpus=workers if address is None else None,
                include_dashboard=False,
                log_to_driver=False,
                logging_level="ERROR",
                configure_logging=False,
            )
        except (ConnectionError, RuntimeError, TimeoutError) as err:
            raise ClusterUnreachableError(
                f"Ray could not connect to {address}: {str(err).splitlines()[0]}", field="address"
            ) from err
        started = True
    try:
        task = ray.remote(num_cpus=1)(run_chunk)
        job_ref = ray.put(job)
        pending = [task.remote(job_ref, a, b) for a, b in chunks]
        while pending:
            finished, pending = ray.wait(pending, num_returns=1)
            for ref in finished:
                yield ray.get(ref)
    finally:
        if started:
            ray.shutdown()
            sys.stderr.flush()
