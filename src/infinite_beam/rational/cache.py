"""A cache of default fits, so that an FMU initialises in well under a second.

Used by the FMUs (``fmu.parameters``). ``fit_stiffness`` with
``order="auto"`` takes 0.3-3 s (the moment DOF needs M ~ 25-32). The result
depends only on the beam, the fit options and the fitting code, so it is
stored as JSON under a key that hashes all three:

* a read-only bundle inside the FMU (``resources/fit_cache``), written by
  ``fmu.build`` for ``BUNDLED_PARAMETER_SETS`` (the defaults, the Fig. 5
  start values b = 0, k = 5e8, and model = 2);
* a per-user cache, ``$INFINITE_BEAM_CACHE`` or
  ``$XDG_CACHE_HOME/infinite-beam/fits`` (default ``~/.cache/...``), filled on
  first use of any other parameter set.

A cached fit is bit-identical to a fresh one (floats are stored by their
shortest round-trip repr), and the warnings the fit raised are raised again
when it is loaded. Any change of the fitting code changes the key, so a stale
entry is never used. A cache that cannot be written is skipped.
"""
from __future__ import annotations

import dataclasses
import hashlib
import json
import os
import tempfile
import warnings
from pathlib import Path

import numpy as np

from ..beam import Beam
from .matrix_fit import EndFit, fit_end_stiffness
from .model import PoleResidue, RationalFit
from .search import fit_stiffness

__all__ = ["cached_fit", "export_fit", "user_cache_dir", "bundled_cache_dir", "fit_key"]

_MEMO: dict = {}


def _sources() -> list:
    """Every source a fit depends on: the beam, the point and end stiffnesses,
    the checks, the fit defaults (an option left at its default is not in the
    key's options), the splitting and the whole ``rational`` package (a new
    module there counts; tests/test_fit_cache.py checks the list against the
    imports)."""
    here = Path(__file__).resolve().parent
    top = here.parent
    return [top / f for f in ("beam.py", "stiffness.py", "end_stiffness.py", "checks.py", "fit_options.py",
                              "realization.py")] + \
        sorted(here.glob("*.py"))


def _code_hash() -> str:
    h = hashlib.sha256()
    for path in _sources():
        h.update(path.name.encode() + b"\0" + path.read_bytes())
    return h.hexdigest()


_CODE = _code_hash()


def user_cache_dir() -> Path:
    """``$INFINITE_BEAM_CACHE``, else ``$XDG_CACHE_HOME/infinite-beam/fits``
    (``~/.cache/infinite-beam/fits``)."""
    env = os.environ.get("INFINITE_BEAM_CACHE")
    if env:
        return Path(env)
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "infinite-beam" / "fits"


def bundled_cache_dir() -> Path:
    """``resources/fit_cache`` next to the bundled package inside an FMU (it
    does not exist in a source tree)."""
    return Path(__file__).resolve().parents[2] / "fit_cache"  # resources/infinite_beam/rational/cache.py


def _plain(v):
    if isinstance(v, (np.floating, np.integer, np.bool_)):
        return v.item()
    return v


def fit_key(beam: Beam, kwargs: dict) -> str:
    """Hash of the beam, the fit options and the fitting code."""
    spec = {"code": _CODE, "beam": {k: float(v) for k, v in dataclasses.asdict(beam).items()},
            "kwargs": {k: _plain(v) for k, v in sorted(kwargs.items())}}
    return hashlib.sha256(json.dumps(spec, sort_keys=True).encode()).hexdigest()[:32]


def _to_json(fit: RationalFit, messages) -> dict:
    cplx = (lambda a: [[float(z.real), float(z.imag)] for z in np.asarray(a, dtype=complex)])
    return {
        "P": [float(x) for x in fit.P], "Q": [float(x) for x in fit.Q],
        "c_inf": float(fit.c_inf), "alpha": float(fit.alpha), "shift": float(fit.shift),
        "model": fit.model, "dof": fit.dof,
        "omega": [float(x) for x in fit.omega], "fit_error": float(fit.fit_error),
        "condition_number": float(fit.condition_number), "method": fit.method,
        "pole_residue": None if fit.pole_residue is None else [cplx(fit.pole_residue[0]),
                                                               cplx(fit.pole_residue[1])],
        "report": {k: _plain(v) for k, v in fit.report.items()},
        "warnings": list(messages),
    }


def _from_json(d: dict) -> tuple[RationalFit, list]:
    cplx = (lambda a: np.array([complex(re, im) for re, im in a], dtype=complex))
    pr = None if d["pole_residue"] is None else (cplx(d["pole_residue"][0]), cplx(d["pole_residue"][1]))
    fit = RationalFit(P=np.array(d["P"], dtype=float), Q=np.array(d["Q"], dtype=float), c_inf=d["c_inf"],
                      alpha=d["alpha"], model=d["model"], dof=d["dof"], omega=np.array(d["omega"], dtype=float),
                      fit_error=d["fit_error"], condition_number=d["condition_number"], method=d["method"],
                      pole_residue=pr, report=dict(d["report"]), shift=d.get("shift", 0.0))
    return fit, list(d.get("warnings", []))


def _end_to_json(fit: EndFit, messages) -> dict:
    cplx = (lambda a: [[float(z.real), float(z.imag)] for z in np.asarray(a, dtype=complex).ravel()])
    mat = (lambda a: [float(x) for x in np.asarray(a, dtype=float).ravel()])
    return {"model": fit.model, "side": fit.side, "D": mat(fit.D), "E": mat(fit.E), "c": mat(fit.c),
            "alpha": mat(fit.alpha), "shift": float(fit.shift), "poles": cplx(fit.rational.poles),
            "residues": cplx(fit.rational.residues), "omega": mat(fit.omega),
            "springs": [float(x) for x in fit.springs], "h": fit.h,
            "report": {k: _plain(v) for k, v in fit.report.items()}, "warnings": list(messages)}


def _end_from_json(d: dict, beam: Beam) -> tuple[EndFit, list]:
    cplx = (lambda a: np.array([complex(re, im) for re, im in a], dtype=complex))
    mat = (lambda a: np.array(a, dtype=float).reshape(2, 2))
    poles = cplx(d["poles"])
    rational = PoleResidue.of(poles, cplx(d["residues"]).reshape(poles.size, 2, 2))
    fit = EndFit(beam=beam, model=d["model"], side=d["side"], D=mat(d["D"]), E=mat(d["E"]), c=mat(d["c"]),
                 alpha=mat(d["alpha"]), shift=d["shift"], rational=rational,
                 omega=np.array(d["omega"], dtype=float), springs=tuple(d["springs"]), h=d["h"],
                 report=dict(d["report"]))
    return fit, list(d.get("warnings", []))


#: kind -> (fit function, to JSON, from JSON): the point fits and the 2 x 2 end fits
_KINDS = {"point": (fit_stiffness, _to_json, lambda d, beam: _from_json(d)),
          "end": (fit_end_stiffness, _end_to_json, _end_from_json)}


def _key(beam, kind, kwargs):
    return fit_key(beam, kwargs if kind == "point" else {**kwargs, "kind": kind})


def _store(directory: Path, key: str, record: dict) -> None:
    try:
        directory.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=directory, suffix=".tmp")
        with os.fdopen(fd, "w") as fh:
            json.dump(record, fh)
        os.replace(tmp, directory / f"{key}.json")
    except OSError:
        pass  # a read-only or full cache only costs time


def cached_fit(beam: Beam, *, kind: str = "point", dirs=None, write_dir=None, **kwargs):
    """``fit_stiffness(beam, **kwargs)`` (``kind="end"``: ``fit_end_stiffness``),
    from the cache if it is there.

    Parameters
    ----------
    beam : Beam
    dirs : sequence of paths, optional
        Where to look, in order (default: the FMU bundle, then the user cache).
    write_dir : path, optional
        Where a freshly computed fit is stored (default: the user cache).
    **kwargs
        Options of ``fit_stiffness``.

    Returns
    -------
    RationalFit or EndFit
        Identical to a fresh fit; its warnings are raised again when it comes
        from the cache.
    """
    fit_fn, to_json, from_json = _KINDS[kind]
    key = _key(beam, kind, kwargs)
    record = _MEMO.get(key)
    if record is None:
        for d in (dirs if dirs is not None else (bundled_cache_dir(), user_cache_dir())):
            path = Path(d) / f"{key}.json"
            if path.is_file():
                try:
                    record = json.loads(path.read_text())
                    break
                except (OSError, ValueError):
                    continue
    if record is not None:
        fit, messages = from_json(record, beam)
        for m in messages:
            warnings.warn(m, RuntimeWarning, stacklevel=2)
        _MEMO[key] = record
        return fit
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", RuntimeWarning)
        fit = fit_fn(beam, **kwargs)
    messages = [str(w.message) for w in caught if issubclass(w.category, RuntimeWarning)]
    for w in caught:  # raise them for this caller as well
        warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
    record = to_json(fit, messages)
    _MEMO[key] = record
    _store(Path(write_dir) if write_dir is not None else user_cache_dir(), key, record)
    return fit


def export_fit(beam: Beam, directory, *, kind: str = "point", **kwargs) -> Path:
    """Compute (or find) the fit and write it into ``directory`` (e.g. an FMU
    bundle); returns the file."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # they are stored with the fit
        cached_fit(beam, kind=kind, **kwargs)
    key = _key(beam, kind, kwargs)
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    path = directory / f"{key}.json"
    path.write_text(json.dumps(_MEMO[key]))
    return path
