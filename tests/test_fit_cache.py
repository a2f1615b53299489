"""The fit cache: a cached fit is the fresh fit, bit for bit, warnings included."""

import json
import warnings

import numpy as np
import pytest

from infinite_beam.rational import cache as fit_cache
from infinite_beam.rational.cache import cached_fit, export_fit, fit_key
from infinite_beam.rational import fit_stiffness
from infinite_beam.fmu.build import BUNDLED_PARAMETER_SETS, _bundle_fits
from infinite_beam.fmu.parameters import beam_from, fit_options
from infinite_beam.fmu.port import PortModel


@pytest.fixture(autouse=True)
def cold_cache(tmp_path, monkeypatch):
    monkeypatch.setenv("INFINITE_BEAM_CACHE", str(tmp_path / "user"))
    monkeypatch.setattr(fit_cache, "_MEMO", {})


def _same(a, b):
    assert a.order == b.order and a.method == b.method and a.model == b.model and a.dof == b.dof
    for x, y in ((a.P, b.P), (a.Q, b.Q), (a.omega, b.omega), *zip(a.pole_residue, b.pole_residue)):
        assert np.array_equal(x, y)
    assert a.c_inf == b.c_inf and a.fit_error == b.fit_error and a.report == b.report
    w = np.logspace(0, 6, 50)
    assert np.array_equal(a.stiffness(w), b.stiffness(w))


def test_cached_fit_is_the_fresh_fit(beam_b, tmp_path):
    kw = dict(order=10, spring=5e8)
    first = cached_fit(beam_b, **kw)
    _same(first, fit_stiffness(beam_b, **kw))
    files = list((tmp_path / "user").glob("*.json"))
    assert [f.stem for f in files] == [fit_key(beam_b, kw)]
    fit_cache._MEMO.clear()  # force the read from disk
    _same(cached_fit(beam_b, **kw), first)


def test_key_depends_on_beam_and_options(beam_b, beam0):
    kw = dict(order=10, spring=5e8)
    keys = {fit_key(beam_b, kw), fit_key(beam0, kw), fit_key(beam_b, dict(kw, spring=0.0)),
            fit_key(beam_b, dict(kw, order=11)), fit_key(beam_b, dict(kw, dof="moment"))}
    assert len(keys) == 5


def test_warnings_come_back_from_the_cache(beam_b):
    kw = dict(order="auto", tol=1e-9, max_order=6)  # cannot be met: RuntimeWarning
    with pytest.warns(RuntimeWarning, match="does not meet tol"):
        cached_fit(beam_b, **kw)
    fit_cache._MEMO.clear()
    with pytest.warns(RuntimeWarning, match="does not meet tol"):
        cached_fit(beam_b, **kw)


def test_unwritable_cache_is_skipped(beam_b, tmp_path, monkeypatch):
    blocker = tmp_path / "file"
    blocker.write_text("not a directory")
    monkeypatch.setenv("INFINITE_BEAM_CACHE", str(blocker / "sub"))
    fit = cached_fit(beam_b, order=6)
    _same(fit, fit_stiffness(beam_b, order=6))


def test_corrupt_entry_is_recomputed(beam_b, tmp_path):
    kw = dict(order=6)
    d = tmp_path / "user"
    d.mkdir(parents=True)
    (d / f"{fit_key(beam_b, kw)}.json").write_text("{ truncated")
    _same(cached_fit(beam_b, **kw), fit_stiffness(beam_b, **kw))
    json.loads((d / f"{fit_key(beam_b, kw)}.json").read_text())  # rewritten, valid


def test_fmu_bundle_holds_the_default_fits(tmp_path):
    # what build_fmu ships: both DOFs of every BUNDLED_PARAMETER_SETS entry,
    # under the keys PortModel.initialize asks for
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        _bundle_fits(tmp_path / "bundle")
    names = {f.stem for f in (tmp_path / "bundle").glob("*.json")}
    for changes in BUNDLED_PARAMETER_SETS:
        port = PortModel("admittance")
        for k, v in changes.items():
            port.set_parameter(k, v)
        p = port.validated()
        for dof in ("force", "moment"):
            assert fit_key(beam_from(p), fit_options(p, dof)) in names
    assert len(names) == 2 * len(BUNDLED_PARAMETER_SETS)


def test_export_fit_writes_the_record(beam_b, tmp_path):
    path = export_fit(beam_b, tmp_path / "b", order=6)
    fit_cache._MEMO.clear()
    _same(cached_fit(beam_b, dirs=[tmp_path / "b"], order=6), fit_stiffness(beam_b, order=6))
    assert path.is_file()


def test_the_key_hashes_every_module_a_fit_depends_on():
    # a fit depends on the modules the rational package imports (transitively, within the project);
    # each must be in the key's code hash, or a change there (e.g. a default in fit_options) would
    # serve a stale cached fit. Found from the import statements, not listed.
    import ast
    from pathlib import Path

    from infinite_beam.rational import cache

    src = Path(cache.__file__).resolve().parents[1]
    hashed = {p.resolve() for p in cache._sources()}
    todo, seen = list((src / "rational").glob("*.py")), set()
    while todo:
        path = todo.pop()
        if path in seen:
            continue
        seen.add(path)
        pkg = path.parent
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and node.level:
                base = pkg
                for _ in range(node.level - 1):
                    base = base.parent
                target = base.joinpath(*(node.module or "").split("."))
                for cand in (target.with_suffix(".py"), target / "__init__.py"):
                    if cand.is_file():
                        todo.append(cand.resolve())
    needed = {p for p in seen if p.name not in ("exceptions.py", "_lazy.py", "__init__.py")}
    # (the error classes and the package's lazy names do not change a fit)
    assert needed <= hashed, sorted(str(p.relative_to(src)) for p in needed - hashed)


def test_the_default_cases_end_fits_ship_with_the_package(tmp_path, monkeypatch):
    # a run of a default vehicle-track case never fits: its end fit is shipped (package data), and it
    # is the current code's (the key hashes the fitting code). If this fails after a change of the
    # fitting code: python tests/ship_fits.py
    from infinite_beam.rational import cache
    from infinite_beam.vehicle_track.case import SHIPPED_END_FITS, Case, shipped_end_fits

    missing = [o for b, o in shipped_end_fits() if not cache.end_fit_file(b, cache.shipped_cache_dir(), **o).is_file()]
    assert not missing, f"stale or missing shipped end fits {missing}: run python tests/ship_fits.py"
    monkeypatch.setenv("INFINITE_BEAM_CACHE", str(tmp_path / "empty"))
    monkeypatch.setattr(cache, "_MEMO", {})

    def no_fit(*args, **kwargs):
        raise AssertionError("the end was fitted")

    for kind in ("end", "periodic-end"):
        monkeypatch.setitem(cache._KINDS, kind, (no_fit, *cache._KINDS[kind][1:]))
    for changes in SHIPPED_END_FITS:
        assert Case(changes).build().section.end_fit.order > 0
