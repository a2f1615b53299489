"""Fractional derivatives of Riemann-Liouville type with lower terminal 0,
plain (s^nu) or tempered ((s + a)^nu).

The time stepping of the Euler-Bernoulli asymptote K_inf = c s^nu (nu = 3/2 force, 1/2 moment),
Eqs. (66)-(76). On a uniform step h, with zero history before t = 0,

    D^nu w(t_n) ~ h^-nu sum_{j=0}^{n} omega_j w_{n-j}  (+ a starting correction),

a convolution quadrature (Lubich) whose weights omega_j are the Taylor
coefficients of a generating function:

* ``scheme="gl"``   Gruenwald-Letnikov, (1 - z)^nu: first order;
* ``scheme="bdf2"`` BDF2, ((3 - 4z + z^2)/2)^nu: second order. A starting
  correction (one extra weight on w_1) makes it exact for w = t^gamma:
  gamma = 1 restores order 2 up to t = 0 for smooth data with w'(0) != 0;
  gamma = nu removes the error of the t^nu start of a response to a load
  that jumps at t = 0.

Weights come from stable recurrences (GL: omega_j = omega_{j-1}(1 - (nu+1)/j);
BDF2: the product of the binomial series of (1 - z)^nu and (1 - z/3)^nu, the
second truncated where 3^-k < 1e-19), never from dense matrices.

History. ``history="full"`` keeps every past value and sums exactly (cost
O(n) per step, memory O(n)). ``history="fast"`` keeps the last n0 = 32 values
and a sum of exponentials for the rest (fixed memory, streaming; one dot
product per step, and every 32 steps the oldest 32 values are folded into
the exponentials by one matrix-vector product): both weight
sequences have the exact representation

    omega_j = -(sin(pi nu)/pi) int_0^Y g(y) e^{-j y} dy,
    g = (e^y - 1)^nu (GL, Y = inf),  g = (e^y - 1)^nu ((3 - e^y)/2)^nu (BDF2, Y = ln 3),

and the trapezoidal rule in u = ln y gives omega_j ~ sum_l a_l r_l^j with
r_l = exp(-e^{u_l}), uniformly in relative terms for n0 <= j <= 1e12 (set by
the tolerance, default 1e-8; the number of terms follows from it). Each term
is one recursive state S_l(n) = sum_{j>=n0} r_l^j w_{n-j},
S_l(n+1) = r_l S_l(n) + r_l^n0 w_{n+1-n0}.
"""
from __future__ import annotations

import math

import numpy as np
from scipy.special import gamma

from .checks import check_history_tol, check_real
from .exceptions import InputError, ParameterError

__all__ = ["SCHEMES", "HISTORIES", "cq_weights", "soe_weights", "FractionalDerivative"]

SCHEMES = ("bdf2", "gl")
HISTORIES = ("full", "fast")
N_LOCAL = 32  # exact local window of the fast history
N_BATCH = 32  # values folded into the exponentials together
J_CAP = 1e12  # the fast history's sum of exponentials is valid up to this many steps


def _check_scheme(scheme):
    if scheme not in SCHEMES:
        raise ParameterError(f"scheme must be one of {SCHEMES}; received {scheme!r}")
    return scheme


def cq_weights(nu: float, n: int, scheme: str = "bdf2") -> np.ndarray:
    """First ``n`` convolution-quadrature weights omega_0 .. omega_{n-1} of D^nu.

    Parameters
    ----------
    nu : float
        Order, 0 < nu < 2.
    n : int
        Number of weights.
    scheme : {"bdf2", "gl"}

    Returns
    -------
    omega : ndarray, shape (n,)
        Weights for h = 1 (scale by h^-nu).
    """
    _check_scheme(scheme)
    j = np.arange(1, max(n, 1))
    a = np.cumprod(np.concatenate([[1.0], 1.0 - (nu + 1.0) / j]))[:n]  # (1 - z)^nu
    if scheme == "gl":
        return a
    # ((3 - 4z + z^2)/2)^nu = (3/2)^nu (1 - z)^nu (1 - z/3)^nu
    kmax = 40  # 3^-40 ~ 1e-19
    k = np.arange(1, kmax + 1)
    b = np.cumprod(np.concatenate([[1.0], (1.0 - (nu + 1.0) / k) / 3.0]))  # (1 - z/3)^nu
    out = np.zeros(n)
    for i in range(min(kmax + 1, n)):
        out[i:] += b[i] * a[: n - i]
    return out * 1.5**nu


def soe_weights(nu: float, scheme: str = "bdf2", tol: float = 1e-8, n0: int = N_LOCAL):
    """Sum-of-exponentials approximation omega_j ~ sum_l amp_l rate_l^j, j >= n0.

    Returns
    -------
    amp, rate : ndarray, shape (L,)
        Amplitudes and rates (0 < rate < 1); L grows like log(J_CAP) / log(1/tol).
    """
    _check_scheme(scheme)
    kappa = -math.sin(math.pi * nu) / math.pi
    # step of the trapezoidal rule in u: error ~ exp(-pi^2 / delta)
    delta = math.pi**2 / (math.log(1.0 / tol) + 9.0)  # calibrated: max error <= 0.15 tol
    # lower end: the missing part int_0^y_min is < tol relative for j <= J_CAP
    y_min = (0.1 * tol) ** (1.0 / (nu + 1.0)) / J_CAP
    if scheme == "gl":
        y_max = (math.log(1.0 / tol) + 40.0) / (n0 - nu)
    else:
        y_max = math.log(3.0)
    u = np.arange(math.log(y_min), math.log(y_max), delta)
    y = np.exp(u)
    g = np.expm1(y) ** nu
    if scheme == "bdf2":
        g = g * np.clip((3.0 - np.exp(y)) / 2.0, 0.0, None) ** nu
    amp = kappa * delta * y * g
    rate = np.exp(-y)
    keep = amp != 0
    return amp[keep], rate[keep]


class FractionalDerivative:
    """Streaming D^nu of a sampled signal w_0 = 0, w_1, w_2, ... (step h).

    Use ``implicit_coefficient()`` and ``history_term()`` to form
    D^nu w(t_n) = implicit_coefficient() * w_n + history_term() before w_n is
    known, then ``push(w_n)``.

    Parameters
    ----------
    nu : float
        Order [-], in (0, 2).
    h : float
        Step [s], > 0.
    scheme : {"bdf2", "gl"}
    history : {"full", "fast"}
    tol : float
        Relative tolerance of the fast history's weights, in (0, 1e-2].
    correction : None, "linear" or float
        Starting correction (Lubich): one extra weight on w_1 makes the
        quadrature exact for w = t^gamma, gamma = 1 for "linear" (smooth
        prescribed data with w(0) = 0) or the given exponent (e.g. gamma = nu,
        the start of the response to a load that jumps at t = 0). Computed
        alongside by a second operator on the sequence t_j^gamma, so it works
        with either history. ``True`` means "linear"; ``None``/``False`` none.
    shift : float
        a >= 0 [1/s]: the tempered derivative (s + a)^nu instead of s^nu,
        i.e. e^{-at} D^nu (e^{at} w). Its quadrature is the modulated one,
        omega_j e^{-a j h} (the same order as the scheme; the sum of
        exponentials keeps its form with rates r_l e^{-a h}); the starting
        correction is then exact for w = t^gamma e^{-at}.
    """

    def __init__(self, nu: float, h: float, *, scheme: str = "bdf2", history: str = "full",
                 tol: float = 1e-8, correction=None, shift: float = 0.0):
        self.nu = check_real("fractional order nu", nu, "-", low=0.0, high=2.0, low_open=True, high_open=True)
        self.h = check_real("time step h", h, "s", low=0.0, low_open=True, error=InputError)
        self.scheme = _check_scheme(scheme)
        if history not in HISTORIES:
            raise ParameterError(f"history must be one of {HISTORIES}; received {history!r}")
        self.history = history
        self.tol = check_history_tol(tol)
        if correction is True or correction == "linear":
            correction = 1.0
        if correction is False:
            correction = None
        if correction is not None:
            correction = check_real("correction exponent gamma", correction, "-", low=0.0, low_open=True)
        self.correction = correction
        self.shift = check_real("tempering shift a", shift, "1/s", low=0.0)
        self._rho = math.exp(-self.shift * self.h)
        self.scale = self.h ** (-self.nu)
        self._w_local = self._cq(N_LOCAL)
        self._shadow = None
        if correction is not None:
            self._shadow = FractionalDerivative(self.nu, self.h, scheme=scheme, history=history, tol=tol,
                                                correction=None)
            self._exact_coef = gamma(correction + 1.0) / gamma(correction + 1.0 - self.nu)
        if history == "fast":
            self._amp, self._rate = soe_weights(self.nu, scheme, self.tol)
            self._rate = self._rate * self._rho
            L, n0, B = self._amp.size, N_LOCAL, N_BATCH
            W = n0 + B
            om = self._cq(W)
            # state z = [buf (W), S (L)]: buf holds the last n0 + delta values
            # (oldest first), S the older ones folded into exponentials at the
            # last batch time. History term after delta pushes: C[delta] . z
            C = np.zeros((B, W + L))
            for d in range(B):
                i = np.arange(n0 + d)
                C[d, i] = om[n0 + d - i]
                C[d, W:] = self._amp * self._rate ** (d + 1)
            self._C = C
            self._buf = np.empty(C.shape[1])  # the products of the history sum (scratch)
            # every B pushes: S <- r^B S + E buf[:B], E[l, i] = r_l^(n0 + B - 1 - i)
            self._rB = self._rate**B
            self._E = self._rate[:, None] ** (n0 + B - 1 - np.arange(B))[None, :]
            self._W, self._L = W, L
        else:
            self._weights = self._cq(1024)
        self.reset()

    def _cq(self, n):
        """The first n weights (h = 1), tempered by rho^j if shift > 0."""
        w = cq_weights(self.nu, n, self.scheme)
        return w * self._rho ** np.arange(n) if self.shift > 0 else w

    def export(self) -> dict:
        """The fast history's data for the C export (``fmu.native``): the term
        count L, h^-nu, the first weight, the history rows Cm (N_BATCH x (W + L)),
        the folding E (L x N_BATCH) and r^N_BATCH; W = N_LOCAL + N_BATCH values;
        and, with a starting correction, its exponent, exact coefficient, rho
        and h^gamma with the shadow operator's export."""
        if self.history != "fast":
            raise ParameterError("only the fast history has a fixed-size export (history='fast')")
        out = {"L": self._L, "W": self._W, "scale": float(self.scale), "w0": float(self._w_local[0]),
               "Cm": self._C.copy(), "E": self._E.copy(), "rB": self._rB.copy(), "correction": None}
        if self.correction is not None:
            out["correction"] = {"gamma": float(self.correction), "exact_coef": float(self._exact_coef),
                                 "rho": float(self._rho), "h_gamma": float(self.h ** self.correction),
                                 "shadow": self._shadow.export()}
        return out

    # ------------------------------------------------------------------ state
    def reset(self) -> None:
        self.n = 0  # number of values pushed after w_0 = 0
        if self.history == "fast":
            self._z = np.zeros(self._W + self._L)
            self._delta = 0
        else:
            self._w = np.zeros(1024)  # w[k] = w_k, w[0] = 0
        self._w1 = 0.0
        self._c_cache = (-1, 0.0)
        if self._shadow is not None:
            self._shadow.reset()

    @property
    def memory_bytes(self) -> int:
        """Bytes held by the history (arrays only, the correction's included)."""
        if self.history == "fast":
            own = self._z.nbytes + self._C.nbytes + self._E.nbytes + self._rB.nbytes + self._buf.nbytes
        else:
            own = self._w.nbytes + self._weights.nbytes
        return own + (self._shadow.memory_bytes if self._shadow is not None else 0)

    def get_state(self) -> dict:
        st = {"n": self.n, "w1": self._w1, "history": self.history, "h": self.h, "scheme": self.scheme,
              "nu": self.nu, "correction": self.correction, "shift": self.shift,
              "shadow": self._shadow.get_state() if self._shadow is not None else None}
        if self.history == "fast":
            st["z"] = self._z.copy()
            st["delta"] = self._delta
        else:
            st["w"] = self._w[: self.n + 1].copy()
        return st

    def set_state(self, st: dict) -> None:
        try:
            same = (st["history"] == self.history and st["h"] == self.h and st["scheme"] == self.scheme
                    and st["nu"] == self.nu and st["correction"] == self.correction
                    and st.get("shift", 0.0) == self.shift)
        except (KeyError, TypeError):
            raise InputError("not a fractional-derivative state") from None
        if not same:
            raise InputError("state belongs to another history mode, step, scheme, order or shift")
        n = int(st["n"])
        if self.history == "fast":
            z = np.array(st["z"], dtype=float)
            if z.shape != self._z.shape or not 0 <= int(st["delta"]) < N_BATCH:
                raise InputError("fast-history state has the wrong size")
            self._z = z
            self._delta = int(st["delta"])
        else:
            w = np.array(st["w"], dtype=float)
            if w.shape != (n + 1,):
                raise InputError("full-history state has the wrong size")
            cap = max(1024, 1 << int(np.ceil(np.log2(n + 2))))
            self._w = np.zeros(cap)
            self._w[: n + 1] = w
            self._ensure_weights(n + 2)
        if self._shadow is not None:
            self._shadow.set_state(st["shadow"])
        self.n = n
        self._w1 = float(st["w1"])
        self._c_cache = (-1, 0.0)

    # -------------------------------------------------------------- weights
    def _ensure_weights(self, m):
        if self._weights.size < m:
            self._weights = self._cq(max(m, 2 * self._weights.size))

    def _correction_coefficient(self, n):
        """c_n: D^nu t^gamma (t_n) = CQ(t^gamma)(t_n) + c_n t_1^gamma exactly."""
        if self._c_cache[0] != n:
            g = self.correction
            t_n = n * self.h
            exact = self._exact_coef * t_n ** (g - self.nu)
            cq = self._shadow.value(t_n**g)
            # tempered: exact for t^g e^{-at}, whose modulated quadrature is
            # e^{-a t_n} CQ(t^g): the coefficient of w_1 gains rho^(n - 1)
            self._c_cache = (n, (exact - cq) / self.h**g * self._rho ** (n - 1))
        return self._c_cache[1]

    # ---------------------------------------------------------------- stepping
    def implicit_coefficient(self) -> float:
        """Coefficient of the unknown w_n in D^nu w(t_n), n = self.n + 1."""
        a = self.scale * self._w_local[0]
        if self.correction is not None and self.n == 0:
            a += self._correction_coefficient(1)  # c_1 multiplies w_1 itself
        return a

    def history_term(self) -> float:
        """The part of D^nu w(t_n), n = self.n + 1, that does not involve w_n."""
        n = self.n + 1
        if self.history == "full":
            self._ensure_weights(n + 1)
            hist = float(np.dot(self._weights[1:n], self._w[n - 1:0:-1])) if n > 1 else 0.0
        else:
            # values before t_1 are zero, and so is S until the first batch
            # summed left to right (cumsum is sequential): the native FMU's C loop, bit for bit,
            # whatever BLAS numpy uses (the sum cancels to ~3e4 of its terms, so order shows at 1e-11)
            buf = self._buf
            np.multiply(self._C[self._delta], self._z, out=buf)
            hist = float(np.add.accumulate(buf, out=buf)[-1])
        out = self.scale * hist
        if self.correction is not None and n >= 2:
            out += self._correction_coefficient(n) * self._w1
        return out

    def push(self, w_n: float) -> None:
        """Record w_n (n = self.n + 1) and advance."""
        n = self.n + 1
        if self.history == "full":
            if n >= self._w.size:
                self._w = np.concatenate([self._w, np.zeros(self._w.size)])
            self._w[n] = w_n
        else:
            z, d = self._z, self._delta
            z[N_LOCAL + d] = w_n
            d += 1
            if d == N_BATCH:  # fold the B oldest values into the exponentials
                W = self._W
                S = z[W:]
                S *= self._rB
                S += np.cumsum(self._E * z[:N_BATCH], axis=1)[:, -1]  # (sequential, as above)
                z[:N_LOCAL] = z[N_BATCH:N_BATCH + N_LOCAL]
                z[N_LOCAL:W] = 0.0
                d = 0
            self._delta = d
        if n == 1:
            self._w1 = w_n
        if self._shadow is not None:
            self._shadow.push((n * self.h) ** self.correction)
        self.n = n

    def value(self, w_n: float) -> float:
        """D^nu w(t_n) for the next w_n (does not advance)."""
        return self.implicit_coefficient() * w_n + self.history_term()
