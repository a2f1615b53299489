"""The stepped twin of ``reference.exact_response``: a port's response to a load history
from rest, the load held over each step at its value at the step midpoint (exact for a
pulse whose ends lie on the step grid), w(0) = 0. One place for what the command line, the
paper's reproduction, the FMU validation and the README's quick start do."""
from __future__ import annotations

import numpy as np

from ..checks import check_real
from ..reference.yardstick import Response

__all__ = ["held_samples", "port_response"]


def held_samples(load, h: float, n: int) -> np.ndarray:
    """The values of ``load`` held over each of n steps of h [s]: load at (j + 1/2) h."""
    return load(h * np.arange(n) + 0.5 * h)


def port_response(boundary, load, *, t_end: float) -> Response:
    """The admittance port ``boundary`` (a Timoshenko or Euler-Bernoulli boundary) under ``load``
    [N or N m] from rest over 0 <= t <= t_end [s], at its own step h: Response(t, w) on the
    grid of ``exact_response(..., dt=h)``."""
    h = boundary.h
    n = int(round(check_real("end time t_end", t_end, "s", low=0.0, low_open=True) / h))
    t = h * np.arange(n + 1)
    w = np.concatenate([[0.0], boundary.run(held_samples(load, h, n))])
    return Response(t=t, w=w, info={"h": h, "steps": n, "load": "held at step midpoints"})
