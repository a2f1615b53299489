"""The vehicle and the track section as co-simulation components
(docs/cosimulation.md): what the vehicle FMU and the track FMU step. The two
ends are the end FMUs (impedance, ``fmu.end_port``).

A standard co-simulation master (fmpy's SSP runner, libcosim's fixed-step
algorithm) is a Jacobi scheme: at each communication point it reads every
output, sets every input, then steps every FMU over the same step h; what one
FMU sends reaches the others one step later. With ``coupling = 1``
(implicit, the default) the components exchange predictors that absorb that
delay exactly, so the co-simulation takes the monolithic solver's steps
(``vehicle_track.simulate``):

* an end FMU commits at t_n the displacement it was sent, q_{n-1}, and
  sends the **lagged super-element**: its force at t_{n+1} is
  K q_{n+1} + KL q_n + f_lag (``EndBoundary.lagged_super_element``);
* the vehicle is one step behind (at t_n it has taken the step to t_{n-1}
  with the contact forces it was sent) and sends the two-step predictor of
  its wheels, z_{n+1} = z00 - G1 F_n - G0 F_{n+1};
* the track section is on time: at t_n it has both predictors, solves the
  step to t_{n+1} (rail, ends, Hertz contacts and the vehicle's wheels)
  implicitly and sends F_{n+1} and its end displacements.

With ``coupling = 2`` (explicit, plain exchange of the physical port
variables: the wheel displacements, the contact forces, the end forces)
the delay is not compensated: that is the classical explicit coupling the
implicit one is compared with (the track's 3 and 4 make one of its two
interfaces explicit). Either way the communication step must equal
the internal step h.

The power-bond coupling (vehicle ``coupling = 3``, track ``coupling = 5``;
``cosim.ecco``) is for a variable-step master, libcosim's ECCO: the contacts
are force-velocity power bonds (the vehicle sends its wheels' displacements and
velocities, the track its contact forces), the absorbing ends are inside the
track (an explicit end interface diverges at every step above 2e-6 s:
docs/cosimulation.md), and any communication step is taken: the vehicle steps
by it (its Newmark matrices made for each step size), the track on its own
grid of h with the wheels extrapolated by their velocities from the
communication point.
"""
from __future__ import annotations

import numpy as np

from ..beam import uic60
from ..checks import check_real
from ..exceptions import InputError, ParameterError
from ..fmu.component import Parameter
from ..fmu.parameters import TIME_TOL, internal_steps, validated
from ..track.supports import DiscreteSupports
from ..track.section import TrackSection
from ..vehicle_track.vehicles import Bogie, Wheel
from ..vehicle_track.solver import VehicleIntegrator, hertz_forces, rail_response
from ..vehicle_track.irregularities import dipped_joint, dipped_joint_angle
from ..vehicle_track.settings import IRREGULARITIES, fmu_choice, fmu_parameter

__all__ = ["VehicleModel", "TrackModel", "END_OUTPUTS"]

_POS = dict(low=0.0, low_open=True)
_NONNEG = dict(low=0.0)
_S = fmu_parameter
_STEP = _S("run.dt", description="internal step h = the communication step")
_COUPLING = Parameter("Integer", 1, "-", "coupling: 1 implicit (lag-compensated predictors), 2 explicit (plain), "
                                          "3 power bonds (any communication step: ECCO)", (1, 2, 3))
_TRACK_COUPLING = Parameter("Integer", 1, "-", "coupling: 1 implicit, 2 explicit, 3 explicit contact and implicit ends, "
                                      "4 implicit contact and explicit ends, 5 power bonds (the contacts, any "
                                      "communication step: ECCO; the absorbing ends inside)", (1, 2, 3, 4, 5))
#: track coupling -> (contact implicit, ends implicit); the vehicle's coupling is 1 iff the contact is implicit
TRACK_COUPLINGS = {1: (True, True), 2: (False, False), 3: (False, True), 4: (True, False), 5: (False, True)}
#: the couplings of the power bonds (cosim.ecco): any communication step, the ends inside the track
VEHICLE_POWER_BOND, TRACK_POWER_BOND = 3, 5
#: the most step sizes a power-bond vehicle keeps the Newmark matrices of
_STEP_CACHE = 64

#: the vehicle FMU's parameters: the case's settings (``vehicle_track.settings``) and the coupling's
VEHICLE_PARAMETERS = {
    "kind": _S("vehicle.kind"),
    **{n: _S(f"vehicle.{n}") for n in ("m_w", "M_b", "J_b", "half_wheelbase", "k_1", "c_1", "W_c", "m", "W")},
    "ramp": _S("run.ramp"),
    "h": _STEP,
    "coupling": _COUPLING,
}
_PAIRS = ("11", "12", "21", "22")
VEHICLE_INPUTS = {"F_1": ("N", "contact force on wheel 1 (leading)"), "F_2": ("N", "contact force on wheel 2")}
VEHICLE_OUTPUTS = {
    **{f"z00_{i}": ("m", f"predictor: wheel {i} two steps ahead without further contact forces") for i in (1, 2)},
    **{f"G0_{ij}": ("m/N", "predictor: wheel displacement per contact force of the same step") for ij in _PAIRS},
    **{f"G1_{ij}": ("m/N", "predictor: wheel displacement per contact force of the step before") for ij in _PAIRS},
    "z_1": ("m", "wheel 1 displacement (implicit coupling: one step behind)"),
    "z_2": ("m", "wheel 2 displacement"),
    "z_b": ("m", "bogie frame bounce"),
    "theta_b": ("rad", "bogie frame pitch (front down positive)"),
    "v_1": ("m/s", "wheel 1 velocity (the power bond's flow)"),
    "v_2": ("m/s", "wheel 2 velocity"),
}
_SIDES = ("left", "right")
END_OUTPUTS = ("K11", "K12", "K21", "K22", "KL11", "KL12", "KL21", "KL22", "F_lag", "M_lag", "F", "M")
#: the track FMU's parameters: the case's settings (``vehicle_track.settings``), the section's
#: placement (length, x0, the wheels) and the coupling's
TRACK_PARAMETERS = {
    "model": _S("rail.model"),
    **{n: _S(f"rail.{n}") for n in ("E", "nu", "I", "A", "rhoA", "kappa")},
    "support": _S("support.kind"),
    **{n: _S(f"support.{n}") for n in ("b", "c", "spacing", "k_p", "c_p", "m_s", "k_b", "c_b")},
    "length": Parameter("Real", 30.0, "m", "section length", _POS),
    "element_size": _S("section.element_size"),
    "h": _STEP,
    "speed": _S("vehicle.speed", range=_NONNEG),  # (a vehicle at rest too)
    "x0": Parameter("Real", 7.25, "m", "the vehicle's reference point at the start time", _NONNEG),
    "n_contacts": Parameter("Integer", 2, "-", "number of wheels", (1, 2)),
    "offset_1": Parameter("Real", Bogie().half_wheelbase, "m", "wheel 1 ahead of the reference point", dict()),
    "offset_2": Parameter("Real", -Bogie().half_wheelbase, "m", "wheel 2 ahead of the reference point", dict()),
    "k_H": _S("vehicle.k_H"),
    "irregularity": _S("irregularity.kind", choices=IRREGULARITIES[:3], default=0),
    "x_irregularity": Parameter("Real", 20.0, "m", "position of the joint / the dip's centre", _NONNEG),
    "angle": _S("irregularity.angle"),
    "ramp_length": _S("irregularity.ramp_length"),
    "depth": _S("irregularity.depth", description="cosine dip: depth", default=1e-3),
    "dip_length": _S("irregularity.length", description="cosine dip: length", default=0.5),
    "coupling": _TRACK_COUPLING,
}
TRACK_INPUTS = {
    **{f"z00_{i}": ("m", f"vehicle predictor z00 of wheel {i}") for i in (1, 2)},
    **{f"G0_{ij}": ("m/N", "vehicle predictor G0") for ij in _PAIRS},
    **{f"G1_{ij}": ("m/N", "vehicle predictor G1") for ij in _PAIRS},
    "z_1": ("m", "wheel 1 displacement (explicit coupling)"), "z_2": ("m", "wheel 2 displacement (explicit)"),
    **{f"{s}_{n}": (u, f"{s} end FMU's {n}") for s in _SIDES for n, u in zip(
        END_OUTPUTS, ("N/m", "N/rad", "N", "N m/rad", "N/m", "N/rad", "N", "N m/rad", "N", "N m", "N", "N m"))},
    "v_1": ("m/s", "wheel 1 velocity (power-bond coupling)"), "v_2": ("m/s", "wheel 2 velocity (power-bond coupling)"),
}
TRACK_OUTPUTS = {
    "F_1": ("N", "contact force, wheel 1"), "F_2": ("N", "contact force, wheel 2"),
    "w_1": ("m", "rail displacement under wheel 1"), "w_2": ("m", "rail displacement under wheel 2"),
    **{f"{s}_{n}": (u, f"{s} end node: {d}") for s in _SIDES for n, u, d in (
        ("w", "m", "displacement"), ("v", "m/s", "velocity"), ("phi", "rad", "rotation"),
        ("phi_dot", "rad/s", "rotation rate"))},
}


class _Component:
    """Parameters, inputs, outputs and the step check of a co-simulation model.
    ``do_step`` raises (InputError, ContactSolveError) before it changes the state."""

    PARAMETERS: dict = {}
    INPUTS: dict = {}
    OUTPUTS: dict = {}
    #: the FMU's default experiment (start, stop, step [s]) and description
    EXPERIMENT = (0.0, 0.5, 5e-5)
    description = ""
    #: the coupling value of the power bonds (any communication step; module docstring)
    POWER_BOND: int | None = None

    def parameter_table(self) -> dict:
        return self.PARAMETERS

    def input_table(self) -> dict:
        return self.INPUTS

    def output_table(self) -> dict:
        return self.OUTPUTS

    def __init__(self):
        self.params = {n: spec[1] for n, spec in self.PARAMETERS.items()}
        self.inputs = {n: 0.0 for n in self.INPUTS}
        self.outputs = {n: 0.0 for n in self.OUTPUTS}
        self.ready = False
        self.t0, self.n = 0.0, 0

    def set_parameter(self, name, value):
        if name not in self.PARAMETERS:
            raise ParameterError(f"unknown parameter {name!r}")
        if self.ready and value != self.params[name]:
            _, _, unit, desc, _ = self.PARAMETERS[name]
            raise ParameterError(f"parameter {name} ({desc}) [{unit}] is fixed after initialisation (value "
                                 f"{self.params[name]!r}); received {value!r}")
        self.params[name] = value

    def initialize(self, start_time: float = 0.0) -> None:
        self.p = validated(self.params, self.PARAMETERS)
        self.h = self.p["h"]
        self.t0, self.n = check_real("start time", start_time, "s"), 0
        self.t_comm = self.t0  # the communication point the next step starts from
        self._build()
        self.ready = True

    @property
    def power_bond(self) -> bool:
        """True when coupled by power bonds (any communication step)."""
        return self.POWER_BOND is not None and self.p["coupling"] == self.POWER_BOND

    def _checked_step(self, t, dt):
        if not self.ready:
            raise InputError("the component is not initialised (parameters were rejected)")
        dt = check_real("communication step size dt", dt, "s", low=0.0, low_open=True, error=InputError)
        if self.power_bond:
            if abs(t - self.t_comm) > TIME_TOL * self.h:
                raise InputError(f"current communication point [s] must continue from {self.t_comm!r}; "
                                 f"received {t!r}")
        elif internal_steps(t, dt, self.h) != 1:
            raise InputError(f"communication step size dt [s] must equal the internal step h = {self.h!r} s "
                             f"(the coupling exchanges once per step); received {dt!r} (the FMU declares "
                             f"canHandleVariableCommunicationStepSize = false)")
        elif abs(t - (self.t0 + self.n * self.h)) > TIME_TOL * self.h:
            raise InputError(f"current communication point [s] must continue from "
                             f"{self.t0 + self.n * self.h!r}; received {t!r}")
        for name, value in self.inputs.items():
            check_real(f"input {name}", value, self.INPUTS[name][0], error=InputError)

    # ------------------------------------------------------------------ state
    def get_state(self) -> dict:
        """The state as plain data: parameters, inputs, outputs and (after initialisation) the model's
        own (``_state``). Any time after instantiation."""
        base = {"params": dict(self.params), "ready": self.ready, "inputs": dict(self.inputs),
                "outputs": dict(self.outputs)}
        return {**base, **self._state()} if self.ready else base

    def set_state(self, st: dict) -> None:
        """Restore ``get_state``; everything is checked before anything changes (InputError)."""
        if not isinstance(st, dict):
            raise InputError("not a state of this component")
        if st.get("params") != self.params:
            raise InputError("the state belongs to an instance with other parameters")
        for key, table in (("inputs", self.INPUTS), ("outputs", self.OUTPUTS)):
            values = st.get(key)
            if not isinstance(values, dict) or set(values) != set(table):
                raise InputError(f"the state's {key} are not those of this component")
            for name, value in values.items():
                check_real(f"state {key[:-1]} {name}", value, table[name][0], error=InputError)
        ready = st.get("ready", True)
        if ready is not self.ready:
            raise InputError("the state was taken " + ("after" if ready else "before") + " initialisation and this "
                             "instance is " + ("not yet" if ready else "already") + " initialised")
        if ready:
            self._restore(st)
        self.inputs.update({k: float(v) for k, v in st["inputs"].items()})
        self.outputs.update({k: float(v) for k, v in st["outputs"].items()})

    def ramp(self, t) -> float:
        T = self.p.get("ramp", 0.0)
        return 1.0 if t >= T else 0.5 * (1.0 - np.cos(np.pi * t / T))


class VehicleModel(_Component):
    """The vehicle of the co-simulation (module docstring)."""

    PARAMETERS, INPUTS, OUTPUTS = VEHICLE_PARAMETERS, VEHICLE_INPUTS, VEHICLE_OUTPUTS
    POWER_BOND = VEHICLE_POWER_BOND
    description = ("Vehicle (two-axle bogie or wheel, per rail) for vehicle-track co-simulation: contact forces in, "
                   "wheel predictors out (docs/cosimulation.md)")

    def _build(self):
        p = self.p
        names = ("m_w", "M_b", "J_b", "half_wheelbase", "k_1", "c_1", "W_c")
        bogie = fmu_choice("vehicle.kind", p["kind"]) == "bogie"
        self.vehicle = Bogie(**{k: p[k] for k in names}) if bogie else Wheel(m=p["m"], W=p["W"])
        self.sys = self.vehicle.system()
        self.integ = VehicleIntegrator(self.sys, self.h)
        self.hold = self.integ.start_static()
        self.n_c = self.sys.n_contacts
        zero = VehicleIntegrator(self.sys, self.h)  # the constant predictor matrices, from rest
        self.G0 = zero.B.T @ zero.G
        cols = []
        for j in range(self.n_c):
            e = np.zeros(self.n_c)
            e[j] = 1.0
            zero.qv = [np.zeros(len(self.sys.names))] * 3
            zero.commit(zero.predict(np.zeros(len(self.sys.names))), e)
            cols.append(-(zero.B.T @ zero.predict(np.zeros(len(self.sys.names)))))
        self.G1 = np.column_stack(cols)
        self.lagging = False  # implicit coupling: behind by one step after the first
        self._steps = {}  # the power bonds' integrators by step size (their Newmark matrices)
        self._outputs()

    def f_ext(self, k: int) -> np.ndarray:
        """The external load at internal step k (the holding force ramps out)."""
        return self.f_at(k * self.h)

    def f_at(self, t: float) -> np.ndarray:
        """The external load at the time t [s] from the start."""
        return self.sys.f + (1.0 - self.ramp(t)) * self.hold

    def _integrator(self, dt: float) -> VehicleIntegrator:
        """The vehicle's Newmark step for the step size dt [s] (the power bonds' any step), its state
        that of ``self.integ``."""
        if dt == self.h:
            return self.integ
        integ = self._steps.get(dt)
        if integ is None:
            if len(self._steps) >= _STEP_CACHE:
                self._steps.clear()
            integ = self._steps[dt] = VehicleIntegrator(self.sys, dt)
        integ.qv = self.integ.qv
        return integ

    def _predict(self):
        """z00: the wheels two steps ahead (one, before the first step) without contact forces."""
        saved = [x.copy() for x in self.integ.qv]
        k = self.n_state
        q0 = self.integ.predict(self.f_ext(k + 1))
        if self.lagging:
            self.integ.commit(q0, np.zeros(self.n_c))
            q0 = self.integ.predict(self.f_ext(k + 2))
        self.integ.qv = saved
        return self.integ.B.T @ q0

    @property
    def n_state(self) -> int:
        """The internal step the vehicle's state is at."""
        return self.n - 1 if self.lagging else self.n

    def _outputs(self):
        o = self.outputs
        z00 = self._predict() if self.p["coupling"] == 1 else np.zeros(self.n_c)
        G1 = self.G1 if self.lagging else np.zeros_like(self.G1)
        for i in range(2):
            o[f"z00_{i + 1}"] = float(z00[i]) if i < self.n_c else 0.0
            o[f"z_{i + 1}"] = float(self.integ.qv[0][i]) if i < self.n_c else 0.0
            for j in range(2):
                inside = i < self.n_c and j < self.n_c
                o[f"G0_{i + 1}{j + 1}"] = float(self.G0[i, j]) if inside else 0.0
                o[f"G1_{i + 1}{j + 1}"] = float(G1[i, j]) if inside else 0.0
        q = self.integ.qv[0]
        o["z_b"], o["theta_b"] = (float(q[2]), float(q[3])) if len(q) == 4 else (0.0, 0.0)
        for i in range(2):
            o[f"v_{i + 1}"] = float(self.integ.qv[1][i]) if i < self.n_c else 0.0

    def do_step(self, t, dt):
        self._checked_step(t, dt)
        F = np.array([self.inputs[f"F_{i + 1}"] for i in range(self.n_c)])
        if self.power_bond:  # the forces just received, held over the step dt (any)
            integ = self._integrator(dt)
            integ.commit(integ.predict(self.f_at(t + dt - self.t0)), F)
            self.integ.qv = integ.qv
        elif self.p["coupling"] == 2:  # explicit: the forces just received, held over the step
            self.integ.commit(self.integ.predict(self.f_ext(self.n + 1)), F)
        elif self.lagging:  # implicit: the step to t_n with the forces F_n of that time
            self.integ.commit(self.integ.predict(self.f_ext(self.n)), F)
        self.lagging = self.p["coupling"] == 1
        self.n += 1
        self.t_comm = t + dt
        self._outputs()

    def export(self) -> dict:
        """The vehicle as numbers, for its native FMU (fmu/native/vehicle.c; after ``initialize``): the
        step's A^-1 = (K + 2/h C + 4/h^2 M)^-1, M, C, G = A^-1 B, the wheels' DOFs, the loads f, the
        holding force and the rest state (``VehicleIntegrator.start_static``), the predictor's G0 and G1,
        h, the ramp-in time and whether the coupling is implicit."""
        if self.power_bond:
            raise ParameterError("the power-bond coupling (coupling = 3, any communication step) is the pythonfmu "
                                 "vehicle FMU's; the native one takes coupling = 1 or 2")
        sysv, integ = self.sys, self.integ
        return {"n_q": len(sysv.names), "n_c": self.n_c, "A_inv": integ.A_inv, "M": sysv.M, "C": sysv.C,
                "G": integ.G, "cdof": list(sysv.contact_dofs), "f": np.asarray(sysv.f, dtype=float),
                "hold": np.asarray(self.hold, dtype=float), "q_static": integ.qv[0].copy(), "G0": self.G0,
                "G1": self.G1, "h": self.h, "ramp": float(self.p["ramp"]), "implicit": self.p["coupling"] == 1}

    def _state(self) -> dict:
        return {"n": self.n, "lagging": self.lagging, "qv": [x.tolist() for x in self.integ.qv], "t_comm": self.t_comm}

    def _restore(self, st: dict) -> None:
        try:
            qv = [np.array(x, dtype=float) for x in st["qv"]]
            n, lagging, t_comm = st["n"], st["lagging"], float(st["t_comm"])
        except (KeyError, TypeError, ValueError):
            raise InputError("not a state of this vehicle") from None
        if len(qv) != 3 or any(x.shape != self.integ.qv[0].shape or not np.all(np.isfinite(x)) for x in qv) \
                or not isinstance(n, int) or isinstance(n, bool) or n < 0 or not isinstance(lagging, bool) \
                or not np.isfinite(t_comm):
            raise InputError("not a state of this vehicle")
        self.n, self.lagging, self.integ.qv, self.t_comm = n, lagging, qv, t_comm


class TrackModel(_Component):
    """The track section of the co-simulation (module docstring)."""

    PARAMETERS, INPUTS, OUTPUTS = TRACK_PARAMETERS, TRACK_INPUTS, TRACK_OUTPUTS
    POWER_BOND = TRACK_POWER_BOND
    description = ("Track section (rail elements, continuous or discrete supports, Hertz contacts, rail "
                   "irregularity) coupled to end FMUs and a vehicle FMU (docs/cosimulation.md)")

    def _build(self):
        p = self.p
        rail = uic60(b=0.0).with_(**{k: p[k] for k in ("E", "nu", "I", "A", "rhoA", "kappa")})
        model = fmu_choice("rail.model", p["model"])
        if fmu_choice("support.kind", p["support"]) == "continuous":
            rail, supports = rail.with_(b=p["b"], c=p["c"]), None
        else:
            supports = DiscreteSupports(**{k: p[k] for k in ("spacing", "k_p", "c_p", "m_s", "k_b", "c_b")})
        # the power bonds' track carries its absorbing ends (those of the end FMUs: the equivalent bed of
        # discrete supports); the others are coupled to the end FMUs
        ends = {"ends": "absorbing", "end_track": None if supports is None else "equivalent-bed"} \
            if self.power_bond else {"ends": "free"}
        if self.power_bond and model != "timoshenko":
            raise ParameterError("the power-bond track (coupling = 5) carries its absorbing ends, whose state it "
                                 "saves as vectors: it takes the Timoshenko rail (model = 1); received model = 2")
        self.section = TrackSection(rail, length=p["length"], element_size=p["element_size"], h=self.h,
                                    model=model, supports=supports, **ends)
        self.n_c = p["n_contacts"]
        self.offsets = np.array([p["offset_1"], p["offset_2"]][:self.n_c])
        irregularity = fmu_choice("irregularity.kind", p["irregularity"])
        if irregularity == "dipped-joint":
            self.r = dipped_joint_angle(p["x_irregularity"], p["angle"], p["ramp_length"])
        elif irregularity == "cosine-dip":
            self.r = dipped_joint(p["x_irregularity"] - 0.5 * p["dip_length"], p["depth"], p["dip_length"])
        else:
            self.r = None
        if self._positions(0).min() < 0 or self._positions(0).max() > self.section.length:
            raise ParameterError(f"a wheel starts outside the section [0, {self.section.length:g}] m: "
                                 f"x = {self._positions(0)} m")
        self.k_H = np.full(self.n_c, p["k_H"])
        self.F = np.zeros(self.n_c)
        self.F_prev = np.zeros(self.n_c)
        self.K_ends = None  # the end stiffnesses in the step matrix (a cache of the inputs)
        self._outputs(np.zeros(self.n_c))

    def _positions(self, k):
        return self.p["x0"] + self.offsets + self.p["speed"] * k * self.h

    def steps_on_section(self) -> int | None:
        """The steps the wheels can take before one leaves the section (None: at rest, any number)."""
        v = self.p["speed"]
        if v == 0:
            return None
        return int(np.floor((self.section.length - float(self._positions(0).max())) / (v * self.h)))

    def _end_dofs(self):
        sec = self.section
        return (slice(0, 2), slice(sec.n_rail - 2, sec.n_rail))

    def do_step(self, t, dt):
        self._checked_step(t, dt)
        if self.power_bond:
            self._power_bond_step(t, dt)
            return
        i, sec, p = self.inputs, self.section, self.p
        xc = self._positions(self.n + 1)
        if xc.max() > sec.length or xc.min() < 0:
            raise InputError(f"a wheel leaves the section: x = {xc} m, the section is [0, {sec.length:g}] m")
        contact_implicit, implicit = TRACK_COUPLINGS[p["coupling"]]
        f = np.zeros(sec.n_dof)
        if implicit:
            K = [np.array([i[f"{s}_K{ij}"] for ij in _PAIRS]).reshape(2, 2) for s in _SIDES]
            if self.K_ends is None or any(not np.array_equal(a, b) for a, b in zip(K, self.K_ends)):
                sec.set_end_stiffness(*K)
                self.K_ends = K
        for side, dofs in zip(_SIDES, self._end_dofs()):
            if implicit:
                KL = np.array([i[f"{side}_KL{ij}"] for ij in _PAIRS]).reshape(2, 2)
                f[dofs] -= KL @ sec.u[dofs] + np.array([i[f"{side}_F_lag"], i[f"{side}_M_lag"]])
            else:  # explicit: the end loads last received
                f[dofs] -= np.array([i[f"{side}_F"], i[f"{side}_M"]])
        rail = rail_response(sec, xc, f)
        r = np.zeros(self.n_c) if self.r is None else np.asarray(self.r(xc), dtype=float)
        if contact_implicit:
            z00 = np.array([i[f"z00_{k + 1}"] for k in range(self.n_c)])
            G0, G1 = (np.array([[i[f"{g}_{a + 1}{b + 1}"] for b in range(self.n_c)] for a in range(self.n_c)])
                      for g in ("G0", "G1"))
            F = hertz_forces(z00 - G1 @ self.F - rail.w0 - r, rail.C + G0, self.k_H, self.F)
        else:
            z = np.array([i[f"z_{k + 1}"] for k in range(self.n_c)])
            F = hertz_forces(z - rail.w0 - r, rail.C, self.k_H, self.F)
        w = rail.commit(F)
        self.F = F
        self.n += 1
        self.t_comm = t + dt
        self._outputs(w)

    def _power_bond_step(self, t, dt):
        """The power bonds' step to t + dt (any dt): the section's steps of h up to it (none when dt < h is
        not yet one), the contacts explicit, each wheel at z + v (t_k - t) from the communication point's
        z and v; the outputs those of the last step taken, the contact forces extrapolated to t + dt. A
        refused step leaves the state as it was."""
        sec, i, h = self.section, self.inputs, self.h
        k_end = int(np.floor((t + dt - self.t0) / h + TIME_TOL))  # the last step of h at or before t + dt
        if k_end > self.n:
            xc = self._positions(k_end)
            if xc.max() > sec.length or xc.min() < 0:
                raise InputError(f"a wheel leaves the section: x = {xc} m, the section is [0, {sec.length:g}] m")
        z0 = np.array([i[f"z_{k + 1}"] for k in range(self.n_c)])
        v = np.array([i[f"v_{k + 1}"] for k in range(self.n_c)])
        saved, w = (sec.step_state(), self.n, self.F, self.F_prev), None  # (the loop rebinds F, F_prev)
        try:
            for k in range(self.n + 1, k_end + 1):
                xc = self._positions(k)
                rail = rail_response(sec, xc, np.zeros(sec.n_dof))
                r = np.zeros(self.n_c) if self.r is None else np.asarray(self.r(xc), dtype=float)
                z = z0 + v * (self.t0 + k * h - t)
                self.F_prev = self.F
                self.F = hertz_forces(z - rail.w0 - r, rail.C, self.k_H, self.F)
                w = rail.commit(self.F)
                self.n = k
        except Exception:
            sec.set_step_state(saved[0])
            self.n, self.F, self.F_prev = saved[1:]
            raise
        self.t_comm = t + dt
        if w is not None:
            self._outputs(w)
        # the contact forces sent: extrapolated from the last two steps to the communication point, which
        # lies up to h beyond the last step (measured on the example at a step of 1.37 h: 7.9e-2 from the
        # monolithic solver without, 2.2e-2 with); a force does not pull (>= 0)
        lag = (t + dt - (self.t0 + self.n * h)) / h
        for k in range(self.n_c):
            self.outputs[f"F_{k + 1}"] = float(max(self.F[k] + (self.F[k] - self.F_prev[k]) * lag, 0.0))

    def _outputs(self, w):
        o, sec = self.outputs, self.section
        for k in range(2):
            o[f"F_{k + 1}"] = float(self.F[k]) if k < self.n_c else 0.0
            o[f"w_{k + 1}"] = float(w[k]) if k < self.n_c else 0.0
        for side, dofs in zip(_SIDES, self._end_dofs()):
            (o[f"{side}_w"], o[f"{side}_phi"]), (o[f"{side}_v"], o[f"{side}_phi_dot"]) = sec.u[dofs], sec.v[dofs]
        for k in o:
            o[k] = float(o[k])

    def export(self) -> dict:
        """The section's step as numbers, for the native track FMU (fmu/native/track.c; after
        ``initialize``): the banded Cholesky factor of the step matrix with free ends
        (``TrackSection.linear_description``) in the sweeps' form (``compiled.sweep_rows``: rows divided
        by their diagonal) and M, C on the band's unknowns (``compiled.band_rows``),
        Z = A0^-1 E for the four end DOFs (the end FMUs' stiffness enters by the Woodbury identity), the
        load kernel (``LoadKernel.export``), the wheels, the irregularity and the coupling."""
        from ..vehicle_track.compiled import KD, band_rows, sweep_rows

        if self.power_bond:
            raise ParameterError("the power-bond coupling (coupling = 5, any communication step) is the pythonfmu "
                                 "track FMU's; the native one takes coupling = 1 to 4")
        sec, p = self.section, self.p
        d = sec.linear_description()
        rows = d["rows"]
        if rows.size != sec.n_dof:
            raise ParameterError("the track section holds DOFs (clamped ends): the native track FMU takes free ends")
        pos = np.empty(sec.n_dof, dtype=np.int64)
        pos[rows] = np.arange(rows.size)
        L, R, dinv = sweep_rows(d["U"], d["bandwidth"])
        Cb = band_rows(sec.C, rows, pos)
        ci, ct = np.nonzero(Cb)
        ends = np.concatenate([np.arange(sl.start, sl.stop) for sl in self._end_dofs()])
        units = np.zeros((ends.size, sec.n_dof))
        units[np.arange(ends.size), ends] = 1.0
        Z = np.column_stack([sec.solve_load(e)[rows] for e in units])
        irregularity = fmu_choice("irregularity.kind", p["irregularity"])
        start = {"dipped-joint": p["x_irregularity"], "cosine-dip": p["x_irregularity"] - 0.5 * p["dip_length"]}
        contact_implicit, ends_implicit = TRACK_COUPLINGS[p["coupling"]]
        return {"nb": rows.size, "KD": KD, "L": L, "R": R, "dinv": dinv, "Mb": band_rows(sec.M, rows, pos),
                "C": (ci, ci + ct - KD, Cb[ci, ct]), "pos": pos, "end_pos": pos[ends], "Z": Z, "ZE": Z[pos[ends]],
                "h": self.h, "length": float(sec.length), "kernel": sec.contact.export(), "n_c": self.n_c,
                "x0": p["x0"], "speed": p["speed"], "offsets": self.offsets, "k_H": p["k_H"],
                "irregularity": IRREGULARITIES.index(irregularity),  # (0 none, 1 dipped joint, 2 cosine dip)
                "x_irr": start.get(irregularity, 0.0), "alpha": 0.5 * p["angle"], "ramp_length": p["ramp_length"],
                "depth": p["depth"], "dip_length": p["dip_length"], "contact_implicit": contact_implicit,
                "ends_implicit": ends_implicit}

    def _state(self) -> dict:
        st = self.section.step_state()  # (with the power bonds, the absorbing ends' states too)
        return {"n": self.n, "F": self.F.tolist(), "F_prev": self.F_prev.tolist(), "t_comm": self.t_comm,
                "n_steps": st["n_steps"],
                **{k: st[k].tolist() for k in ("u", "v", "a")}, "ends": [e.tolist() for e in st["ends"]]}

    def _restore(self, st: dict) -> None:
        sec = self.section
        mine = sec.step_state()
        try:
            arrays = [np.array(st[k], dtype=float) for k in ("u", "v", "a")]
            ends = [np.array(e, dtype=float) for e in st["ends"]]
            F, F_prev = np.array(st["F"], dtype=float), np.array(st["F_prev"], dtype=float)
            n, n_steps, t_comm = st["n"], st["n_steps"], float(st["t_comm"])
        except (KeyError, TypeError, ValueError):
            raise InputError("not a state of this track section") from None
        ints = all(isinstance(k, int) and not isinstance(k, bool) and k >= 0 for k in (n, n_steps))
        if any(a.shape != (sec.n_dof,) or not np.all(np.isfinite(a)) for a in arrays) \
                or any(x.shape != self.F.shape or not np.all(np.isfinite(x)) for x in (F, F_prev)) \
                or not ints or not np.isfinite(t_comm) or len(ends) != len(mine["ends"]) \
                or any(e.shape != m.shape or not np.all(np.isfinite(e)) for e, m in zip(ends, mine["ends"])):
            raise InputError("not a state of this track section")
        sec.set_step_state({"u": arrays[0], "v": arrays[1], "a": arrays[2], "n_steps": n_steps, "ends": ends})
        self.n, self.F, self.F_prev, self.t_comm = n, F, F_prev, t_comm
        self.K_ends = None  # the next step puts the ends' stiffness (an input) into the step matrix again
