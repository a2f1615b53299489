"""Use the Timoshenko boundary as a port in your own time loop.

A mass m on a contact spring k_c rests on the infinite rail on its Winkler bed
(Eq. 77 data). The rail is an admittance port (force in, displacement out)
with the default fit (vector fitting, passive, K_fit(0) = K(0)); with the
paper's fit the static stiffness K_fit(0) would be negative and the coupled
wheel would drift away (``paper=True`` shows it). The wheel is hit by a short force pulse; the rail
port is advanced step by step with the force in the contact spring. The same
system is solved exactly (inverse FFT) for comparison: the coupled admittance
is m s^2 w_m = F - k_c (w_m - w), and k_c (w_m - w) = K w at the rail.

    python examples/timoshenko_port.py
"""
from __future__ import annotations

import numpy as np

from infinite_beam import (
    TimoshenkoBoundary,
    fit_paper,
    fit_stiffness,
    inverse_response,
    rectangular_pulse,
    relative_l2_error,
    stiffness_laplace,
    uic60,
)


def main(show_plot: bool = False, *, h: float = 1e-6, t_end: float = 0.01, paper: bool = False) -> dict:
    beam = uic60()  # 60E1 rail on its Winkler bed, Eq. (77)
    k = 0.0  # no discrete support at the port
    m, k_c = 600.0, 1.2e9  # wheel mass [kg], contact stiffness [N/m]
    fit = fit_paper(beam, order=8) if paper else fit_stiffness(beam, order=12)
    order = fit.order
    rail = TimoshenkoBoundary(fit, h=h, causality="admittance", spring=k)
    load = rectangular_pulse(100.0, 1e-4)  # 100 N s over 0.1 ms on the wheel
    n = int(round(t_end / h))
    # wheel: exact discretisation of m x'' = F - k_c (x - w_rail), with the
    # rail displacement lagged by one step (explicit coupling); h << period
    x = v = 0.0
    w_rail = 0.0
    wr = np.zeros(n + 1)
    for i in range(n):
        F = float(load(np.array([(i + 0.5) * h]))[0])
        Fc = k_c * (x - w_rail)  # contact force on the rail
        a = (F - Fc) / m
        v += a * h
        x += v * h
        w_rail, _ = rail.step(Fc)
        wr[i + 1] = w_rail

    # exact: the rail sees K_eff = [K (m s^2 + k_c) + k_c m s^2] / k_c with
    # K = k + K_F; with the exact K_F (yardstick) and with the fitted one (to
    # separate the coupling error from the fit error)
    def K_eff(K_rail):
        def f(s):
            K = k + K_rail(s)
            return (K * (m * s**2 + k_c) + k_c * m * s**2) / k_c
        return f

    kw = dict(t_end=t_end, dt=h, c_inf=fit.c_inf * m / k_c, alpha=3.0)
    ref = inverse_response(K_eff(lambda s: stiffness_laplace(beam, s)), load, **kw)
    ref_fit = inverse_response(K_eff(fit.stiffness_laplace), load, **kw)
    err = relative_l2_error(wr, ref.w)
    err_coupling = relative_l2_error(wr, ref_fit.w)
    print(f"rail displacement under the wheel, M = {order}, h = {h:g} s: relative L2 error "
          f"{err:.3e} against the exact response, {err_coupling:.3e} against the exact "
          f"response of the fitted rail (coupling error alone)")
    if show_plot:  # pragma: no cover
        import matplotlib.pyplot as plt

        plt.plot(ref.t * 1e3, ref.w * 1e6, "k", label="exact")
        plt.plot(ref.t * 1e3, wr * 1e6, "--", label=f"stepped, M = {order}")
        plt.xlabel("t [ms]")
        plt.ylabel("rail displacement [µm]")
        plt.legend()
        plt.show()
    return {"error": err, "coupling_error": err_coupling, "t": ref.t, "w": wr, "w_exact": ref.w}


if __name__ == "__main__":
    main()
