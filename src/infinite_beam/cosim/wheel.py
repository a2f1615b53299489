"""A wheel on a contact spring coupled to the rail port, three ways.

The coupling partner of the examples and tests. The wheel: mass m [kg] on a linear
contact spring k_c [N/m] (no loss of contact), excited by a prescribed force
pulse on the wheel (F_impulse [N s] over F_duration [s]) and/or a harmonic
irregularity z = z_amp sin(z_omega t) [m] between wheel and rail:

    m x'' = F_ext(t) - F_c,    F_c = k_c (x - w_rail - z),

and F_c loads the rail port (admittance: F = F_c in, w_rail out).

* ``WheelContact``: the wheel alone, as the wheel FMU steps it (exact
  discretisation, w_rail held over the communication step, F_ext averaged
  over the step, z at the step midpoint).
* ``monolithic``: wheel + rail boundary as one linear system, stepped exactly
  (the library's reference for the co-simulation error).
* ``exact_coupled``: the exact yardstick of the coupled system for the force
  excitation, w_rail = F_ext^ / K_eff with K_eff = [(k + K)(m s^2 + k_c) +
  k_c m s^2] / k_c and the exact K.

The two FMUs coupled by a master (a plain fmpy loop; libcosim) are examples,
``cosim.masters``.
"""
from __future__ import annotations

import numpy as np

from ..checks import check_real
from ..exceptions import InputError, ParameterError
from ..fmu.component import Parameter
from ..stepping import discretize

__all__ = ["WheelContact", "WheelModel", "WHEEL_PARAMETERS", "monolithic", "exact_coupled"]

#: name -> the wheel's parameters (``fmu.component.Parameter``)
WHEEL_PARAMETERS = {
    "m": Parameter("Real", 600.0, "kg", "wheel mass", dict(low=0.0, low_open=True)),
    "k_c": Parameter("Real", 1.2e9, "N/m", "contact spring stiffness", dict(low=0.0, low_open=True)),
    "F_impulse": Parameter("Real", 100.0, "N s", "force pulse on the wheel: impulse", dict()),
    "F_duration": Parameter("Real", 1e-4, "s", "force pulse on the wheel: duration", dict(low=0.0, low_open=True)),
    "z_amp": Parameter("Real", 0.0, "m", "harmonic irregularity amplitude", dict()),
    "z_omega": Parameter("Real", 1000.0, "rad/s", "harmonic irregularity angular frequency", dict(low=0.0)),
}


class WheelContact:
    """The wheel on its contact spring, stepped with the rail displacement held."""

    def __init__(self, **params):
        p = {k: v.default for k, v in WHEEL_PARAMETERS.items()}
        unknown = set(params) - set(p)
        if unknown:
            raise InputError(f"unknown wheel parameter(s) {sorted(unknown)}")
        p.update(params)
        for name, spec in WHEEL_PARAMETERS.items():
            p[name] = check_real(f"{name} ({spec.description})", p[name], spec.unit, **spec.range)
        self.p = p
        self._A = np.array([[0.0, 1.0], [-p["k_c"] / p["m"], 0.0]])
        self._B = np.array([0.0, 1.0 / p["m"]])
        self._disc = {}
        self.reset()

    def reset(self):
        self.z = np.zeros(2)  # [x, x']
        self.t = 0.0
        self.F_contact = 0.0

    def force(self, t0, t1=None):
        """F_ext [N]: the rectangular pulse at t0, or its mean over [t0, t1]
        (so that a step longer than the pulse still carries its impulse)."""
        p = self.p
        F0, T = p["F_impulse"] / p["F_duration"], p["F_duration"]
        if t1 is None:
            return F0 if 0.0 <= t0 < T else 0.0
        return F0 * max(0.0, min(t1, T) - max(t0, 0.0)) / (t1 - t0)

    def irregularity(self, t):
        """z(t) [m]."""
        return self.p["z_amp"] * np.sin(self.p["z_omega"] * t)

    def step(self, dt: float, w_rail: float) -> float:
        """Advance by dt [s] with the rail displacement w_rail [m] held; returns F_c [N]."""
        dt = check_real("communication step size dt", dt, "s", low=0.0, low_open=True, error=InputError)
        w_rail = check_real("input w_rail", w_rail, "m", error=InputError)
        d = self._disc.get(dt)
        if d is None:
            d = self._disc[dt] = discretize(self._A, self._B, dt)
        tm = self.t + 0.5 * dt
        u = self.force(self.t, self.t + dt) + self.p["k_c"] * (w_rail + self.irregularity(tm))
        self.z = d.Phi @ self.z + d.G0[:, 0] * u
        self.t += dt
        self.F_contact = self.p["k_c"] * (self.z[0] - w_rail - self.irregularity(self.t))
        return self.F_contact


class WheelModel:
    """The wheel FMU's component (``fmu.component``): a ``WheelContact`` with its
    rail input. Input w_rail [m]; outputs F_contact [N] (the force on the rail),
    x [m], x_dot [m/s]. Any communication step (the wheel is stepped exactly for
    the step given)."""

    EXPERIMENT = (0.0, 0.01, 1e-6)
    description = "Wheel mass on a linear contact spring, excited by a force pulse and/or an irregularity"
    INPUTS = {"w_rail": ("m", "rail displacement under the wheel")}
    OUTPUTS = {"F_contact": ("N", "contact force on the rail"), "x": ("m", "wheel displacement"),
               "x_dot": ("m/s", "wheel velocity")}

    def __init__(self):
        self.params = {k: v.default for k, v in WHEEL_PARAMETERS.items()}
        self.inputs = {"w_rail": 0.0}
        self.wheel = None

    def parameter_table(self) -> dict:
        return WHEEL_PARAMETERS

    def input_table(self) -> dict:
        return self.INPUTS

    def output_table(self) -> dict:
        return self.OUTPUTS

    @property
    def outputs(self) -> dict:
        w = self.wheel
        if w is None:
            return dict.fromkeys(self.OUTPUTS, 0.0)
        return {"F_contact": float(w.F_contact), "x": float(w.z[0]), "x_dot": float(w.z[1])}

    def set_parameter(self, name, value) -> None:
        if name not in WHEEL_PARAMETERS:
            raise ParameterError(f"unknown parameter {name!r}")
        if self.wheel is not None and value != self.params[name]:
            spec = WHEEL_PARAMETERS[name]
            raise ParameterError(f"parameter {name} ({spec.description}) [{spec.unit}] is fixed after "
                                 f"initialisation (value {self.params[name]!r}); received {value!r}")
        self.params[name] = value

    def initialize(self, start_time: float = 0.0) -> None:
        self.wheel = None
        self.wheel = WheelContact(**self.params)

    def do_step(self, t: float, dt: float) -> None:
        if self.wheel is None:
            raise InputError("the wheel is not initialised (parameters were rejected)")
        self.wheel.step(dt, self.inputs["w_rail"])

    def get_state(self) -> dict:
        w = self.wheel
        return {"params": dict(self.params), "ready": w is not None, "w_rail": float(self.inputs["w_rail"]),
                **({"z": w.z.tolist(), "t": w.t, "F_contact": w.F_contact} if w is not None else {})}

    def set_state(self, state: dict) -> None:
        """Restore ``get_state``; a state that is not one of this wheel raises InputError and changes nothing."""
        try:
            if state.get("params") != self.params or bool(state.get("ready")) != (self.wheel is not None):
                raise ValueError("the state belongs to an instance with other parameters or another mode")
            values = [float(state["w_rail"])]
            if self.wheel is not None:
                z = [float(v) for v in state["z"]]
                values += [*z, float(state["t"]), float(state["F_contact"])]
                if len(z) != 2:
                    raise ValueError("not a wheel state")
            if not all(np.isfinite(values)):
                raise ValueError("a state value is not finite")
        except (AttributeError, KeyError, TypeError, ValueError) as exc:
            raise InputError(f"not a state of this wheel: {exc}") from None
        self.inputs["w_rail"] = values[0]
        if self.wheel is not None:
            self.wheel.z, self.wheel.t, self.wheel.F_contact = np.array(values[1:3]), values[3], values[4]


def monolithic(fit, *, spring: float = 0.0, t_end: float, h: float, **wheel) -> tuple:
    """Wheel + Timoshenko rail boundary (rational fit ``fit``) as one linear
    system, stepped exactly with step h [s]; the excitation is held at the
    midpoint of each step. Returns (t, w_rail, F_contact)."""
    from ..realization import StateSpace

    wc = WheelContact(**wheel)
    p = wc.p
    ss = StateSpace.from_pole_residue(*fit.pole_residue) if fit.pole_residue is not None else \
        StateSpace.from_rational(fit.P, fit.Q)
    n = ss.order
    d, kc, m = fit.c_inf, p["k_c"], p["m"]
    # state [x, x', w, xi]; inputs [F_ext, z]
    A = np.zeros((n + 3, n + 3))
    A[0, 1] = 1.0
    A[1, 0], A[1, 2] = -kc / m, kc / m
    A[2, 0], A[2, 2] = kc / d, -(kc + spring) / d
    A[2, 3:] = -ss.C[0] / d
    A[3:, 2] = ss.B[:, 0]
    A[3:, 3:] = ss.A
    B = np.zeros((n + 3, 2))
    B[1, 0], B[1, 1] = 1.0 / m, kc / m
    B[2, 1] = -kc / d
    disc = discretize(A, B, h)
    N = int(round(t_end / h))
    z = np.zeros(n + 3)
    w = np.zeros(N + 1)
    Fc = np.zeros(N + 1)
    for i in range(N):
        tm = (i + 0.5) * h
        u = np.array([wc.force(i * h, (i + 1) * h), wc.irregularity(tm)])
        z = disc.Phi @ z + disc.G0 @ u
        w[i + 1] = z[2]
        Fc[i + 1] = kc * (z[0] - z[2] - wc.irregularity((i + 1) * h))
    return h * np.arange(N + 1), w, Fc


def exact_coupled(beam, *, spring: float = 0.0, t_end: float, dt: float, **wheel):
    """Exact rail displacement under the wheel for the force excitation
    (z_amp = 0), from the exact stiffness: w = F_ext^ / K_eff."""
    from ..reference.loads import rectangular_pulse
    from ..stiffness import asymptotic_coefficient, stiffness_laplace
    from ..reference.yardstick import inverse_response

    wc = WheelContact(**wheel)
    p = wc.p
    if p["z_amp"] != 0:
        raise InputError("exact_coupled covers the force excitation only (z_amp = 0)")
    m, kc = p["m"], p["k_c"]

    def K_eff(s):
        K = spring + stiffness_laplace(beam, s)
        return (K * (m * s**2 + kc) + kc * m * s**2) / kc

    load = rectangular_pulse(p["F_impulse"], p["F_duration"])
    return inverse_response(K_eff, load, t_end=t_end, dt=dt, c_inf=asymptotic_coefficient(beam) * m / kc,
                            alpha=3.0)
