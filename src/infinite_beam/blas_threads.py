"""How many threads BLAS may take while the package computes: one (the one owner of that policy).

The package's BLAS work is small: a fit's least-squares matrices (~1300 x 65) and a vehicle-track
run's load vectors (a chunk of steps at a time). Threaded BLAS made the fits 4-6 times slower on a
2-core machine (the moment DOF, order auto: 2.5-3.7 s against 0.63 s), and OpenBLAS's idle threads,
spinning beside the compiled step loop, made two vehicle-track runs side by side 1.4 times slower
(docs/vehicle-track.md, "Speed"). A study's worker threads take it too, as Dask's worker processes do
(their environment has OPENBLAS_NUM_THREADS=1), so that a table does not depend on the workers' kind.
"""
from __future__ import annotations

import contextlib
import threading

__all__ = ["one_blas_thread"]

_lock = threading.Lock()
_depth = 0
_limiter = None


@contextlib.contextmanager
def one_blas_thread():
    """BLAS limited to one thread inside (threadpoolctl, a dependency; without it nothing changes).
    Nested and concurrent uses (threads of one process) share one limit: the first to enter sets it,
    the last to leave restores what was there before."""
    global _depth, _limiter
    with _lock:
        if _depth == 0:
            _limiter = _limit()
        _depth += 1
    try:
        yield
    finally:
        with _lock:
            _depth -= 1
            if _depth == 0 and _limiter is not None:
                _limiter.restore_original_limits()
                _limiter = None


def _limit():
    try:
        from threadpoolctl import threadpool_limits
    except ImportError:  # e.g. an FMU host with numpy and scipy only: the same results, slower
        return None
    return threadpool_limits(limits=1, user_api="blas")
