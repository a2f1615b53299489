"""Studies of many cases on Dask (docs/sweep.md): ``infinite-beam sweep``.

A study is a TOML file: what to compute (``[study] kind``: "moving-load",
the moving-load check of ``moving_load``, or "vehicle-track", a case of
``vehicle_track.case``), its settings and the cases, either a full grid
(``[grid]``: parameter -> list of values) or a random sample (``[sample]``:
``n``, ``seed`` and parameter -> [low, high]). Moving load: the beam
(``[beam]``: overrides of the 60E1 rail) and the run settings (``[run]``);
parameters speed, b, c, load. Vehicle-track: ``[study] config`` (a
``vehicle-track`` TOML file, relative to the study; default: the built-in
defaults) and ``[base.TABLE]`` overrides of it; parameters "TABLE.KEY" (e.g.
"vehicle.speed", "support.k_p", "irregularity.seed"); each row holds the
case's ``vehicle_track.case.METRICS`` (peak and RMS contact force, P1, P2). Every case runs in a Dask
worker (``dask.distributed``: a LocalCluster by default, or an existing scheduler); the local
cluster's workers are threads of this process where the cases' work releases the GIL (a
vehicle-track study on the compiled step loop) and processes otherwise (``local_workers``).
The end fit of each distinct beam is a task of its own, made once and passed to the cases that
need it. The results are one row per case, in case order, written as CSV with a summary plot; they
do not depend on the number or kind of workers or the order in which cases finish.
"""
from __future__ import annotations

import contextlib
import csv
import itertools
import time
import tomllib
from pathlib import Path

import numpy as np

from .beam import uic60
from .blas_threads import one_blas_thread
from .checks import check_choice, check_real
from .exceptions import InfiniteBeamError, ParameterError
from .track.moving_load import moving_load_response, steady_deflection
from .rational.cache import cached_fit
from .track.section import TrackSection
from .vehicle_track import case as vtc

__all__ = ["load_study", "check_cases", "study_cases", "fit_key", "end_fit", "run_case", "local_workers", "run_sweep",
           "write_results", "COLUMNS"]

KINDS = ("moving-load", "vehicle-track")
#: the parameters a case may vary, with their units
CASE_PARAMETERS = {"speed": "m/s", "b": "N/m^2", "c": "N s/m^2", "load": "N"}
#: the result columns of a moving-load case (after its parameters)
COLUMNS = ("w_steady", "w_fe", "error", "w_max")
_RUN_DEFAULTS = dict(model="timoshenko", load=1e5, element_size=0.05, dt=5e-5, ramp=0.12, settle=0.06,
                     margin=8.0)
_FITS: dict = {}  # per process (its worker threads share it): (beam, model, h) -> the right end fit


def load_study(path) -> dict:
    """The study of a TOML file, checked; raises ParameterError naming what is wrong."""
    try:
        study = tomllib.loads(Path(path).read_text())
    except (OSError, tomllib.TOMLDecodeError) as exc:
        raise ParameterError(f"cannot read the study {path}: {exc}") from None
    kind = check_choice("study kind", study.get("study", {}).get("kind"), KINDS)
    if ("grid" in study) == ("sample" in study):
        raise ParameterError("a study has either a [grid] or a [sample] table (not both, not neither)")
    names = {**study.get("grid", {}), **{k: v for k, v in study.get("sample", {}).items() if k not in ("n", "seed")}}
    if kind == "vehicle-track":
        config = study["study"].get("config")
        base = vtc.Case.load(Path(path).parent / config) if config else vtc.Case({})
        study["_base"] = base.with_({f"{t}.{k}": v for t, kv in study.get("base", {}).items() for k, v in kv.items()})
        for name in names:
            study["_base"].with_({name: names[name][0]})  # refuses unknown TABLE.KEY by name
            if "." not in name:
                raise ParameterError(f"a vehicle-track parameter is TABLE.KEY (e.g. vehicle.speed); "
                                     f"received {name!r}")
        return study
    for name in names:
        if name not in CASE_PARAMETERS:
            raise ParameterError(f"unknown case parameter {name!r}; one of {tuple(CASE_PARAMETERS)}")
    return study


def _check_values(study: dict) -> None:
    """The [grid] lists and the [sample] n, seed and ranges are of the right form."""
    text_ok = ("kind", "model")
    for name, values in study.get("grid", {}).items():
        if not isinstance(values, list) or not values:
            raise ParameterError(f"[grid] {name} must be a non-empty list of values; received {values!r}")
        for v in values:
            number = isinstance(v, (int, float)) and not isinstance(v, bool)
            if not (number or (isinstance(v, str) and name.rsplit(".", 1)[-1] in text_ok)):
                raise ParameterError(f"[grid] {name}: every value must be a number; received {v!r}")
    if "sample" in study:
        sample = study["sample"]
        n, seed = sample.get("n"), sample.get("seed", 0)
        for key, val in (("n", n), ("seed", seed)):
            if isinstance(val, bool) or not isinstance(val, int) or val < (1 if key == "n" else 0):
                raise ParameterError(f"[sample] {key} [-] must be an integer >= {1 if key == 'n' else 0}; "
                                     f"received {val!r}")
        for name, rng in sample.items():
            if name in ("n", "seed"):
                continue
            ok = isinstance(rng, list) and len(rng) == 2 and all(
                isinstance(x, (int, float)) and not isinstance(x, bool) and np.isfinite(x) for x in rng)
            if not ok or rng[0] > rng[1]:
                raise ParameterError(f"[sample] {name} must be [low, high] with finite low <= high; received {rng!r}")


def check_cases(study: dict) -> int:
    """Check every case of a loaded study without running it (values, units, sizes);
    returns the number of cases."""
    _check_values(study)
    cases = study_cases(study)
    for case in cases:
        if _kind(study) == "vehicle-track":
            study["_base"].with_(case).geometry()
            continue
        run = {**_RUN_DEFAULTS, **study.get("run", {})}
        for name, value in case.items():
            check_real(name, value, CASE_PARAMETERS[name], low=None if name == "load" else 0.0)
        for key in ("element_size", "dt", "load"):
            check_real(f"[run] {key}", run[key], {"load": "N"}.get(key, "m" if key == "element_size" else "s"),
                       low=None if key == "load" else 0.0, low_open=key != "load")
        for key in ("ramp", "settle", "margin"):
            check_real(f"[run] {key}", run[key], "m" if key == "margin" else "s", low=0.0)
        fit_key(study, case)  # the beam's own checks
    return len(cases)


def study_cases(study: dict) -> list:
    """The cases (dicts of the varied parameters), in a fixed order."""
    if "grid" in study:
        names = sorted(study["grid"])
        values = [list(study["grid"][n]) for n in names]
        return [dict(zip(names, combo)) for combo in itertools.product(*values)]
    sample = dict(study["sample"])
    n = int(sample.pop("n"))
    rng = np.random.default_rng(int(sample.pop("seed", 0)))
    names = sorted(sample)
    draws = {name: rng.uniform(*sample[name], size=n) for name in names}
    return [{name: float(draws[name][i]) for name in names} for i in range(n)]


def _kind(study):
    return study["study"]["kind"]


def fit_key(study: dict, case: dict) -> tuple:
    """(beam, model, h) of a case: what its end fit depends on."""
    if _kind(study) == "vehicle-track":
        return study["_base"].with_(case).end_fit_key()
    run = {**_RUN_DEFAULTS, **study.get("run", {})}
    beam_args = {**study.get("beam", {}), **{k: v for k, v in case.items() if k in ("b", "c")}}
    beam = uic60(b=beam_args.pop("b", 4.375e6), c=beam_args.pop("c", 0.0))
    if beam_args:
        beam = beam.with_(**beam_args)
    return beam, run["model"], run["dt"]


def end_fit(key: tuple):
    """The right end fit of ``fit_key`` (kept per process)."""
    if key not in _FITS:
        beam, model, h = key
        _FITS[key] = cached_fit(beam, kind="end", model=model, side="right", h=h)  # the disk cache too
    return _FITS[key]


def run_case(study: dict, case: dict, fit=None) -> dict:
    """One moving-load case: the load on a section with absorbing ends against
    the steady state (the row: the case's parameters and ``COLUMNS``), or one
    vehicle-track case (the row: its parameters and ``vehicle_track.case.METRICS``); ``fit``
    the end fit of its ``fit_key`` (default: made or found in this process)."""
    if _kind(study) == "vehicle-track":
        vt = study["_base"].with_(case)
        if vt["section"]["end_track"] == "periodic" and vt["support"]["kind"] == "discrete":
            fit = None  # the section fits (or finds in the cache) its periodic ends
        else:
            fit = fit if fit is not None else end_fit(fit_key(study, case))
        built, res = vt.run(end_fit=fit)
        metrics = vt.metrics(built, res)
        return {**case, **{k: metrics[k] for k in vtc.METRICS}}
    run = {**_RUN_DEFAULTS, **study.get("run", {})}
    key = fit_key(study, case)
    beam = key[0]
    v = check_real("speed", case.get("speed", run.get("speed", 0.0)), "m/s", low=0.0)
    P = case.get("load", run["load"])
    T = run["ramp"] + run["settle"]
    h, model = run["dt"], run["model"]
    sec = TrackSection(beam, length=v * T + 2 * run["margin"], element_size=run["element_size"], h=h,
                       model=model, end_fit=fit if fit is not None else end_fit(key))
    t, _, w = moving_load_response(sec, load=P, speed=v, x0=run["margin"], ramp=run["ramp"], t_end=T)
    ws = steady_deflection(beam, load=P, speed=v, model=model)
    after = t >= run["ramp"] + run["settle"] / 2
    return {**case, "w_steady": ws, "w_fe": float(np.mean(w[after])),
            "error": float(np.max(np.abs(w[after] - ws)) / abs(ws)), "w_max": float(np.max(np.abs(w)))}


def local_workers(study: dict) -> tuple:
    """(processes, why) for the local cluster of ``study``: worker threads of this process (processes
    False) when every case runs the compiled vehicle-track step loop, which releases the GIL, so that
    no worker process is started and none imports the libraries or loads the loop again; worker
    processes (True) otherwise, since the NumPy path holds the GIL for much of a step (measured,
    docs/sweep.md: the moving-load example study with two threads took 2.1 times as long as with two
    processes; the vehicle-track example 0.6-0.8 times)."""
    if _kind(study) == "vehicle-track":
        from .vehicle_track import compiled

        loop, why = compiled.backend()
        if loop is None:
            return True, f"no compiled step loop here ({why}): the cases take the NumPy path"
        if all(study["_base"].with_(case)["run"]["engine"] != "numpy" for case in study_cases(study)):
            return False, "the compiled step loop releases the GIL"
        return True, "run.engine = numpy: the NumPy path holds the GIL"
    return True, "the NumPy path holds the GIL"


def run_sweep(study: dict, *, scheduler: str | None = None, workers: int | None = None,
              processes: bool | None = None, progress=print) -> list:
    """Every case of ``study`` on dask.distributed (a LocalCluster of ``workers``, default 1, unless
    ``scheduler`` is the address of one; the workers threads of this process or processes of one
    thread each as ``processes`` says, default ``local_workers``); returns the rows in case order,
    the same with any number and kind of workers (worker threads run with one BLAS thread, as Dask's
    worker processes do)."""
    try:
        import dask
        from distributed import Client, LocalCluster, as_completed
    except ImportError:  # pragma: no cover - depends on the environment
        raise ParameterError("sweeps need dask.distributed: pip install 'infinite-beam[dask]'") from None
    progress = progress or (lambda *_: None)
    cases = study_cases(study)
    with contextlib.ExitStack() as stack:
        if scheduler is None:
            n = workers or 1
            if processes is None:
                processes = local_workers(study)[0]
            if not processes:  # (one BLAS thread, as in Dask's worker processes: the same table bit for bit)
                stack.enter_context(one_blas_thread())
            # the scheduler's HTTP server on a free port: with the default (8787, also with the dashboard off)
            # a second study on the same machine warned "Port 8787 is already in use"
            layout = dict(n_workers=n, threads_per_worker=1) if processes else dict(n_workers=1, threads_per_worker=n)
            # no statistical profiler in the local workers: it samples the stacks of the threads every 10 ms
            # for a dashboard page nobody is shown (the port above is a random one), and takes the GIL from
            # the cases' Python to do it (docs/sweep.md)
            stack.enter_context(dask.config.set({"distributed.worker.profile.enabled": False}))
            cluster = stack.enter_context(LocalCluster(**layout, processes=processes, dashboard_address=":0"))
            client = stack.enter_context(Client(cluster))
        else:
            client = stack.enter_context(Client(scheduler))
        t0 = time.perf_counter()
        keys = [fit_key(study, case) for case in cases]
        fits = {k: client.submit(end_fit, k, pure=False) for k in dict.fromkeys(keys)}  # each beam once
        futures = {client.submit(run_case, study, case, fits[k], pure=False): i
                   for i, (case, k) in enumerate(zip(cases, keys))}
        rows = [None] * len(cases)
        for done, fut in enumerate(as_completed(futures), start=1):
            i = futures[fut]
            try:
                rows[i] = fut.result()
            except InfiniteBeamError as exc:  # (which case, of a study of hundreds)
                shown = ", ".join(f"{k} = {v!r}" for k, v in cases[i].items())
                raise type(exc)(f"case {i + 1} of {len(cases)} ({shown}): {exc}") from exc
            progress(f"  {done}/{len(cases)} cases done ({time.perf_counter() - t0:.1f} s)")
    return rows


def write_results(rows: list, out_dir, *, plot: bool = True) -> Path:
    """results.csv (and summary.png: error and deflection against speed) in out_dir."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    names = list(rows[0]) if rows else []
    with open(out / "results.csv", "w", newline="") as fh:
        writer = csv.writer(fh)
        writer.writerow(names)
        for row in rows:
            writer.writerow([repr(float(row[n])) for n in names])
    if plot and rows and (any(k.endswith("P1") for k in names) or "speed" in names):
        from .plotting import finish

        build = vehicle_track_figure if any(k.endswith("P1") for k in names) else moving_load_figure
        finish(*build(rows, names), out / "summary.png")
    return out / "results.csv"


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def moving_load_figure(rows, names):
    """Steady deflection and the section's error against speed, one line per other parameter set."""
    plt = _plt()
    fig, axs = plt.subplots(1, 2, figsize=(11, 4.2))
    groups = sorted({tuple((k, r[k]) for k in names if k in CASE_PARAMETERS and k != "speed") for r in rows})
    for g in groups:
        sel = sorted((r for r in rows if all(r[k] == v for k, v in g)), key=lambda r: r["speed"])
        label = ", ".join(f"{k} = {v:g} {CASE_PARAMETERS[k]}" for k, v in g) or "all"
        axs[0].plot([r["speed"] for r in sel], [r["w_steady"] * 1e3 for r in sel], "o-", label=label)
        axs[1].semilogy([r["speed"] for r in sel], [r["error"] for r in sel], "o-", label=label)
    axs[0].set_ylabel("steady deflection under the load [mm]")
    axs[1].set_ylabel("FE section vs steady state, max |w - w_steady| / w_steady [-]")
    for ax in axs:
        ax.set_xlabel("speed v [m/s]")
    fig.suptitle("Moving-load study")
    return fig, list(axs)


def vehicle_track_figure(rows, names):
    """P1, P2 (and Jenkins' P2) or the peak force against the first varied parameter (speed if varied)."""
    plt = _plt()
    params = [n for n in names if "." in n]
    xname = "vehicle.speed" if "vehicle.speed" in params else params[0]
    rest = [n for n in params if n != xname]
    joint = any(np.isfinite(r["P1"]) for r in rows)
    panels = (("P1", "P2") if joint else ("F_max", "F_rms"))
    fig, axs = plt.subplots(1, 2, figsize=(11, 4.2))
    groups = sorted({tuple((k, r[k]) for k in rest) for r in rows})
    for g in groups:
        sel = sorted((r for r in rows if all(r[k] == v for k, v in g)), key=lambda r: r[xname])
        label = ", ".join(f"{k} = {v:g} {vtc.UNITS.get(k, '')}".rstrip() for k, v in g) or "all"
        for ax, key in zip(axs, panels):
            line, = ax.plot([r[xname] for r in sel], [r[key] / 1e3 for r in sel], "o-", label=label)
            if key == "P2":
                ax.plot([r[xname] for r in sel], [r["P2_jenkins"] / 1e3 for r in sel], "--", color=line.get_color(),
                        label=f"Jenkins, {label}")
    for ax, key in zip(axs, panels):
        ax.set_xlabel(f"{xname} [{vtc.UNITS.get(xname, '-')}]")
        ax.set_ylabel(f"{'peak force F_max' if key == 'F_max' else 'RMS of F - P0' if key == 'F_rms' else key} "
                      "of the leading wheel [kN]")
    fig.suptitle("Vehicle-track study (leading wheel)")
    return fig, list(axs)
