"""Two masters that couple the rail FMU and the wheel FMU (``infinite-beam
build-fmu``; ``--component wheel`` for the wheel) as an integration engineer
would: a plain fmpy loop (Jacobi) and libcosim's fixed-step algorithm
(libcosimpy, the ``cosim`` extra). ``examples/wheel_cosimulation.py`` runs
both against the monolithic and exact solutions (``cosim.wheel``); the tests
drive the FMUs with them.
"""
from __future__ import annotations

import numpy as np

from ..exceptions import InputError

__all__ = ["cosimulate_fmpy", "cosimulate_libcosim"]


def cosimulate_fmpy(beam_fmu, wheel_fmu, *, dt: float, t_end: float, beam_params=None, wheel_params=None):
    """Jacobi co-simulation of the rail FMU and the wheel FMU in a plain fmpy
    master loop with communication step dt [s]. Returns (t, w_rail, F_c);
    stops early (returns what it has) if a doStep fails or values blow up."""
    from ..fmu.validation import open_slave

    pairs = ((beam_fmu, beam_params or {}, "rail"), (wheel_fmu, wheel_params or {}, "wheel"))
    slaves = [open_slave(path, name=name, start_values=params) for path, params, name in pairs]  # (initialised)
    (rail, rv), (wheel, wv) = slaves
    N = int(round(t_end / dt))
    t = dt * np.arange(N + 1)
    w = np.zeros(N + 1)
    Fc = np.zeros(N + 1)
    try:
        for i in range(N):
            rail.setReal([rv["F"]], [Fc[i]])
            wheel.setReal([wv["w_rail"]], [w[i]])
            rail.doStep(t[i], dt)
            wheel.doStep(t[i], dt)
            w[i + 1] = rail.getReal([rv["w"]])[0]
            Fc[i + 1] = wheel.getReal([wv["F_contact"]])[0]
            if not np.isfinite(w[i + 1]) or abs(w[i + 1]) > 1.0:
                return t[: i + 2], w[: i + 2], Fc[: i + 2]
    finally:
        for s, _ in slaves:
            s.terminate()
            s.freeInstance()
    return t, w, Fc


def cosimulate_libcosim(beam_fmu, wheel_fmu, *, dt: float, t_end: float, beam_params=None,
                        wheel_params=None):
    """The same coupled system in libcosim (libcosimpy), fixed-step master with
    step dt [s] (rounded to whole nanoseconds). Returns (t, w_rail, F_c)."""
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    log_output_level(CosimLogLevel.WARNING)
    step_ns = int(round(dt * 1e9))
    execution = CosimExecution.from_step_size(step_size=step_ns)
    rail = execution.add_local_slave(CosimLocalSlave(fmu_path=str(beam_fmu), instance_name="rail"))
    wheel = execution.add_local_slave(CosimLocalSlave(fmu_path=str(wheel_fmu), instance_name="wheel"))
    ref = {}
    for idx in (rail, wheel):
        ref[idx] = {v.name.decode(): v.reference for v in execution.slave_variables(idx)}
    for idx, params in ((rail, beam_params or {}), (wheel, wheel_params or {})):
        for k, v in params.items():
            if isinstance(v, int):
                execution.integer_initial_value(idx, ref[idx][k], v)
            else:
                execution.real_initial_value(idx, ref[idx][k], float(v))
    execution.connect_real_variables(rail, ref[rail]["w"], wheel, ref[wheel]["w_rail"])
    execution.connect_real_variables(wheel, ref[wheel]["F_contact"], rail, ref[rail]["F"])
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer)
    N = int(round(t_end / dt))
    w = np.zeros(N + 1)
    Fc = np.zeros(N + 1)
    for i in range(N):
        if not execution.step():
            raise InputError(f"libcosim step {i} failed")
        w[i + 1] = observer.last_real_values(rail, [ref[rail]["w"]])[0]
        Fc[i + 1] = observer.last_real_values(wheel, [ref[wheel]["F_contact"]])[0]
    return step_ns * 1e-9 * np.arange(N + 1), w, Fc
