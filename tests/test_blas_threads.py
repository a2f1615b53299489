"""blas_threads.one_blas_thread: BLAS on one thread inside, what was there before restored after the
last of nested or concurrent uses leaves (threadpoolctl's own report of the BLAS libraries)."""
import threading

import numpy as np  # noqa: F401  (loads numpy's BLAS, which threadpoolctl then reports)
import pytest

threadpoolctl = pytest.importorskip("threadpoolctl")

from infinite_beam.blas_threads import one_blas_thread  # noqa: E402


def _blas_threads():
    return sorted({lib["num_threads"] for lib in threadpoolctl.threadpool_info() if lib["user_api"] == "blas"})


def test_one_thread_inside_and_the_limits_restored_by_the_last_to_leave():
    with threadpoolctl.threadpool_limits(limits=2, user_api="blas"):  # (a known start, on any machine)
        before = _blas_threads()
        if max(before, default=0) != 2:  # (a BLAS built for one thread, or none that threadpoolctl sees)
            pytest.skip(f"BLAS reports {before} threads after a limit of 2")
        with one_blas_thread():
            assert _blas_threads() == [1]
            with one_blas_thread():  # nested: the same limit
                assert _blas_threads() == [1]
            assert _blas_threads() == [1]  # the outer one still holds
        assert _blas_threads() == before


def test_concurrent_threads_share_one_limit(monkeypatch):
    # thread A enters first and leaves first: the limit stays while B runs, and B, the last to leave,
    # restores it (a context per thread would have restored A's saved state under B). The limiter is
    # recorded here rather than read back from OpenBLAS, whose reported count depends on which thread
    # set it (measured with OpenBLAS 0.3.31).
    from infinite_beam import blas_threads

    log = []

    class Limiter:
        def __init__(self):
            log.append("set")

        def restore_original_limits(self):
            log.append("restored")

    monkeypatch.setattr(blas_threads, "_limit", Limiter)
    a_in, b_in, a_out = threading.Event(), threading.Event(), threading.Event()
    seen = {}

    def a():
        with one_blas_thread():
            a_in.set()
            assert b_in.wait(10)
        a_out.set()

    def b():
        assert a_in.wait(10)
        with one_blas_thread():
            b_in.set()
            assert a_out.wait(10)
            seen["b after a left"] = list(log)

    threads = [threading.Thread(target=a), threading.Thread(target=b)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(20)
    assert seen["b after a left"] == ["set"]  # one limit, still held
    assert log == ["set", "restored"] and blas_threads._depth == 0


def test_without_threadpoolctl_nothing_changes(monkeypatch):
    # e.g. an FMU's host with numpy and scipy only: the context does nothing (the same results, slower)
    import sys

    from infinite_beam import blas_threads

    monkeypatch.setitem(sys.modules, "threadpoolctl", None)  # (import threadpoolctl raises ImportError)
    assert blas_threads._limit() is None
    with one_blas_thread():
        assert blas_threads._depth == 1
    assert blas_threads._depth == 0
