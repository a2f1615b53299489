"""Validation harness for the FMUs, driven by fmpy.

``validate(path)`` runs fmpy's structural
validation, then simulates the paper's systems through the FMU with fmpy and
compares with the exact yardstick (reported) and with the library's own
boundary object under the same inputs (must agree to 1e-12 relative: the
FMU adds no error). Returns the problems found and a table of results.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..beam import uic60
from ..exceptions import InputError
from ..ports import port_response
from ..ports.end import EndBoundary
from ..rational.cache import cached_fit
from ..reference.end_yardstick import end_response
from .end_port import EndPortModel
from .parameters import END_PARAMETERS, end_fit_options
from .parameters import validated as check_params
from ..cases import FIG5, FIG6, IMPEDANCE_FIG5
from ..reference.loads import raised_cosine_pulse, rectangular_pulse
from ..reference.yardstick import exact_response, relative_l2_error

__all__ = ["FIG5_START", "FIG6_START", "check_fmu_file", "open_slave", "simulate", "validate"]

H = FIG5.h
#: start values that turn the default FMU into the paper's Fig. 5 / Fig. 6 systems (``cases``)
FIG5_START = FIG5.fmu_parameters()
FIG6_START = {**FIG6.fmu_parameters(), "history": 1}
#: FMU vs library boundary, relative to the peak (both FMU kinds, both models: the native Euler-Bernoulli
#: FMU is the library bit for bit, since the library sums the fractional history in the C loops' order)
AGREEMENT = 1e-12


def _kind(path) -> str | None:
    """Which infinite-beam port FMU this is (None: another FMU, or a co-simulation component)."""
    from fmpy import read_model_description

    md = read_model_description(str(path))
    if md.coSimulation is None:
        return None
    names = {v.name for v in md.modelVariables if v.causality == "input"}
    ident = md.coSimulation.modelIdentifier
    if ident.startswith("InfiniteBeamEnd"):
        return "end-admittance" if {"F", "M"} <= names else "end-impedance"
    if not ident.startswith("InfiniteBeam") or ident in ("InfiniteBeamVehicle", "InfiniteBeamTrack"):
        return None
    if {"F", "M"} <= names:
        return "admittance"
    if {"w", "v", "phi", "phi_dot"} <= names:
        return "impedance"
    return None


def check_fmu_file(path) -> Path:
    """``path`` as an FMU that can be read: a file, a zip archive whose members are intact, with
    a readable modelDescription.xml; otherwise ``InputError`` saying which of these it is not."""
    import zipfile

    from fmpy import read_model_description

    path = Path(path)
    if not path.is_file():
        raise InputError(f"no such FMU: {path}")
    if not zipfile.is_zipfile(path):
        raise InputError(f"{path} is not an FMU: not a zip archive")
    try:
        with zipfile.ZipFile(path) as z:
            bad = z.testzip()
            names = z.namelist()
    except (zipfile.BadZipFile, OSError, EOFError, ValueError, NotImplementedError) as exc:
        raise InputError(f"{path} is not a readable FMU: {exc}") from None
    if bad is not None:
        raise InputError(f"{path} is corrupt: the member {bad} fails its CRC check")
    if "modelDescription.xml" not in names:
        raise InputError(f"{path} is not an FMU: the archive has no modelDescription.xml")
    try:
        read_model_description(str(path))
    except Exception as exc:  # fmpy raises several kinds for a malformed description
        raise InputError(f"{path}: unreadable modelDescription.xml ({type(exc).__name__}: {exc})"[:300]) from None
    return path


def fixed_parameters(path) -> dict | None:
    """The parameters baked into a native FMU (None for the pythonfmu FMU)."""
    from fmpy import read_model_description

    md = read_model_description(str(path))
    if md.coSimulation.needsExecutionTool:
        return None
    return {v.name: (int(v.start) if v.type == "Integer" else float(v.start))
            for v in md.modelVariables if v.causality == "parameter"}


def _applies(fixed, start) -> bool:
    """A case applies to a native FMU only if it was built with the case's values."""
    return fixed is None or all(fixed.get(k) == v for k, v in start.items())


def unzipped(path) -> str:
    """The FMU at ``path`` extracted by fmpy into a temporary folder that is removed when the process exits
    (fmpy's ``extract`` leaves it behind: an extracted FMU is one or two MB, and the test suite's masters
    left about 570 of them a run)."""
    import atexit
    import shutil

    from fmpy import extract

    folder = extract(str(path))
    atexit.register(shutil.rmtree, folder, True)
    return folder


def open_slave(path, *, name: str = "inst", start_time: float = 0.0, start_values=None):
    """An initialised fmpy ``FMU2Slave`` of the FMU at ``path`` and its value
    references by name, for masters written by hand (tests, benchmarks)."""
    from fmpy import read_model_description
    from fmpy.fmi2 import FMU2Slave

    md = read_model_description(str(path))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    s = FMU2Slave(guid=md.guid, unzipDirectory=unzipped(path), modelIdentifier=md.coSimulation.modelIdentifier,
                  instanceName=name)
    s.instantiate()
    s.setupExperiment(startTime=start_time)
    s.enterInitializationMode()
    for k, v in (start_values or {}).items():
        (s.setInteger if isinstance(v, int) else s.setReal)([vr[k]], [v])
    s.exitInitializationMode()
    return s, vr


def simulate(path, start_values: dict, *, t_end: float, dt: float = H, inputs=None, outputs=None):
    """fmpy co-simulation with communication step dt; returns the result array."""
    from fmpy import simulate_fmu

    return simulate_fmu(str(path), start_values=start_values, stop_time=t_end, output_interval=dt,
                        step_size=dt, input=inputs, output=outputs, validate=False)


def _library_boundary(start: dict, causality: str):
    """The library's force-DOF boundary of the FMU started with ``start``, built as the FMU builds it
    (``fmu.parameters.build_boundaries``, its fits through the same cache): a fit computed afresh on
    another machine is equal only to rounding, so it is not what the FMU steps."""
    from .parameters import PARAMETERS, build_boundaries

    p = check_params({**{n: spec[1] for n, spec in PARAMETERS.items()}, **start})
    return build_boundaries(p, causality)["force"]


def _library_admittance(case, start):
    return port_response(_library_boundary(start, "admittance"), case.load(), t_end=case.t_end).w


def _validate_admittance(path, fixed, progress, problems, rows) -> None:
    """Figs. 5 and 6 through an admittance FMU, against the yardstick and the library."""
    if fixed is not None and not (_applies(fixed, FIG5_START) or _applies(fixed, FIG6_START)):
        problems.append("a native admittance FMU is validated when built with the Fig. 5 or Fig. 6 values "
                        "(--b 0 --k 5e8 --pulse-impulse 1 --pulse-duration 1e-6 [--model euler-bernoulli])")
    for name, sv, case in (("Fig. 5 (Timoshenko)", FIG5_START, FIG5), ("Fig. 6 (Euler-Bernoulli)", FIG6_START, FIG6)):
        t_end = case.t_end
        if not _applies(fixed, sv):
            continue
        progress(f"simulating {name} through the FMU with fmpy ({int(round(t_end / H))} steps)")
        res = simulate(path, {} if fixed is not None else sv, t_end=t_end, outputs=["w", "energy"])  # (native: built in)
        w = np.asarray(res["w"])
        ref = case.exact()
        lib = _library_admittance(case, sv)
        n = min(w.size, ref.w.size)
        err = relative_l2_error(w[:n], ref.w[:n])
        diff = float(np.max(np.abs(w[:n] - lib[:n])) / np.max(np.abs(lib[:n])))
        rows.append(dict(case=name, error=err, library_difference=diff, t=np.asarray(res["time"])[:n],
                         w=w[:n], w_exact=ref.w[:n], energy=float(res["energy"][-1])))
        if diff > AGREEMENT:
            problems.append(f"{name}: FMU differs from the library boundary by {diff:.3g} (> {AGREEMENT:g})")
        if err > 1e-3:
            problems.append(f"{name}: error against the yardstick {err:.3g} > 1e-3")


def _validate_impedance(path, fixed, progress, problems, rows) -> None:
    """The Fig. 5 system through an impedance FMU driven by the exact w(t)."""
    case = IMPEDANCE_FIG5
    start = case.fmu_parameters(pulse=False)
    if not _applies(fixed, start):
        problems.append(f"impedance: a native FMU is validated when built with --b {case.b:g} --k {case.spring:g}")
        return
    beam, t_end = case.beam(), case.t_end
    progress(f"simulating the Fig. 5 system (b = {case.b:g}, k = {case.spring:g}) through the impedance FMU, "
             "driven by the exact w(t) under a raised-cosine pulse (1 N s over 20 us)")
    smooth = raised_cosine_pulse(case.impulse, 2e-5, case.h)
    ref = exact_response(beam, smooth, spring=case.spring, t_end=t_end, dt=case.h)
    v = np.gradient(ref.w, ref.t)
    sig = np.zeros(ref.t.size, dtype=[("time", float), ("w", float), ("v", float), ("phi", float),
                                      ("phi_dot", float)])
    sig["time"], sig["w"], sig["v"] = ref.t, ref.w, v
    res = simulate(path, {} if fixed is not None else start, t_end=t_end, inputs=sig,
                   outputs=["F", "energy"])
    F = np.asarray(res["F"])
    bd = _library_boundary(start, "impedance")
    # fmpy applies the input sampled at the start of each step; the FMU takes it as the value at
    # the step end (see fmu.port): the port force lags the load by one step
    lib = np.array([0.0] + [bd.step(ref.w[i], v[i]) for i in range(0, ref.t.size - 1)])
    n = min(F.size, lib.size)
    diff = float(np.max(np.abs(F[:n] - lib[:n])) / np.max(np.abs(lib[:n])))
    F_exact = np.concatenate([[0.0], smooth(ref.t[:-1])])[:n]  # the applied load, one step later
    err = relative_l2_error(F[:n], F_exact)
    rows.append(dict(case="Fig. 5 system, impedance port (w from the yardstick)", error=err,
                     library_difference=diff, t=np.asarray(res["time"])[:n], F=F[:n], F_exact=F_exact,
                     energy=float(res["energy"][-1])))
    if diff > AGREEMENT:
        problems.append(f"impedance: FMU differs from the library boundary by {diff:.3g} (> {AGREEMENT:g})")
    if err > 1e-2:
        problems.append(f"impedance: port force {err:.3g} from the applied load (relative L2) > 1e-2")


def validate(path, *, progress=print) -> tuple[list, list]:
    """Validate an FMU: fmpy's structural check, then (for the infinite-beam port
    and end FMUs) the simulated cases against the exact yardstick and the library.
    Raises ``InputError`` for a file that is not a readable FMU (``check_fmu_file``);
    another tool's FMU gets the structural check only.

    Returns
    -------
    problems : list of str
        Empty if everything passed.
    rows : list of dict
        One per simulated case: name, error vs yardstick, difference vs library.
    """
    from fmpy.validation import validate_fmu

    progress = progress or (lambda *_: None)
    path = check_fmu_file(path)
    progress(f"fmpy structural validation of {path.name}")
    problems = [f"fmpy validation: {p}" for p in validate_fmu(str(path))]
    rows = []
    kind = _kind(path)
    if kind is None:
        progress(f"note: {path.name} is not an infinite-beam port or end FMU; the checks against the exact "
                 "yardstick are skipped")
        return problems, rows
    check = {"admittance": _validate_admittance, "impedance": _validate_impedance,
             "end-admittance": _validate_end, "end-impedance": _validate_end}[kind]
    try:
        check(path, fixed_parameters(path), progress, problems, rows)
    except Exception as exc:  # an FMU that cannot be simulated is a problem found, not a crash
        problems.append(f"simulating {path.name} failed: {type(exc).__name__}: {exc}"[:300])
    return problems, rows


def _validate_end(path, fixed, progress, problems, rows) -> None:
    """The end FMU with its default parameters (60E1 rail on its bed, right end): the admittance
    end under the built-in force and moment pulses against the end yardstick and the library; the
    impedance end driven by the exact end motion under Hann pulses, against the applied loads."""
    t_end, beam = 4.5e-3, uic60()
    p = check_params({n: spec[1] for n, spec in END_PARAMETERS.items()}, END_PARAMETERS)
    fit = cached_fit(beam, kind="end", **end_fit_options(p))
    if _kind(path) == "end-admittance":
        progress(f"simulating end force and moment pulses (1 N s, 0.1 N m s over 1 us) through the FMU "
                 f"({int(round(t_end / H))} steps)")
        res = simulate(path, {"pulse_impulse": 1.0, "pulse_moment_impulse": 0.1}, t_end=t_end,
                       outputs=["w", "phi", "energy"])
        ref = end_response(beam, force=rectangular_pulse(1.0, 1e-6), moment=rectangular_pulse(0.1, 1e-6, unit="N m"),
                           t_end=t_end, dt=H)
        n = int(round(t_end / H))
        F = rectangular_pulse(1.0, 1e-6)((np.arange(n) + 0.5) * H)
        w_lib, phi_lib = EndBoundary(fit, h=H).run(F, 0.1 * F)
        for key, lib in (("w", w_lib), ("phi", phi_lib)):
            x = np.asarray(res[key])[: n + 1]
            lib = np.concatenate([[0.0], lib])
            err = relative_l2_error(x, getattr(ref, key)[: x.size])
            diff = float(np.max(np.abs(x - lib[: x.size])) / np.max(np.abs(lib)))
            rows.append(dict(case=f"end pulses, {key}", error=err, library_difference=diff))
            if err > 1e-3:
                problems.append(f"end {key}: error against the end yardstick {err:.3g} > 1e-3")
            if diff > AGREEMENT:
                problems.append(f"end {key}: FMU differs from the library end by {diff:.3g} (> {AGREEMENT:g})")
        return
    progress("driving the impedance end with the exact end motion under Hann pulses (1 N s, 0.1 N m s over 20 us)")
    Fh, Mh = raised_cosine_pulse(1.0, 2e-5, H), raised_cosine_pulse(0.1, 2e-5, H, unit="N m")
    ref = end_response(beam, force=Fh, moment=Mh, t_end=t_end, dt=H)
    sig = np.zeros(ref.t.size, dtype=[("time", float), ("w", float), ("v", float), ("phi", float),
                                      ("phi_dot", float)])
    sig["time"], sig["w"], sig["phi"] = ref.t, ref.w, ref.phi
    sig["v"], sig["phi_dot"] = np.gradient(ref.w, ref.t), np.gradient(ref.phi, ref.t)
    res = simulate(path, {}, t_end=t_end, inputs=sig, outputs=["F", "M", "K11", "F_hist"])
    se = EndPortModel("impedance")
    se.initialize()
    for key, load in (("F", Fh), ("M", Mh)):
        x = np.asarray(res[key])
        applied = np.concatenate([[0.0], load(ref.t[:-1])])[: x.size]  # one step of lag (see fmu.port)
        err = relative_l2_error(x, applied)
        rows.append(dict(case=f"end impedance, {key}", error=err))
        if err > 1e-2:
            problems.append(f"end impedance: {key} {err:.3g} from the applied load (relative L2) > 1e-2")
    if abs(float(res["K11"][-1]) - se.outputs["K11"]) > 1e-12 * abs(se.outputs["K11"]):
        problems.append("end impedance: the super-element output K11 differs from the library's K_eff")
