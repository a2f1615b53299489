"""The real partial-fraction basis of the fits (the coefficient convention).

``poles`` holds one entry per real pole and one per conjugate pair (the
member with Im > 0); the real coefficient vector ``c`` has one entry per real
pole and two per pair, H(s) = Phi(s) c with Phi = [1/(s-a)] or
[1/(s-a) + 1/(s-a*), i/(s-a) - i/(s-a*)]; the complex residue of a pair's
upper pole is c1 + i c2. A p x p response has one such vector per entry.
"""
from __future__ import annotations

import numpy as np

__all__ = ["real_basis", "n_coefficients", "expand", "canonical", "initial_poles", "clamp_stability"]


def real_basis(s, poles) -> np.ndarray:
    """Partial-fraction basis Phi(s), shape (len(s), n_coef)."""
    s = np.asarray(s, dtype=complex)
    cols = []
    for a in poles:
        if a.imag == 0:
            cols.append(1.0 / (s - a.real))
        else:
            g1 = 1.0 / (s - a)
            g2 = 1.0 / (s - np.conj(a))
            cols.append(g1 + g2)
            cols.append(1j * g1 - 1j * g2)
    return np.stack(cols, axis=1) if cols else np.zeros((s.size, 0), dtype=complex)


def n_coefficients(poles) -> int:
    """Length of the real coefficient vector of ``poles``."""
    return sum(1 if a.imag == 0 else 2 for a in poles)


def expand(poles, c):
    """Complex poles and residues, all of them (pairs expanded). ``c`` of
    shape (n_coef,) gives residues (n,), of shape (n_coef, m) residues (n, m)."""
    c = np.asarray(c, dtype=float)
    P, R = [], []
    i = 0
    for a in poles:
        if a.imag == 0:
            P.append(complex(a.real))
            R.append(c[i] + 0j)
            i += 1
        else:
            r = c[i] + 1j * c[i + 1]
            P += [complex(a), complex(np.conj(a))]
            R += [r, np.conj(r)]
            i += 2
    return np.array(P), np.array(R, dtype=complex).reshape((len(P),) + c.shape[1:])


def canonical(z, tol=1e-10):
    """Keep real poles and the Im > 0 member of each pair; reflect unstable ones."""
    z = np.asarray(z, dtype=complex)
    z = np.where(z.real > 0, -z.real + 1j * z.imag, z)
    out = []
    for p in z:
        if abs(p.imag) <= tol * abs(p):
            out.append(complex(p.real, 0.0))
        elif p.imag > 0:
            out.append(p)
    return np.array(out)


def initial_poles(order: int, w_lo: float, w_hi: float) -> np.ndarray:
    """Starting poles: complex pairs -w/100 +- i w, log-spaced over [w_lo, w_hi]
    (plus one real pole for odd order), in the scaled variable."""
    n_pairs = order // 2
    w = np.logspace(np.log10(w_lo), np.log10(w_hi), max(n_pairs, 1))[:n_pairs]
    poles = list(-w / 100.0 + 1j * w)
    if order % 2:
        poles.append(complex(-np.sqrt(w_lo * w_hi), 0.0))
    return np.array(poles)




def clamp_stability(poles, margin):
    """Move poles with Re p > -margin |p| onto Re p = -margin |p| (Im kept)."""
    return np.where(poles.real > -margin * np.abs(poles), -margin * np.abs(poles) + 1j * poles.imag, poles)
