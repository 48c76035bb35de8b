"""Worker processes for large parts, so that they never hold the node's GIL.

A 1,001-vertex plan is about a hundred milliseconds of Python and numpy. On a planning thread of
the node it would hold the interpreter lock in 5 ms slices against every small request planned
beside it; in a worker process it holds only its own. :class:`PlanWorkers` owns that pool: a
request is answered there in full (:func:`answer_in_worker`) and comes back as a document, an
ErrorResponse included, so no exception has to cross the process boundary. A worker that dies
(killed, out of memory) fails only the requests it held (``internal_error``); the next large
request starts a fresh pool.
"""

from __future__ import annotations

import concurrent.futures
import multiprocessing
import threading
from concurrent.futures.process import BrokenProcessPool

from orient_msgs_json import ErrorResponse, PlanRequest, PlanResponse
from orient_planner_pkg.nodes.planner_service import (
    CORE_FIELD_POINTERS,
    PlannerSettings,
    answer,
)

Answer = PlanResponse | ErrorResponse


def answer_in_worker(request: PlanRequest, settings: PlannerSettings) -> Answer:
    """:func:`~.planner_service.answer`, with a refusal returned as its ErrorResponse."""
    try:
        return answer(request, settings)
    except Exception as err:  # the worker side of the service's one error boundary
        return ErrorResponse.from_exception(err, request.request_id, CORE_FIELD_POINTERS)


class PlanWorkers:
    """A pool of ``processes`` worker processes (spawned: the node's DDS threads are never
    forked) that plan whole requests."""

    def __init__(self, processes: int) -> None:
        self.processes = processes
        self._lock = threading.Lock()
        self._pool: concurrent.futures.ProcessPoolExecutor | None = None
        self._closed = False

    def _fresh_pool(self) -> concurrent.futures.ProcessPoolExecutor:
        return concurrent.futures.ProcessPoolExecutor(
            self.processes, mp_context=multiprocessing.get_context("spawn")
        )

    def submit(
        self, request: PlanRequest, settings: PlannerSettings
    ) -> concurrent.futures.Future[Answer]:
        """Plan ``request`` in a worker; the future holds its answer document.

        Raises:
            RuntimeError: the pool is closed (the node is shutting down).
        """
        with self._lock:
            if self._closed:
                raise RuntimeError("the planner's worker processes are shut down")
            if self._pool is None:
                self._pool = self._fresh_pool()
            try:
                return self._pool.submit(answer_in_worker, request, settings)
            except BrokenProcessPool:
                # a worker died since the last request: its requests have failed; start anew
                self._pool.shutdown(wait=False, cancel_futures=True)
                self._pool = self._fresh_pool()
                return self._pool.submit(answer_in_worker, request, settings)

    def close(self) -> None:
        """Stop the workers (requests still queued are cancelled)."""
        with self._lock:
            self._closed = True
            pool, self._pool = self._pool, None
        if pool is not None:
            pool.shutdown(wait=True, cancel_futures=True)
