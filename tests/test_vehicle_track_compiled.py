"""The compiled vehicle-track step loop (vehicle_track/compiled.py), both its backends (the project's C,
c_loop.py and native/steps.c, and Numba, numba_loop.py) against the NumPy path
(vehicle_track/solver.py), which is the reference: the same step, so equal to rounding.
The bound 1e-10 (relative to the largest value) is issue 21's; measured 1.3e-11 on the
example (F), 2.4e-11 (vehicle DOFs). The NumPy path itself is checked against closed forms
in test_vehicle_track.py."""
import tempfile
from pathlib import Path

import numpy as np
import pytest

from infinite_beam import ParameterError, uic60
from infinite_beam.rational.cache import cached_fit
from infinite_beam.track.section import TrackSection
from infinite_beam.track.supports import DiscreteSupports
from infinite_beam.vehicle_track import c_loop, compiled
from infinite_beam.vehicle_track.case import Case
from infinite_beam.vehicle_track.irregularities import wheel_flat
from infinite_beam.vehicle_track.solver import simulate
from infinite_beam.vehicle_track.vehicles import Bogie, Wheel

#: the backends that run here (the test extra has Numba; the C loop needs a C compiler, which the tests of the
#: native FMUs need too)
LOOPS = [b for b in compiled.BACKENDS if compiled.backend(b)[0] is not None]
pytestmark = pytest.mark.skipif(not LOOPS, reason="neither a C compiler nor Numba")
numba_only = pytest.mark.skipif("numba" not in LOOPS, reason="Numba is not installed (the test extra has it)")

H = 5e-5


def _rel(a, b):
    assert a.shape == b.shape
    return float(np.max(np.abs(a - b), initial=0.0) / max(np.max(np.abs(b), initial=0.0), 1e-300))


def _both(make_section, vehicle, **kw):
    out = {}
    for engine in (*LOOPS, "numpy"):
        sec = make_section()
        res = simulate(sec, vehicle, engine=engine, **kw)
        out[engine] = (res, {**sec.step_state(), "next": sec.trial(np.zeros(sec.n_dof))})
    return out


def _assert_equal(out, bound=1e-10):
    for loop in LOOPS:
        _assert_loop_equal(out[loop], out["numpy"], loop, bound)


def _assert_loop_equal(compiled_run, numpy_run, loop, bound):
    (a, sa), (b, sb) = compiled_run, numpy_run
    assert a.engine == loop and b.engine == "numpy"
    for name in ("F", "w", "q", "snapshots"):
        assert _rel(getattr(a, name), getattr(b, name)) <= bound, name
    for name in ("u", "v"):  # the section is left in the same state
        assert _rel(sa[name], sb[name]) <= bound, name
    # the accelerations are second differences of u (4/h^2 times the step's change), which
    # amplify the rounding of u: bounded by 4/h^2 times the bound on u (the scale the rounding of u
    # gives them, not their own size: on a continuous bed the load kernel took the mesh's noise out
    # of them, max |a| 1149 -> 5.1 m/s^2, while their difference stayed 1.3e-7 -> 1.4e-7 m/s^2,
    # 6e-14 of that scale; measured with a bogie at 30 m/s, free ends)
    scale = 4.0 / H**2 * np.max(np.abs(sb["u"]))
    assert np.max(np.abs(sa["a"] - sb["a"])) <= bound * scale
    # and the next step from there (the ends' state included) is the same
    assert _rel(sa["next"], sb["next"]) <= bound


def test_the_example_equals_the_numpy_path(example_config):
    # the bogie over the dipped joint on sleepers (examples/vehicle_track.toml): P1, P2 and the histories
    rows = {}
    for engine in (*LOOPS, "numpy"):
        cfg = example_config.with_({"run.engine": engine})
        built = cfg.build()
        res = simulate(built.section, built.vehicle, speed=built.speed, x0=built.x0, t_end=built.t_end,
                       ramp=built.ramp, irregularity=built.irregularity, snapshots=built.snapshots, engine=engine)
        rows[engine] = (res, cfg.metrics(built, res))
    b, mb = rows["numpy"]
    for loop in LOOPS:
        a, ma = rows[loop]
        assert a.engine == loop
        for name in ("F", "w", "q", "snapshots"):
            assert _rel(getattr(a, name), getattr(b, name)) <= 1e-10, (loop, name)
        for key in ("P1", "P2", "F_max", "F_rms"):
            assert ma[key] == pytest.approx(mb[key], rel=1e-10, abs=0), (loop, key)


@pytest.mark.parametrize("ends", ["absorbing", "free", "clamped", "dashpot"])
def test_every_end_on_a_continuous_bed(ends):
    beam = uic60(b=4e7, c=1e5)
    fit = cached_fit(beam, kind="end", model="timoshenko", side="right", h=H) if ends == "absorbing" else None
    out = _both(lambda: TrackSection(beam, length=8.0, element_size=0.05, h=H, ends=ends, end_fit=fit,
                                     springs={4.0: 1e7}, masses={3.0: 20.0}),
                Bogie(), speed=30.0, x0=2.5, t_end=0.04, ramp=0.02, snapshots=(0.01, 0.04))
    _assert_equal(out)


@pytest.mark.parametrize("speed, x0, t_end", [(-30.0, 5.0, 0.01), (0.0, 4.0, 0.01), (600.0, 1.5, 0.006)])
def test_a_vehicle_running_back_standing_or_passing_windows_in_one_step(speed, x0, t_end):
    # the wheels' windows move along the band and leave the middle block (compiled.py, made again ahead in
    # the direction they left it by): running back, standing, and at 600 m/s (3 cm a step, more than half an
    # element) the steps equal the NumPy path's
    beam = uic60(b=4e7, c=1e5)
    out = _both(lambda: TrackSection(beam, length=8.0, element_size=0.05, h=H, ends="clamped"),
                Bogie(), speed=speed, x0=x0, t_end=t_end, ramp=0.005, snapshots=(t_end,))
    _assert_equal(out)


def test_periodic_ends_on_sleepers():
    # a sleepered section's default ends, the periodic end (the shipped M = 120 fit for h = 5e-5, about 250
    # states per end, which the compiled loop steps by the nonzero entries of their state matrix)
    sup = DiscreteSupports()
    sec = TrackSection(uic60(b=0.0), length=6.0, element_size=0.05, h=H, supports=sup)
    assert sec.end_track == "periodic" and sec.end_fit.order == 120
    out = _both(lambda: TrackSection(uic60(b=0.0), length=6.0, element_size=0.05, h=H, supports=sup),
                Bogie(), speed=30.0, x0=2.0, t_end=0.04, ramp=0.02, snapshots=(0.01, 0.04))
    _assert_equal(out)


def test_a_wheel_flat_lifts_the_wheel_off_the_sleepered_rail():
    # one contact (the scalar root), contact lost and regained
    sup = DiscreteSupports()
    beam = uic60(b=0.0)
    fit = cached_fit(beam.with_(b=sup.equivalent_bed()[0], c=sup.equivalent_bed()[1]), kind="end",
                     model="timoshenko", side="right", h=H)
    flat = wheel_flat(3.0, 0.05, 1e-3)
    out = _both(lambda: TrackSection(beam, length=6.0, element_size=0.05, h=H, supports=sup, end_fit=fit),
                Wheel(), speed=30.0, x0=1.5, t_end=0.08, ramp=0.02, irregularity=flat)
    assert np.mean(out["numpy"][0].F[0] == 0.0) > 0.0  # the case loses contact
    _assert_equal(out)


def test_auto_takes_numpy_where_the_loop_cannot_run(monkeypatch):
    beam = uic60(b=4e7, c=1e5)
    eb = TrackSection(beam, length=4.0, element_size=0.05, h=H, model="euler-bernoulli")
    kw = dict(speed=20.0, x0=1.0, t_end=2e-3, ramp=1e-3)
    assert "time-invariant" in compiled.unsupported(eb)  # the Euler-Bernoulli end's fractional history
    assert simulate(eb, Wheel(), **kw).engine == "numpy"
    with pytest.raises(ParameterError, match="engine 'compiled' cannot run this case: .*time-invariant"):
        simulate(eb, Wheel(), engine="compiled", **kw)
    with pytest.raises(ParameterError, match="engine.*'numpy'.*received 'fortran'"):
        simulate(eb, Wheel(), engine="fortran", **kw)
    sec = TrackSection(beam, length=4.0, element_size=0.05, h=H, ends="free")
    # as on a machine with neither a C compiler nor Numba (the C loop not built: its state reset)
    monkeypatch.setattr(c_loop, "_state", {})
    monkeypatch.setattr(c_loop, "_compiler", lambda: None)
    monkeypatch.setattr(compiled.importlib.util, "find_spec", lambda name: None)
    why = compiled.unsupported(sec)
    assert "no C compiler on the PATH (cc, gcc, clang; $CC names another)" in why and "Numba is not installed" in why
    assert simulate(sec, Wheel(), **kw).engine == "numpy"
    with pytest.raises(ParameterError, match="engine 'c' cannot run this case: the C step loop cannot be built"):
        simulate(sec, Wheel(), engine="c", **kw)


def test_compiled_takes_c_where_it_builds_else_numba(monkeypatch):
    # "compiled" and "auto" take the first backend that runs; a compiler that fails leaves its message
    beam = uic60(b=4e7, c=1e5)
    sec = TrackSection(beam, length=4.0, element_size=0.05, h=H, ends="free")
    kw = dict(speed=20.0, x0=1.0, t_end=2e-3, ramp=1e-3)
    assert simulate(sec, Wheel(), engine="compiled", **kw).engine == LOOPS[0]
    monkeypatch.setattr(c_loop, "_state", {})
    monkeypatch.setenv("CC", "false")  # (a compiler that fails: /bin/false)
    monkeypatch.setattr(c_loop, "library_dir", lambda: Path(tempfile.mkdtemp()))
    assert "false failed to build steps.c" in c_loop.unavailable()
    if "numba" in LOOPS:
        assert simulate(sec, Wheel(), engine="compiled", **kw).engine == "numba"


def test_the_case_file_chooses_the_engine(example_config):
    assert example_config["run"]["engine"] == "auto"
    with pytest.raises(ParameterError, match=r"\[run\] engine"):
        example_config.with_({"run.engine": "gpu"})


@pytest.fixture
def example_config():
    from pathlib import Path

    return Case.load(Path(__file__).resolve().parents[1] / "examples" / "vehicle_track.toml")


@pytest.mark.parametrize("engine", [*LOOPS, "numpy"])
def test_output_every_keeps_every_mth_step_of_the_same_run(engine):
    # decimated output is the full run's every m-th step, bit for bit (the same steps are taken); 4001
    # steps cross a chunk boundary of the per-step inputs (solver.CHUNK = 4000)
    beam = uic60(b=4e7, c=1e5)
    fit = cached_fit(beam, kind="end", model="timoshenko", side="right", h=H)
    kw = dict(speed=30.0, x0=1.0, t_end=4001 * H, ramp=0.02, snapshots=(0.1,), engine=engine)
    runs = {}
    for m in (1, 7):
        sec = TrackSection(beam, length=9.0, element_size=0.05, h=H, end_fit=fit)
        runs[m] = simulate(sec, Wheel(), output_every=m, **kw)
    full, dec = runs[1], runs[7]
    assert dec.t.size == 4001 // 7 + 1 and np.array_equal(dec.t, full.t[::7])
    for name in ("x", "F", "w", "r", "q"):
        assert np.array_equal(getattr(dec, name), getattr(full, name)[..., ::7]), name
    assert np.array_equal(dec.snapshots, full.snapshots)
    with pytest.raises(ParameterError, match=r"output_every \[-\] must be an integer >= 1; received 0"):
        simulate(sec, Wheel(), output_every=0, **kw)


@numba_only
@pytest.mark.parametrize("p, q, n_c", [(0, 60, 2), (100, 180, 1), (180, None, 2), (0, None, 3)])
def test_the_middle_block_solve_is_the_step_matrix_solve(p, q, n_c):
    from infinite_beam.vehicle_track import numba_loop as nl

    # the step's solve (numba_loop._rail_trial; native/steps.c's functions of the same names, _block_forward, _contacts, _commit; docs/vehicle-track.md, "What a
    # step sweeps"): the unknowns before the block through the factor, those after it through the reversed
    # band's factor, the block through its Schur complement S, the wheels' load vectors f_i (random, on
    # windows of 6 unknowns in the block; one, two or three wheels: the forward sweep takes them two at a
    # time) forward through S's factor with the trial's right-hand side b. With no M, damping, ends or
    # vehicle, against numpy's dense solve of A = U^T U for blocks touching the band's first or last unknown
    # too: the compliance f_i^T A^-1 f_j, the trial's rail f_i . A^-1 b under each wheel, and the step
    # A^-1 (b + sum_i f_i F_i)
    sec = TrackSection(uic60(b=0.0), length=6.0, element_size=0.05, h=H, supports=DiscreteSupports())
    d = sec.linear_description()
    nb, kd = d["rows"].size, d["bandwidth"]
    q = nb if q is None else q
    L, R, dinv = compiled.sweep_rows(d["U"], kd)
    R0, Ab, VL, VR, Vdinv, V0 = compiled.twisted_rows(d["U"], kd)
    U = np.zeros((nb, nb))
    for t in range(kd + 1):  # LAPACK's upper band storage: U[kd + i - j, j] = U_ij
        U[np.arange(nb - t), np.arange(t, nb)] = d["U"][kd - t, t:]
    A = U.T @ U
    rng = np.random.default_rng(1)
    b = rng.normal(size=nb)
    W = 6
    # (the wheels' windows in reverse order along the band: the sweep pairs the rows by their start)
    cp = np.array([[p + 3 + 17 * (n_c - 1 - i) + j for j in range(W)] for i in range(n_c)], dtype=np.int64)
    N = rng.normal(size=(n_c, 1, W))
    f = np.zeros((n_c, nb))
    for i in range(n_c):
        f[i, cp[i]] = N[i, 0]
    F = rng.uniform(1e4, 1e5, n_c)
    KD = compiled.KD
    S = [np.zeros((nb, KD + 1)) for _ in range(4)]
    Sdinv = np.zeros(nb)
    assert nl._middle(Ab, R0, V0, p, q, S[0], S[1], S[2], S[3], Sdinv)
    SL, SR = S[2], S[3]
    z = lambda *shape, dtype=float: np.zeros(shape, dtype=dtype)  # noqa: E731
    yt, gc, u, Z, start = z(nb), z(nb), z(nb + 1), z(n_c + 2, nb), z(n_c + 2, dtype=np.int64)  # (Z: a spare row)
    nl._rail_trial(H, z(2, KD + 1, nb + KD), z(0, 2, dtype=np.int64), z(0), False, L, dinv, R0, VR, Vdinv, V0,
                   p, q, z(0, 2, dtype=np.int64), z(0, 2, 0), z(0, 0), z(nb + 1), z(nb + 1), z(2, nb + 2 * KD),
                   b.copy(), yt, Z)
    nl._block_forward(0, SL, Sdinv, p, q, N, cp, Z, start, z(n_c + 2, dtype=np.int64))
    loc, r = rng.uniform(1e-10, 1e-9, (n_c, 1)), rng.normal(size=(n_c, 1)) * 1e-4
    Cm, d0 = z(n_c, n_c), z(n_c)
    nl._contacts(0, Z, start, q, loc, r, Cm, d0)
    Ainv_f = np.linalg.solve(A, f.T)
    assert _rel(Cm, f @ Ainv_f + np.diag(loc[:, 0])) <= 1e-12
    assert _rel(d0, -f @ np.linalg.solve(A, b) - r[:, 0]) <= 1e-12
    nl._commit(H, F, Z, start, p, q, R, dinv, VL, Vdinv, SR, Sdinv, yt, gc, u, z(nb + 1), z(nb + 1),
               z(2, nb + 2 * KD), z(0, 2, dtype=np.int64), z(0, 7, 0), z(0, 0, dtype=np.int64), z(1, dtype=np.int64),
               z(0, 2, dtype=np.int64), z(0), z(0, 0), z(2, 4), z(0), z(0, 0), z(3, 0))
    assert _rel(u[:nb], np.linalg.solve(A, b + F @ f)) <= 1e-13  # the whole step, out of the block through both factors


def _record_blocks(monkeypatch) -> list:
    """(backend, (p, q)): the middle block each chunk of steps ends with, appended as the loops run."""
    seen = []
    steps_function = compiled.steps_function
    at = c_loop.ARGS.index("seg")

    def recording_function(name):
        steps = steps_function(name)

        def recording(*args):
            out = steps(*args)
            seen.append((name, tuple(args[at])))
            return out

        return recording

    monkeypatch.setattr(compiled, "steps_function", recording_function)
    return seen


def test_a_bogie_whose_windows_reach_both_ends_of_the_band(monkeypatch):
    # the middle block at the band's first and its last unknown (no sweep before or after it), made again
    # as the wheels (2.5 m apart) run from 0.15 m to 5.65 m of a 6 m section at 120 m/s
    beam = uic60(b=4e7, c=1e5)
    seen = _record_blocks(monkeypatch)
    make = lambda: TrackSection(beam, length=6.0, element_size=0.05, h=H, ends="clamped")  # noqa: E731
    nb = make().linear_description()["rows"].size
    for t_end, (p, q) in ((0.001, (0, None)), (0.025, (None, nb))):
        seen.clear()
        out = _both(make, Bogie(), speed=120.0, x0=1.4, t_end=t_end, ramp=0.002, snapshots=(t_end,))
        for loop in LOOPS:
            last = [seg for name, seg in seen if name == loop][-1]
            assert (p is None or last[0] == p) and (q is None or last[1] == q), seen
        _assert_equal(out)


@pytest.mark.parametrize("loop", LOOPS)
def test_the_middle_blocks_reach_is_the_one_compiled_sets(loop, monkeypatch):
    # compiled.MIDDLE_BEHIND / MIDDLE_AHEAD go to either backend with each chunk (neither keeps a copy that a
    # cache could hold stale): a block made 24 unknowns shorter ahead when MIDDLE_AHEAD is 16, not 40
    seen = _record_blocks(monkeypatch)
    spans = {}
    for ahead in (40, 16):
        monkeypatch.setattr(compiled, "MIDDLE_AHEAD", ahead)
        sec = TrackSection(uic60(b=4e7, c=1e5), length=8.0, element_size=0.05, h=H, ends="clamped")
        simulate(sec, Wheel(), speed=0.0, x0=4.0, t_end=H, ramp=H, engine=loop)
        p, q = seen[-1][1]
        spans[ahead] = q - p
    assert spans[40] - spans[16] == 24
