"""An end stiffness from a table: the 2 x 2 S(i w) of a measured or computed track end
(docs/user-stiffness.md, "An end of your own").

The table has the columns of ``infinite-beam end-stiffness`` (``END_COLUMNS``: omega [rad/s]
and the real and imaginary parts of s11 [N/m], s12 [N/rad] (= s21 [N]) and s22 [N m/rad];
[F, M] = S [w, phi] at the end, F and M acting on the rail; a row at omega = 0 gives the static
stiffness). Whatever carries the rail beyond the end, at high frequency the end is the rail's
own: S ~ s D + E of the Timoshenko rail (``end_stiffness.end_asymptote`` of the bare rail),
so the rail's properties give the asymptote. The fit (``fit_end_table``) is the end's fit
(``rational.matrix_fit``) on a stiffness known on the frequency axis only: weighted, and its
impulse and step errors measured, on the axis over the table's band.
"""
from __future__ import annotations

import warnings

import numpy as np

from .beam import Beam
from .checks import check_real
from .end_stiffness import check_side, end_asymptote
from .exceptions import ParameterError
from .point_stiffness import extrapolated_static, interpolated_table, passivity_note, read_table

__all__ = ["END_COLUMNS", "read_end_table", "end_table_data", "fit_end_table", "write_end_table"]

#: the columns of an end-stiffness table (those ``infinite-beam end-stiffness`` writes)
END_COLUMNS = ("omega", "s11_re", "s11_im", "s12_re", "s12_im", "s22_re", "s22_im")


def write_end_table(path, omega, S):
    """An end-stiffness table (``END_COLUMNS``) at w [rad/s] of S (n, 2, 2), full precision."""
    S = np.asarray(S, dtype=complex)
    cols = [omega] + [f(S[:, i, j]) for i, j in ((0, 0), (0, 1), (1, 1)) for f in (np.real, np.imag)]
    np.savetxt(path, np.column_stack(cols), delimiter=",", fmt="%.17g", header=",".join(END_COLUMNS), comments="")
    return path


def read_end_table(path, *, S0=None) -> tuple:
    """(w [rad/s] > 0, S(i w) (n, 2, 2), S(0) (2, 2) real, notes) of a table (module docstring). S(0) is
    the row at w = 0, else ``S0``, else extrapolated in w^2 from the two lowest rows (a note). Refused:
    as ``point_stiffness.read_table``, and Im S not positive semidefinite at most rows whose sign is
    clear (the other sign convention); at a few rows, as noise does, a note."""
    w, v = read_table(path, END_COLUMNS)
    S = np.empty((w.size, 2, 2), dtype=complex)
    S[:, 0, 0], S[:, 0, 1], S[:, 1, 1] = v[:, 0] + 1j * v[:, 1], v[:, 2] + 1j * v[:, 3], v[:, 4] + 1j * v[:, 5]
    S[:, 1, 0] = S[:, 0, 1]
    notes = []
    if w[0] == 0.0:
        S0, w, S = S[0].real, w[1:], S[1:]
    elif S0 is None:
        S0 = extrapolated_static(w, S.real)
        notes.append(f"static end stiffness S(0) extrapolated from the two lowest frequencies ({w[0]:g}, {w[1]:g} "
                     "rad/s; give a row at omega = 0)")
    else:
        S0 = np.asarray(S0, dtype=float)
    active = passivity_note(w, np.linalg.eigvalsh(S.imag)[:, 0], np.linalg.norm(S, axis=(1, 2), ord=2), path,
                            "the smallest eigenvalue of Im S", "the end stiffness")
    if active:
        notes.append(active)
    return w, S, np.asarray(S0, dtype=float), tuple(notes)


def end_table_data(path, rail: Beam, *, side: str = "right", S0=None):
    """The table as fit data (``rational.matrix_fit.MatrixStiffness``, known on the axis only) with the
    asymptote of the Timoshenko ``rail`` (its bed ignored), and the table's grid [rad/s]. Between rows S
    is interpolated as a point table is (``point_stiffness.interpolated_table``, the dashpot D). Notes as
    warnings (UserWarning)."""
    from .rational.matrix_fit import MatrixStiffness

    side = check_side(side)
    w, S, S0, notes = read_end_table(path, S0=S0)
    for note in notes:
        warnings.warn(note, UserWarning, stacklevel=2)
    bare = rail.with_(b=0.0, c=0.0)
    asym = end_asymptote(bare, model="timoshenko", side=side)
    D, E = asym["D"], asym["E"]

    def laplace(s):
        s = np.asarray(s, dtype=complex)
        if np.any(s.real != 0):
            raise ParameterError(f"{path}: a table gives S on the frequency axis only (Re s = 0)")
        return interpolated_table(w, S, S0, D, s.imag)

    return MatrixStiffness(laplace=laplace, model="timoshenko", D=D, E=E, c=np.zeros((2, 2)), alpha=np.ones((2, 2)),
                           on_axis=True), w


def fit_end_table(path, rail: Beam, *, side: str = "right", springs=(0.0, 0.0), h: float | None = None, S0=None,
                  **options):
    """The passive, statically exact end fit (``rational.matrix_fit.EndFit``) of an end-stiffness table with
    the asymptote of ``rail`` (module docstring); ``springs`` (k [N/m], k_phi [N m/rad]) and ``h`` [s] as for
    ``fit_end_stiffness`` (the grid is the table's, cut at pi/h if that is below its top), ``options``
    the fit options (``fit_options.END_FIT_DEFAULTS``)."""
    from .fit_options import END_FIT_DEFAULTS, FitOptions
    from .rational.grids import cut_at_step
    from .rational.matrix_fit import fit_matrix_stiffness

    data, w = end_table_data(path, rail, side=side, S0=S0)
    springs = (check_real("end spring k", springs[0], "N/m", low=0.0),
               check_real("end spring k_phi", springs[1], "N m/rad", low=0.0))
    st = FitOptions(**{**END_FIT_DEFAULTS.__dict__, **options}).checked()
    w, h_cut = cut_at_step(w, h)
    return fit_matrix_stiffness(data, w, st, beam=rail.with_(b=0.0, c=0.0), side=side, springs=springs, h=h_cut,
                                what=f"end fit of {path}", report_extra={"table": str(path)})
