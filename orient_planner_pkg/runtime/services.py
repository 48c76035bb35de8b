"""Services: serving documents through the carrier, and bounded calls.

:func:`serve_documents` is the one place where an exception becomes an ErrorResponse. Its
callback is a coroutine: when the answer is computed elsewhere (``workers``, or a handler that
returns a :class:`concurrent.futures.Future`) the executor thread is free while it waits, so one
long request (a plan being executed, a reset) holds no executor thread.

:class:`ServiceClient` calls a service with a bounded wait: it never uses
``spin_until_future_complete`` (on a long-lived executor each call of it leaves wake-up tasks
behind that every later spin walks, so calls get slower and slower), only ``call_async`` and a
wait on an event that the executor spinning elsewhere sets; a call that times out is removed
from the client's pending requests.
"""

from __future__ import annotations

import concurrent.futures
import threading
import time
import weakref
from collections.abc import Callable, Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any, Generic, TypeVar

from rclpy.callback_groups import CallbackGroup, ReentrantCallbackGroup
from rclpy.executors import Executor
from rclpy.node import Node
from rclpy.qos import qos_profile_services_default
from rclpy.service import Service
from rclpy.service_introspection import ServiceIntrospectionState
from rclpy.task import Future

from orient_msgs_json import Document, ErrorResponse
from orient_msgs_json.graph import ServiceSpec

from .carrier import carrier_request_to, carrier_response_to, fill_carrier_response
from .errors import ServiceCallError
from .interfaces import interface_class
from .qos import qos_profile

T = TypeVar("T")
Req = TypeVar("Req", bound=Document)
Ans = TypeVar("Ans", bound=Document)
D = TypeVar("D", bound=Document)


@dataclass(frozen=True)
class Outcome(Generic[Req]):
    """One answered call: the request (None when it could not be read), the answer document,
    its JSON text exactly as sent, and the time from receipt to answer (ms)."""

    request: Req | None
    answer: Document
    text: str
    elapsed_ms: float

    @property
    def ok(self) -> bool:
        """True unless the answer is an ErrorResponse."""
        return not isinstance(self.answer, ErrorResponse)


class InFlight:
    """How many calls of the services :func:`serve_documents` made on one node are being
    answered; :func:`~orient_planner_pkg.runtime.process.run_node` waits for none to be left
    before it shuts a multi-threaded executor down (rclpy's ``shutdown`` does not wait)."""

    def __init__(self) -> None:
        self._cond = threading.Condition()
        self._count = 0

    @contextmanager
    def call(self) -> Iterator[None]:
        """Count one call for the duration of the block."""
        with self._cond:
            self._count += 1
        try:
            yield
        finally:
            with self._cond:
                self._count -= 1
                self._cond.notify_all()

    def wait_idle(self, timeout: float) -> bool:
        """Wait (at most ``timeout`` s) until no call is being answered; True if none is."""
        with self._cond:
            return self._cond.wait_for(lambda: self._count == 0, timeout)


_IN_FLIGHT: weakref.WeakKeyDictionary[Node, InFlight] = weakref.WeakKeyDictionary()


def in_flight(node: Node) -> InFlight:
    """The calls being answered by ``node``'s document services."""
    return _IN_FLIGHT.setdefault(node, InFlight())


@dataclass(frozen=True)
class _Deferred(Generic[Req]):
    request: Req | None
    future: concurrent.futures.Future[Any]


async def wait_on(future: concurrent.futures.Future[T], executor: Executor | None) -> T:
    """Await a future that another thread completes, from a coroutine callback.

    rclpy's ``await`` on its own Future only yields; the executor resumes the coroutine when
    something else wakes it. So the future's completion wakes the executor explicitly
    (``Executor.wake``); without that the answer waits for the next unrelated event.
    """
    done: Future = Future()

    def finished(_f: concurrent.futures.Future[T]) -> None:
        done.set_result(None)
        if executor is not None:
            executor.wake()

    future.add_done_callback(finished)
    await done
    return future.result()


def serve_documents(
    node: Node,
    spec: ServiceSpec,
    request_type: type[Req],
    handler: Callable[[Req], Ans | concurrent.futures.Future[Ans]],
    *,
    max_bytes: int | Callable[[], int] | None = None,
    pointers: Mapping[str, str] | None = None,
    workers: concurrent.futures.Executor | None = None,
    introspection: bool = False,
    observe: Callable[[Outcome[Req]], None] | None = None,
    callback_group: CallbackGroup | None = None,
) -> Service:
    """Serve ``spec`` (the carrier type): read a ``request_type`` document, answer with what
    ``handler`` returns.

    ``handler`` may raise; any exception becomes an ErrorResponse (``success=false``) with the
    error's code and field (``pointers`` maps another layer's field names to JSON pointers
    into the request), anything not an OrientCellError is ``internal_error``. The answer's
    ``request_id`` echoes the request's. With ``workers`` the whole answer (reading, handler,
    writing) is computed on that pool; without it, on the thread that runs the callback (a
    MultiThreadedExecutor's worker: then the answer also leaves from there, with no second trip
    through the executor). ``max_bytes`` (or a callable giving it, read per call)
    bounds the request text. ``observe`` gets each :class:`Outcome` after the response is filled,
    on the thread that computed it; it must not block. With ``introspection`` every request and
    response is published on ``<service>/_service_event`` with its contents.

    The service gets its own ReentrantCallbackGroup unless ``callback_group`` is given: a
    coroutine callback that awaits keeps its callback group busy until it returns, so in the
    node's default (mutually exclusive) group one waiting call would hold up every other
    callback of that group.
    """

    def error_for(err: Exception, doc: Req | None) -> ErrorResponse:
        # the one place where an exception becomes an ErrorResponse
        return ErrorResponse.from_exception(err, getattr(doc, "request_id", None), pointers)

    def finish(response: Any, doc: Req | None, result: Document, t0: float) -> None:
        try:
            fill_carrier_response(response, result)
        except Exception as err:  # an answer that breaks its own contract is our bug: say so
            text = f"the answer does not meet its contract: {type(err).__name__}: {err}"
            result = ErrorResponse("internal_error", text, None, getattr(doc, "request_id", None))
            fill_carrier_response(response, result)
        if observe is not None:
            elapsed_ms = (time.perf_counter() - t0) * 1e3
            observe(Outcome(doc, result, response.message, elapsed_ms))

    def first_pass(request: Any, response: Any) -> tuple[float, _Deferred[Req] | None]:
        t0 = time.perf_counter()  # the answer's own time, not the wait for a thread
        doc: Req | None = None
        result: Document | concurrent.futures.Future[Ans]
        try:
            limit = max_bytes() if callable(max_bytes) else max_bytes
            doc = carrier_request_to(request_type, request, max_bytes=limit)
            result = handler(doc)
        except Exception as err:
            result = error_for(err, doc)
        if isinstance(result, concurrent.futures.Future):
            return t0, _Deferred(doc, result)
        finish(response, doc, result, t0)
        return t0, None

    calls = in_flight(node)

    async def callback(request: Any, response: Any) -> Any:
        with calls.call():
            if workers is not None:
                pending = workers.submit(first_pass, request, response)
                t0, deferred = await wait_on(pending, node.executor)
            else:
                t0, deferred = first_pass(request, response)
            if deferred is not None:
                result: Document
                try:
                    result = await wait_on(deferred.future, node.executor)
                except Exception as err:  # raised by the work the handler handed off
                    result = error_for(err, deferred.request)
                finish(response, deferred.request, result, t0)
            return response

    service = node.create_service(
        interface_class(spec.type_name),
        spec.name,
        callback,
        qos_profile=qos_profile(spec.qos),
        callback_group=callback_group or ReentrantCallbackGroup(),
    )
    if introspection:
        service.configure_introspection(
            node.get_clock(), qos_profile_services_default, ServiceIntrospectionState.CONTENTS
        )
    return service


def serve_messages(
    node: Node,
    spec: ServiceSpec,
    callback: Callable[[Any, Any], Any],
    *,
    callback_group: CallbackGroup | None = None,
) -> Service:
    """Serve ``spec`` (any service type) with a plain ``callback(request, response)``."""
    return node.create_service(
        interface_class(spec.type_name),
        spec.name,
        callback,
        qos_profile=qos_profile(spec.qos),
        callback_group=callback_group,
    )


def wait_future(future: Future, timeout: float) -> bool:
    """Wait (at most ``timeout`` s) for an rclpy future that an executor spinning in another
    thread completes; True if it is done. Never spins."""
    event = threading.Event()
    future.add_done_callback(lambda _f: event.set())
    return event.wait(max(0.0, timeout)) or future.done()


class ServiceClient:
    """A client of one service on ``node``, with bounded calls.

    The node must be spun by an executor in another thread (the runtime's spin thread, or a
    :class:`~orient_planner_pkg.runtime.process.NodeThread`); do not call from a callback of a
    single-threaded executor that spins this node (it would wait for itself).
    """

    def __init__(
        self,
        node: Node,
        spec: ServiceSpec,
        *,
        callback_group: CallbackGroup | None = None,
    ) -> None:
        self.node = node
        self.spec = spec
        self._client = node.create_client(
            interface_class(spec.type_name),
            spec.name,
            qos_profile=qos_profile(spec.qos),
            callback_group=callback_group,
        )

    @property
    def name(self) -> str:
        """The service's name."""
        return self.spec.name

    def wait_for_service(self, timeout: float) -> bool:
        """Wait up to ``timeout`` s until a server is discovered; True if it is."""
        return bool(self._client.wait_for_service(timeout_sec=max(0.0, timeout)))

    def send(self, request: Any) -> Future:
        """Send a request message without waiting; the future holds the response message."""
        return self._client.call_async(request)

    def forget(self, future: Future) -> None:
        """Drop a request sent with :meth:`send` that will not be waited for any longer."""
        self._client.remove_pending_request(future)

    def call_message(self, request: Any, timeout: float) -> Any:
        """Send ``request`` and wait for the response message, at most ``timeout`` s in all
        (discovery included).

        Raises:
            ServiceCallError: no server (code ``service_unavailable``) or no answer in time
                (``timeout``).
        """
        deadline = time.monotonic() + timeout
        if not self.wait_for_service(timeout):
            raise ServiceCallError(f"{self.name} is not available (waited {timeout:g} s)")
        future = self.send(request)
        if not wait_future(future, deadline - time.monotonic()):
            self._client.remove_pending_request(future)
            raise ServiceCallError(
                f"{self.name} did not answer within {timeout:g} s", code="timeout"
            )
        return future.result()

    def call(self, request: Document, response_type: type[D], timeout: float) -> D:
        """Call a carrier service with a document and read a ``response_type`` answer.

        Raises:
            ServiceCallError: unavailable or no answer in time.
            RemoteError: the server answered with an ErrorResponse (its code and field).
            ContractError: the answer is not a ``response_type`` document.
        """
        response = self.call_message(self.request_message(request), timeout)
        return carrier_response_to(response, response_type)

    def request_message(self, doc: Document) -> Any:
        """The carrier request message holding ``doc``."""
        return self.request_message_text(doc.to_json())

    def request_message_text(self, text: str) -> Any:
        """The carrier request message holding ``text`` as it is (e.g. a recorded request)."""
        message = interface_class(self.spec.type_name).Request()
        message.load_namespace = text
        return message

    def destroy(self) -> None:
        """Destroy the underlying rclpy client."""
        self.node.destroy_client(self._client)
