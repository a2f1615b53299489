"""A point dynamic stiffness from outside the project: a function K(s) or a measured table
(docs/user-stiffness.md).

The project's own point stiffness is the exact one of the infinite beam on a Winkler bed
(``stiffness``). Any other structure a rail port may face, a rail on a layered ground, a
stiffness computed by an FE or BE code, a measured track receptance, enters the same
pipeline (passive fit, port, FMU) as a ``PointStiffness``:

* ``PointStiffness.from_function(K, c_inf=...)``: K(s) [N/m] for complex s with Re s >= 0
  (vectorised); the fit's errors are measured on s = 1/horizon + i w as for the beam, and
  ``exact_response`` is its exact yardstick (``reference.inverse_response``).
* ``PointStiffness.from_csv(path)``: K(i w) tabulated on the frequency axis (columns
  ``omega,re,im``, w [rad/s]; a row at w = 0 gives the static stiffness). Data on the axis
  say nothing about K off it, so the fit's impulse and step errors are measured on the axis
  itself, over the data's band (``on_axis``); see docs/user-stiffness.md for what that means.
  A table may also give K on one line s = sigma + i w off the axis (a fourth column
  ``sigma`` [1/s]: 0 for the axis rows, one sigma > 0 for the line's, which have the axis rows'
  frequencies and w = 0), as a code that evaluates K at complex frequency can: its fit is then
  weighted and measured on that line as a function's (``to_csv(path, sigma=)`` writes one).
* ``PointStiffness.from_beam(beam)``: the built-in stiffness as one of these (its fit is the
  beam's fit, bit for bit, and so is the fit of its table written with the fit's line).

Every stiffness here has the dashpot asymptote of a rail port, K ~ c_inf s at high
frequency (the Timoshenko rail's; ``c_inf`` [N s/m] given, or estimated from the top of a
table with a warning), and the fit's port is the Timoshenko port (``ports.timoshenko``).
"""
from __future__ import annotations

import csv
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import numpy as np

from .beam import Beam
from .checks import check_dof, check_real
from .exceptions import ParameterError

__all__ = ["PointStiffness", "stiffness_rows", "write_stiffness_csv", "read_table", "read_point_table", "interpolated_table",
           "passivity_note", "CSV_COLUMNS", "LINE_COLUMNS"]

#: the columns of a point-stiffness table
CSV_COLUMNS = ("omega", "re", "im")
#: the columns of a table that also gives K on a line s = sigma + i w (sigma [1/s]; 0: the axis)
LINE_COLUMNS = CSV_COLUMNS + ("sigma",)


@dataclass(frozen=True, eq=False)
class PointStiffness:
    """A point stiffness (module docstring). ``omega`` [rad/s]: the fit grid (a table's
    frequencies, w > 0); ``K0`` [N/m] the static stiffness; ``c_inf`` [N s/m] the dashpot
    asymptote; ``notes``: what was estimated rather than given; ``line``: a table's values off the
    axis, (sigma [1/s], w [rad/s] with 0, K(sigma + i w) [N/m]), or None."""

    name: str
    omega: np.ndarray
    K0: float
    c_inf: float
    function: Callable | None = None
    values: np.ndarray | None = None
    dof: str = "force"
    notes: tuple = ()
    beam: Beam | None = field(default=None, repr=False)
    line: tuple | None = field(default=None, repr=False)

    #: the fit's port and asymptote: the Timoshenko port's dashpot (``rational``)
    model = "timoshenko"

    # ------------------------------------------------------------ builders
    @classmethod
    def from_function(cls, K: Callable, *, c_inf: float, omega=None, band=None, K0: float | None = None,
                      name: str = "K(s)", dof: str = "force") -> "PointStiffness":
        """K(s) [N/m] (vectorised over complex s, Re s >= 0); ``c_inf`` [N s/m]: K ~ c_inf s at high
        frequency; the fit grid ``omega`` [rad/s], or ``band`` = (w_lo, w_hi) [rad/s] (where K differs
        from c_inf s: a log grid of 100 points per decade); ``K0`` [N/m]: default Re K(0)."""
        c_inf = check_real("asymptote c_inf", c_inf, "N s/m", low=0.0, low_open=True)
        if omega is None:
            if band is None:
                raise ParameterError("give the fit grid omega [rad/s] or its band (w_lo, w_hi) [rad/s]")
            lo, hi = (check_real(f"band {n}", v, "rad/s", low=0.0, low_open=True) for n, v in zip(("w_lo", "w_hi"), band))
            if hi <= lo:
                raise ParameterError(f"band (w_lo, w_hi) [rad/s] must have w_lo < w_hi; received {band!r}")
            omega = np.logspace(np.log10(lo), np.log10(hi), max(int(round(100 * np.log10(hi / lo))), 10))
        omega = _grid(omega)
        probe = np.asarray(K(np.concatenate([[0.0], 1j * omega[[0, -1]], [1.0 + 1j * omega[0]]])), dtype=complex)
        if probe.shape != (4,) or not np.all(np.isfinite(probe)):
            raise ParameterError(f"K(s) must return finite values of the shape of s; received {probe!r}")
        K0 = float(probe[0].real) if K0 is None else check_real("static stiffness K0", K0, "N/m")
        return cls(name=name, omega=omega, K0=K0, c_inf=c_inf, function=K, dof=check_dof(dof))

    @classmethod
    def from_beam(cls, beam: Beam, *, model: str = "timoshenko", dof: str = "force", omega=None, h=None,
                  tol: float | None = None) -> "PointStiffness":
        """The infinite Timoshenko beam's exact stiffness as a ``PointStiffness`` on the fit grid of
        ``rational.grids.fit_grid`` (or ``omega``)."""
        from .fit_options import FIT_DEFAULTS
        from .rational.grids import fit_grid
        from .stiffness import asymptotic_coefficient, stiffness_laplace

        if model != "timoshenko":
            raise ParameterError(f"a PointStiffness has the dashpot asymptote of the Timoshenko beam; "
                                 f"received model {model!r}")
        dof = check_dof(dof)
        if omega is None:
            omega = fit_grid(beam, model=model, h=h, horizon=FIT_DEFAULTS.horizon, shift=0.0,
                             tol=FIT_DEFAULTS.tol if tol is None else tol)
        K0 = float(stiffness_laplace(beam, np.array([0j]), model=model, dof=dof)[0].real)
        return cls(name="infinite Timoshenko beam", omega=_grid(omega), K0=K0,
                   c_inf=float(asymptotic_coefficient(beam, model=model, dof=dof)),
                   function=lambda s: stiffness_laplace(beam, s, model=model, dof=dof), dof=dof, beam=beam)

    @classmethod
    def from_csv(cls, path, *, c_inf: float | None = None, K0: float | None = None,
                 dof: str = "force") -> "PointStiffness":
        """A table K(i w) (``CSV_COLUMNS``; w [rad/s] >= 0, K [N/m]). The static stiffness is the row at
        w = 0, else ``K0``, else extrapolated from the two lowest frequencies (a warning); ``c_inf``
        [N s/m] is given or estimated from the top tenth of the band (a warning). Refused: missing or
        non-numeric columns, non-finite values, repeated or negative frequencies, fewer than 8 rows,
        and a stiffness whose Im K is negative at most frequencies (the other sign convention; at a
        few, as noise does, a warning). A table with the column ``sigma`` (``LINE_COLUMNS``) gives K on
        the line s = sigma + i w too (module docstring); its line is checked as its axis is."""
        w, cols, line = read_point_table(path)
        K = cols[:, 0] + 1j * cols[:, 1]
        notes = []
        if w[0] == 0.0:
            K0_data, w, K = float(K[0].real), w[1:], K[1:]
            if K0 is not None and not np.isclose(K0, K0_data, rtol=1e-9):
                raise ParameterError(f"static stiffness K0 [N/m] given as {K0!r} but the table's row at "
                                     f"omega = 0 says {K0_data!r}")
            K0 = K0_data
        elif K0 is None:
            K0 = float(extrapolated_static(w, K.real))
            notes.append(f"static stiffness K0 = {K0:.6g} N/m extrapolated from the two lowest frequencies "
                         f"({w[0]:g}, {w[1]:g} rad/s; give a row at omega = 0 or K0)")
        else:
            K0 = check_real("static stiffness K0", K0, "N/m")
        active = passivity_note(w, K.imag, np.abs(K), path, "Im K", "the stiffness", " N/m")
        if active:
            notes.append(active)
        if c_inf is None:
            top = w >= w[-1] * 10 ** (-0.1 * np.log10(w[-1] / w[0]))
            c_inf = float(np.median(K[top].imag / w[top]))
            spread = float(np.ptp(K[top].imag / w[top]) / abs(c_inf)) if c_inf else np.inf
            if not c_inf > 0:
                raise ParameterError(f"the table's top frequencies give no dashpot asymptote (Im K / omega "
                                     f"= {c_inf:g} N s/m); give c_inf [N s/m]")
            notes.append(f"asymptote c_inf = {c_inf:.6g} N s/m estimated from Im K / omega over the top "
                         f"tenth of the band ({spread:.2g} spread; give c_inf if it is known)")
        else:
            c_inf = check_real("asymptote c_inf", c_inf, "N s/m", low=0.0, low_open=True)
        for note in notes:
            warnings.warn(note, UserWarning, stacklevel=2)
        return cls(name=Path(path).name, omega=w, K0=K0, c_inf=c_inf, values=K, dof=check_dof(dof),
                   notes=tuple(notes), line=line)

    # ------------------------------------------------------------- values
    @property
    def on_axis(self) -> bool:
        """True for a table of the axis only: K is known on the frequency axis alone (the fit measures its
        errors there); False for a function and for a table with a line."""
        return self.function is None and self.line is None

    def laplace(self, s) -> np.ndarray:
        """K(s) [N/m]; a table only on the axis (interpolated) and at its line's rows s = sigma + i w."""
        s = np.asarray(s, dtype=complex)
        if self.function is not None:
            return np.asarray(self.function(s), dtype=complex)
        if np.all(s.real == 0):
            return self.axis(s.imag)
        if self.line is None:
            raise ParameterError(f"{self.name}: a table gives K on the frequency axis only (Re s = 0)")
        sigma, w, values = self.line
        rows = np.searchsorted(w, s.imag.ravel()).clip(0, w.size - 1)
        if not (np.allclose(s.real, sigma, rtol=1e-12, atol=0.0) and np.array_equal(w[rows], s.imag.ravel())):
            raise ParameterError(
                f"{self.name}: the table gives K off the axis on its line Re s = sigma = {sigma:g} 1/s at its rows "
                f"only; asked for Re s in [{s.real.min():g}, {s.real.max():g}] 1/s (a fit measures on Re s = "
                f"1/horizon: fit with horizon = {1.0 / sigma:g} s)")
        return values[rows].reshape(s.shape)

    def axis(self, omega) -> np.ndarray:
        """K(i w) [N/m]; a table interpolated (linear in log w; K0 at w = 0 and c_inf i w plus the top
        row's remainder above the table)."""
        omega = np.asarray(omega, dtype=float)
        if self.function is not None:
            return self.laplace(1j * omega)
        return interpolated_table(self.omega, self.values, self.K0, self.c_inf, omega)

    def exact_response(self, load, *, spring: float = 0.0, t_end: float, dt: float, **options):
        """The exact port response to ``load`` (``reference.inverse_response``): a function only."""
        from .reference.yardstick import inverse_response

        if self.function is None:
            raise ParameterError(f"{self.name}: a table has no exact yardstick (it gives K at its rows only, and the "
                                 "yardstick needs K everywhere off the frequency axis); compare with the FFT of the "
                                 "table instead (docs/user-stiffness.md)")
        options.setdefault("omega_tail", 40.0 * float(self.omega.max()))
        return inverse_response(self.laplace, load, t_end=t_end, dt=dt, spring=spring, c_inf=self.c_inf,
                                alpha=1.0, **options)

    def to_csv(self, path, omega=None, sigma: float | None = None) -> Path:
        """The stiffness tabulated at ``omega`` [rad/s] (default: its grid, with the static row); with
        ``sigma`` [1/s] > 0 also on the line s = sigma + i w at the same w (``LINE_COLUMNS``): the fit of
        ``from_csv`` of that table, with the same ``c_inf`` and horizon 1/sigma, is this one's."""
        w = np.concatenate([[0.0], self.omega]) if omega is None else np.asarray(omega, dtype=float)
        if sigma is None:
            return write_stiffness_csv(path, w, self.axis(w))
        sigma = check_real("line sigma", sigma, "1/s", low=0.0, low_open=True)
        return write_stiffness_csv(path, w, self.axis(w), sigma=sigma, K_line=self.laplace(sigma + 1j * w))


def stiffness_rows(omega, K, *, sigma: float | None = None, K_line=None) -> tuple:
    """(columns, rows) of a point-stiffness table at w [rad/s] of K [N/m]: ``CSV_COLUMNS``, or with
    ``sigma`` [1/s] and ``K_line`` = K(sigma + i w) ``LINE_COLUMNS`` (the axis rows, then the line's)."""
    K = np.asarray(K, dtype=complex)
    rows = np.column_stack([omega, K.real, K.imag])
    if sigma is None:
        return CSV_COLUMNS, rows
    K_line = np.asarray(K_line, dtype=complex)
    return LINE_COLUMNS, np.vstack([np.column_stack([rows, np.zeros(len(omega))]),
                                    np.column_stack([omega, K_line.real, K_line.imag, np.full(len(omega), sigma)])])


def write_stiffness_csv(path, omega, K, *, sigma: float | None = None, K_line=None) -> Path:
    """The table of ``stiffness_rows`` written to path, full precision."""
    path = Path(path)
    columns, rows = stiffness_rows(omega, K, sigma=sigma, K_line=K_line)
    np.savetxt(path, rows, delimiter=",", fmt="%.17g", header=",".join(columns), comments="")
    return path


def _grid(omega) -> np.ndarray:
    omega = np.asarray(omega, dtype=float)
    if omega.ndim != 1 or omega.size < 8 or not np.all(np.isfinite(omega)) or np.any(omega <= 0) \
            or np.any(np.diff(omega) <= 0):
        raise ParameterError("fit grid omega [rad/s] must be increasing, positive and finite, with >= 8 points")
    return omega


def _rows(path) -> list:
    try:
        with open(path, newline="") as f:
            return list(csv.reader(f))
    except OSError as exc:
        raise ParameterError(f"cannot read the stiffness table {path}: {exc}") from None


def read_point_table(path):
    """(w [rad/s], values (n, 2): re, im, line) of a point table, ``CSV_COLUMNS`` or ``LINE_COLUMNS``:
    ``line`` None, or (sigma [1/s], w with 0, K(sigma + i w)) from the rows with sigma > 0, refused
    unless they are at one sigma and at the axis rows' frequencies and w = 0."""
    rows = _rows(path)
    header = [c.strip() for c in rows[0]] if rows else None
    if header == list(CSV_COLUMNS):
        w, cols = read_table(path, rows=rows)
        return w, cols, None
    if header != list(LINE_COLUMNS):
        raise ParameterError(f"{path}: the first row must be the header {','.join(CSV_COLUMNS)} (omega [rad/s], then "
                             f"real and imaginary parts of K(i omega) [N/m]) or {','.join(LINE_COLUMNS)} (K at "
                             f"sigma + i omega, sigma [1/s]); received {rows[0] if rows else 'nothing'}")
    data = _numbers(path, rows, LINE_COLUMNS)
    sig = data[:, 3]
    if np.any(sig < 0) or np.unique(sig[sig > 0]).size > 1:
        raise ParameterError(f"{path}: sigma [1/s] must be 0 (the axis rows) or one value > 0 (the line's rows); "
                             f"received {np.unique(sig)[:6].tolist()}")
    w, cols = _sorted(path, data[sig == 0][:, :3])
    if not np.any(sig > 0):
        return w, cols, None
    wl, line = _sorted(path, data[sig > 0][:, :3], least=1)
    want = np.union1d([0.0], w)
    if not np.array_equal(wl, want):
        missing = np.setdiff1d(want, wl)
        raise ParameterError(f"{path}: the line's rows (sigma = {sig.max():g} 1/s) must be at omega = 0 and at the "
                             f"axis rows' frequencies, each once; "
                             + (f"missing omega = {missing[0]:g} rad/s" if missing.size else
                                f"omega = {np.setdiff1d(wl, want)[0]:g} rad/s is not an axis row"))
    return w, cols, (float(sig.max()), wl, line[:, 0] + 1j * line[:, 1])


def read_table(path, columns=CSV_COLUMNS, rows=None):
    """(w [rad/s], values (n, k)) of a stiffness table with the header ``columns`` (the first is omega),
    sorted by w; ParameterError naming what is wrong (header, numbers, finiteness, at least 8 rows,
    w >= 0 each once). ``rows``: the file's rows if already read."""
    rows = _rows(path) if rows is None else rows
    if not rows or [c.strip() for c in rows[0]] != list(columns):
        raise ParameterError(f"{path}: the first row must be the header {','.join(columns)} (omega [rad/s], then "
                             f"real and imaginary parts); received {rows[0] if rows else 'nothing'}")
    return _sorted(path, _numbers(path, rows, columns))


def _numbers(path, rows, columns) -> np.ndarray:
    try:
        data = np.array([[float(x) for x in r] for r in rows[1:] if r], dtype=float)
    except ValueError as exc:
        raise ParameterError(f"{path}: every value must be a number: {exc}") from None
    n = len(columns)
    if data.ndim != 2 or data.shape[1] != n or data.shape[0] < 8:
        raise ParameterError(f"{path}: needs >= 8 rows of {n} numbers ({','.join(columns)}); received shape "
                             f"{data.shape}")
    if not np.all(np.isfinite(data)):
        raise ParameterError(f"{path}: every value must be finite (row {int(np.argmin(np.isfinite(data).all(1))) + 2})")
    return data


def _sorted(path, data, least=8):
    """(w, the other columns) of rows sorted by w, at least ``least`` of them, w >= 0 each once."""
    if data.shape[0] < least:
        raise ParameterError(f"{path}: needs >= {least} rows on the frequency axis; received {data.shape[0]}")
    data = data[np.argsort(data[:, 0], kind="stable")]
    w = data[:, 0]
    if w[0] < 0 or np.any(np.diff(w) <= 0):
        raise ParameterError(f"{path}: omega [rad/s] must be >= 0 and each value must occur once")
    return w, data[:, 1:]


def interpolated_table(w, values, static, dashpot, omega) -> np.ndarray:
    """A table's values (n rows at w [rad/s] > 0, any trailing shape: a point K or an end's 2 x 2 S) at
    omega [rad/s] (any shape): the rows themselves where omega is one; between rows linear in log w as
    values - i w dashpot (the asymptote's dashpot: c_inf, or the end's D); above the last row that
    remainder held; below the first row from ``static`` (w = 0) in w^2 (a stiffness is even in w)."""
    omega = np.asarray(omega, dtype=float)
    flat = omega.ravel()
    tail = values.shape[1:]
    dashpot = np.asarray(dashpot)
    out = np.empty(flat.shape + tail, dtype=complex)
    exact = np.isin(flat, w)
    out[exact] = values[np.searchsorted(w, flat[exact])]
    other = ~exact
    if np.any(other):
        x = np.log(np.maximum(flat[other], w[0] * 1e-12))
        rest = (values - 1j * w.reshape((-1,) + (1,) * len(tail)) * dashpot).reshape(w.size, -1)
        r = np.stack([np.interp(x, np.log(w), col.real) + 1j * np.interp(x, np.log(w), col.imag)
                      for col in rest.T], axis=-1).reshape((x.size,) + tail)
        r = r + 1j * flat[other].reshape((-1,) + (1,) * len(tail)) * dashpot
        below = flat[other] < w[0]
        t = (flat[other][below] / w[0]).reshape((-1,) + (1,) * len(tail)) ** 2
        r[below] = static + t * (values[0] - static)
        out[other] = r
    return out.reshape(omega.shape + tail)


def passivity_note(w, im_low, scale, path, quantity, what, unit="") -> str | None:
    """The passivity rule of a table: ``im_low`` the smallest eigenvalue of its Im part per row (Im K of
    a point), ``scale`` its size; a passive port takes energy (e^{i w t}), im_low >= 0. Refused when most
    rows with a clear sign (|im_low| > 1e-3 scale) are negative (the other sign convention); a note (for
    the warning) when some are, as noise does where the Im part is small; None when none are."""
    clear = np.abs(im_low) > 1e-3 * scale
    bad = clear & (im_low < 0)
    if not np.any(bad):
        return None
    i = int(np.argmax(bad))
    where = f"{quantity} = {im_low[i]:.4g}{unit} < 0 at omega = {w[i]:g} rad/s ({int(bad.sum())} of {w.size} rows)"
    if bad.sum() > 0.5 * clear.sum():
        raise ParameterError(f"{path}: {what} is not passive: {where}; a passive port has {quantity} >= 0 (check "
                             "the sign convention: e^{+i omega t}, the forces acting on the rail)")
    return f"the table is not passive everywhere: {where}, as noise does where it is small; the fit is made passive"


def extrapolated_static(w, values):
    """The static value from the two lowest rows, in w^2 (a stiffness is even in w for real data)."""
    return (values[0] * w[1] ** 2 - values[1] * w[0] ** 2) / (w[1] ** 2 - w[0] ** 2)
