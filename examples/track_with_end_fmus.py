"""A finite track model truncated by two end FMUs, coupled implicitly through
their super-element outputs, in a plain fmpy master (docs/end.md).

The track section is the library's FE model (``TrackSection`` with free ends:
its matrices and Newmark's average acceleration); its two ends are
``InfiniteBeamEndImpedance`` FMUs (side 2 at x = 0, side 1 at x = L; with
``--native`` two native ``InfiniteBeamEndImpedanceNative`` FMUs, one per side,
no Python at run time). Each
step the master reads K11 .. K22 and F_hist, M_hist (the end loads of the
next step are K q + hist), adds K to the end nodes once (it is constant) and
-hist to the load, solves, and sets w, v, phi, phi_dot of the ends (v by the
trapezoidal rule, as the super-element assumes). The centre response is
compared with the exact infinite beam and with the library's own section
with absorbing ends.

    python examples/track_with_end_fmus.py [--t-end 0.01] [--native]
"""
from __future__ import annotations

import argparse
import tempfile
import warnings

import numpy as np
import scipy.sparse.linalg

from infinite_beam import exact_response, raised_cosine_pulse, relative_l2_error, uic60
from infinite_beam.fmu.build import build_fmu
from infinite_beam.fmu.validation import open_slave
from infinite_beam.track.section import TrackSection

H, L, DX, K_CENTRE = 1e-6, 2.0, 0.01, 5e8
END_PARAMS = {"h": H, "order": 30}  # the default rail; a fixed order keeps the fit at initialisation short


def build_end_fmus(directory, *, native: bool = False) -> dict:
    """side -> the end FMU for it: one pythonfmu FMU for both sides (the side is a start value), or a
    native FMU per side (its parameters are fixed at build)."""
    if not native:
        fmu = build_fmu("end-impedance", directory)
        return {1: fmu, 2: fmu}
    from infinite_beam.fmu.native import build_native_fmu

    return {side: build_native_fmu("impedance", f"{directory}/end_side{side}.fmu", kind="end",
                                   params={**END_PARAMS, "side": side}) for side in (1, 2)}


def run_with_end_fmus(end_fmus: dict, load, t_end):
    """The centre response (t, w) of the section with the end FMUs ``end_fmus`` (side -> FMU)."""
    beam = uic60()
    sec = TrackSection(beam, length=L, element_size=DX, h=H, ends="free", springs={L / 2: K_CENTRE})
    ends = [open_slave(end_fmus[side], name=f"end{side}", start_values={**END_PARAMS, "side": side})
            for side in (2, 1)]  # x = 0: the beam beyond lies to the left; x = L: to the right
    dofs = [slice(0, 2), slice(sec.n_dof - 2, sec.n_dof)]
    out = ("K11", "K12", "K21", "K22", "F_hist", "M_hist")
    A = (sec.K + 2.0 / H * sec.C + 4.0 / H**2 * sec.M).tolil()
    for (s, vr), sl in zip(ends, dofs):
        K = np.array(s.getReal([vr[n] for n in out[:4]])).reshape(2, 2)
        A[sl, sl] = A[sl, sl].toarray() + K
    lu = scipy.sparse.linalg.splu(A.tocsc())
    n = int(round(t_end / H))
    i = 2 * sec.node(L / 2)
    u, v, a = np.zeros(sec.n_dof), np.zeros(sec.n_dof), np.zeros(sec.n_dof)
    w = np.zeros(n + 1)
    for k in range(1, n + 1):
        f = np.zeros(sec.n_dof)
        f[i] = load(k * H)
        rhs = f + sec.M @ (4.0 / H**2 * u + 4.0 / H * v + a)
        for (s, vr), sl in zip(ends, dofs):
            rhs[sl] -= s.getReal([vr["F_hist"], vr["M_hist"]])
        u1 = lu.solve(rhs)
        v1 = 2.0 / H * (u1 - u) - v
        a = 4.0 / H**2 * (u1 - u) - 4.0 / H * v - a
        u, v = u1, v1
        for (s, vr), sl in zip(ends, dofs):
            s.setReal([vr["w"], vr["phi"], vr["v"], vr["phi_dot"]], [u[sl][0], u[sl][1], v[sl][0], v[sl][1]])
            s.doStep((k - 1) * H, H)
        w[k] = u[i]
    for s, _ in ends:
        s.terminate()
        s.freeInstance()
    return H * np.arange(n + 1), w


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0], allow_abbrev=False)
    ap.add_argument("--t-end", type=float, default=0.01, help="end time [s] (default 0.01)")
    ap.add_argument("--native", action="store_true", help="native end FMUs (one per side) instead of pythonfmu")
    a = ap.parse_args()
    warnings.simplefilter("ignore", RuntimeWarning)
    load = raised_cosine_pulse(1.0, 2e-4, H)
    with tempfile.TemporaryDirectory() as tmp:
        t, w = run_with_end_fmus(build_end_fmus(tmp, native=a.native), load, a.t_end)
    ref = exact_response(uic60(), load, spring=K_CENTRE, t_end=a.t_end, dt=H)
    from infinite_beam.rational.matrix_fit import fit_end_stiffness

    lib = TrackSection(uic60(), length=L, element_size=DX, h=H, springs={L / 2: K_CENTRE},
                       end_fit=fit_end_stiffness(uic60(), h=H, order=30))
    _, w_lib = lib.point_response(load, x=L / 2, t_end=a.t_end)
    print(f"2 m section with two {'native ' if a.native else ''}end FMUs (fmpy), 0-{a.t_end * 1e3:g} ms: {relative_l2_error(w, ref.w):.3e} "
          f"from the exact infinite beam; {np.max(np.abs(w - w_lib)) / np.max(np.abs(w_lib)):.1e} from the "
          "library's section with absorbing ends")


if __name__ == "__main__":
    main()
