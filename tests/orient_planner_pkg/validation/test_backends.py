"""One seed, one result: 1 worker, 2 worker processes and Ray give identical outcomes; bad
backends and addresses are refused within a bounded wait."""

from __future__ import annotations

import socket
import time

import pytest

from orient_planner_pkg.core import plan
from orient_planner_pkg.parts import load_builtin_part
from orient_planner_pkg.validation import (
    BackendUnavailableError,
    ClusterUnreachableError,
    InvalidJobError,
    Span,
    check_reachable,
    job_for_plan,
    run_job,
)
from orient_planner_pkg.validation.outcomes import CODE


def _math_job(samples: int = 3000, seed: int = 5):
    doc = load_builtin_part("fourgon")
    nominal = plan(doc.vertices, "push_grasp", doc.center_of_mass)
    # the nominal plan over a class it is not made for: hits and misses both occur
    return job_for_plan(
        doc,
        nominal,
        vertex_tolerance=2.0,
        com_tolerance=2.0,
        samples=samples,
        seed=seed,
        mode="math",
        jaw_friction=Span(0.0, 0.2),
    )


def test_one_worker_two_processes_and_any_chunk_size_give_the_same_outcomes() -> None:
    job = _math_job()
    one = run_job(job, workers=1)
    two = run_job(job, workers=2, chunk_size=257)
    assert 0 < one.count("ok") < len(one)  # not a trivial job
    assert one.digest() == two.digest()
    assert list(two.index) == list(range(job.samples))


def test_another_seed_gives_other_instances() -> None:
    assert (
        run_job(_math_job(seed=5), workers=1).digest()
        != run_job(_math_job(seed=6), workers=1).digest()
    )


def test_a_refused_port_is_unreachable_at_once() -> None:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    started = time.monotonic()
    with pytest.raises(ClusterUnreachableError, match=f"127.0.0.1:{port}"):
        check_reachable(f"127.0.0.1:{port}")
    with pytest.raises(ClusterUnreachableError, match="no Ray cluster"):
        run_job(_math_job(samples=10), backend="ray", address=f"ray://127.0.0.1:{port}")
    assert time.monotonic() - started < 10


def test_a_port_that_accepts_and_stays_silent_is_given_up_within_the_bound() -> None:
    with socket.socket() as server:
        server.bind(("127.0.0.1", 0))
        server.listen()  # connections complete in the backlog; nothing is ever sent
        port = server.getsockname()[1]
        started = time.monotonic()
        with pytest.raises(ClusterUnreachableError, match=r"no answer \(waited at most 0.5 s"):
            check_reachable(f"127.0.0.1:{port}", timeout=0.5)
        assert time.monotonic() - started < 3


def test_a_port_that_answers_but_not_in_grpc_is_not_a_cluster() -> None:
    import threading

    with socket.socket() as server:
        server.bind(("127.0.0.1", 0))
        server.listen()
        port = server.getsockname()[1]

        def answer() -> None:
            conn, _ = server.accept()
            with conn:
                conn.sendall(b"HTTP/1.1 400 Bad Request\r\n\r\n")

        thread = threading.Thread(target=answer, daemon=True)
        thread.start()
        with pytest.raises(ClusterUnreachableError, match="does not speak gRPC"):
            check_reachable(f"127.0.0.1:{port}", timeout=2.0)
        thread.join(timeout=5)


def test_an_address_without_ray_and_bad_worker_counts_are_refused() -> None:
    with pytest.raises(InvalidJobError, match="--address needs --backend ray"):
        run_job(_math_job(samples=10), address="127.0.0.1:6379")
    with pytest.raises(InvalidJobError, match="workers"):
        run_job(_math_job(samples=10), workers=0)


@pytest.fixture(scope="module")
def local_ray():
    ray = pytest.importorskip(
        "ray",
        reason="Ray is not installed (pip install 'orient-cell[cluster]'; it is in the "
        "test extras, so make test has it)",
    )
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False, configure_logging=False)
    yield ray
    ray.shutdown()


def test_ray_gives_the_same_outcomes_as_local_processes(local_ray) -> None:
    job = _math_job()
    local = run_job(job, workers=2)
    on_ray = run_job(job, backend="ray", workers=2, chunk_size=500)
    assert on_ray.digest() == local.digest()
    assert local_ray.is_initialized()  # a running instance is used, not shut down


def test_without_ray_the_backend_says_how_to_get_it(monkeypatch) -> None:
    import builtins

    real = builtins.__import__

    def no_ray(name, *args, **kwargs):
        if name == "ray":
            raise ImportError("no ray here")
        return real(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_ray)
    with pytest.raises(BackendUnavailableError, match=r"orient-cell\[cluster\]"):
        run_job(_math_job(samples=10), backend="ray")


def test_a_tiny_margin_plan_fails_under_tolerance_and_the_class_plan_does_not() -> None:
    from orient_planner_pkg.parts.population import population_part

    doc = population_part(50).to_part()  # its shortest squeeze plan keeps only ±0.3°
    nominal = plan(doc.vertices, "squeeze")
    assert nominal.smallest_margin is not None and nominal.smallest_margin < 0.006
    job = job_for_plan(doc, nominal, vertex_tolerance=0.2, samples=2000, seed=0, mode="math")
    out = run_job(job, workers=1)
    assert out.count("off_prediction") > 200  # about a quarter at ±0.2 mm
    guaranteed = plan(doc.vertices, "squeeze", vertex_tolerance=0.2)
    job = job_for_plan(doc, guaranteed, vertex_tolerance=0.2, samples=2000, seed=0, mode="math")
    out = run_job(job, workers=1)
    assert out.count("ok") == 2000
    assert CODE["ok"] == 0
