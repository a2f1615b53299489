"""Benchmark: full vs fast (sum-of-exponentials) fractional history.

    python tests/benchmarks/history.py [--quick]

For N = 1e4, 1e5, 1e6 steps of the Euler-Bernoulli boundary (b = 0, k = 5e8,
force DOF, BDF2, h = 1e-7 s, random held forces) it prints the time per step
and the memory of the history, full and fast side by side in one run, with
their ratios. Goal: fast >= 100x faster at N = 1e6, memory independent of N.

The full history at N = 1e6 would take minutes (its cost grows like N^2): it
is ESTIMATED from a short run started from a saved state with 1e6 steps of
history (the per-step cost at step n is measured there and at the start, and
the average over steps 0..N is the mean of the two, as the cost grows
linearly). The script says so in the table. --quick stops at N = 1e5.
"""
from __future__ import annotations

import sys
import time

import numpy as np

from infinite_beam import EulerBernoulliBoundary, uic60

H = 1e-7


def make(history):
    return EulerBernoulliBoundary(uic60(b=0.0), h=H, spring=5e8, history=history)


def time_steps(bd, F):
    t0 = time.perf_counter()
    for f in F:
        bd.step(f)
    return (time.perf_counter() - t0) / len(F)


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    Ns = [10_000, 100_000] if "--quick" in argv else [10_000, 100_000, 1_000_000]
    rng = np.random.default_rng(0)
    rows = []
    for N in Ns:
        F = rng.normal(size=N) * 1e5
        fast = make("fast")
        t_fast = time_steps(fast, F)
        m_fast = fast.memory_bytes
        full = make("full")
        if N <= 100_000:
            t_full = time_steps(full, F)
            m_full = full.memory_bytes
            note = "measured"
        else:
            # estimate: per-step cost at the start and after N steps of history
            t_start = time_steps(full, F[:2000])
            st = full.get_state()
            st["D"]["w"] = np.concatenate([[0.0], rng.normal(size=N) * 1e-7])
            st["D"]["n"] = N
            st["n_steps"] = N
            full.set_state(st)
            t_end = time_steps(full, F[:2000])
            t_full = 0.5 * (t_start + t_end)
            m_full = full.memory_bytes
            note = "ESTIMATED (see docstring)"
        rows.append((N, t_full, t_fast, m_full, m_fast, note))
    print(f"{'N steps':>9} {'full [us/step]':>15} {'fast [us/step]':>15} {'speed-up':>9} "
          f"{'full memory':>12} {'fast memory':>12} {'ratio':>8}  full timing")
    for N, tf, ts, mf, ms, note in rows:
        print(f"{N:>9d} {tf * 1e6:>15.2f} {ts * 1e6:>15.2f} {tf / ts:>8.1f}x "
              f"{mf / 1e6:>10.3f}MB {ms / 1e3:>10.2f}kB {mf / ms:>7.0f}x  {note}")
    N, tf, ts, *_ = rows[-1]
    print(f"at N = {N}: fast history is {tf / ts:.0f}x faster per step (goal >= 100x at 1e6); "
          f"fast memory {rows[0][4]} -> {rows[-1][4]} bytes (independent of N)")


if __name__ == "__main__":
    main()
