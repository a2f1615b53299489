"""The named point-port cases of the project, defined once: the paper's
Fig. 5 and Fig. 6 systems and the time-domain target cases of the fits
(docs/fits.md). Each says what it is (the 60E1 rail of ``beam.uic60`` on its
bed b, a support spring, the rectangular pulse of Eq. 82, the step and the
time range) and gives its beam, its load, its exact response, and its FMU
parameters, so the CLI, the paper reproduction, the FMU validation, the demo,
the benchmarks and the tests run the same case.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass

__all__ = ["PortCase", "FIG5", "FIG6", "TARGETS", "IMPEDANCE_FIG5"]


@dataclass(frozen=True)
class PortCase:
    """A point port under a rectangular pulse (SI units).

    b : bed stiffness [N/m^2]; spring : support spring k [N/m] (force DOF) or
    [N m/rad] (moment DOF); dof, model; impulse [N s] (or [N m s]) over
    duration [s]; h : time step [s]; t_end [s]."""

    name: str
    b: float = 0.0
    spring: float = 5e8
    dof: str = "force"
    model: str = "timoshenko"
    impulse: float = 1.0
    duration: float = 1e-6
    h: float = 1e-7
    t_end: float = 4.5e-3

    def beam(self):
        """The rail on its bed (``uic60(b=...)``)."""
        from .beam import uic60

        return uic60(b=self.b)

    def load(self):
        """The rectangular pulse (a moment pulse for the moment DOF)."""
        from .reference.loads import rectangular_pulse

        return rectangular_pulse(self.impulse, self.duration, unit="N" if self.dof == "force" else "N m")

    def exact(self, *, t_end: float | None = None):
        """The exact response (``reference.exact_response``) on the case's grid."""
        from .reference.yardstick import exact_response

        return exact_response(self.beam(), self.load(), model=self.model, dof=self.dof, spring=self.spring,
                              t_end=self.t_end if t_end is None else t_end, dt=self.h)

    @property
    def n_steps(self) -> int:
        return int(round(self.t_end / self.h))

    def fmu_parameters(self, *, pulse: bool = True) -> dict:
        """The FMU start values of the case (``fmu.parameters.PARAMETERS``; the force DOF's spring is k,
        the moment DOF's k_phi); ``pulse`` adds the built-in pulse (admittance FMUs)."""
        out = {"model": 1 if self.model == "timoshenko" else 2, "b": self.b,
               ("k" if self.dof == "force" else "k_phi"): self.spring}
        if pulse:
            out.update(pulse_impulse=self.impulse, pulse_duration=self.duration)
        return out

    def with_(self, **changes) -> "PortCase":
        return dataclasses.replace(self, **changes)


#: Fig. 5: the Timoshenko beam without bed on a spring k = 5e8 N/m, unit impulse over 1 us, 0-4.5 ms
FIG5 = PortCase("Fig. 5")
#: Fig. 6: the Euler-Bernoulli beam on the Fig. 5 system, 0-5 ms
FIG6 = PortCase("Fig. 6", model="euler-bernoulli", t_end=5e-3)
#: the impedance FMUs' validation case: the Fig. 5 system, driven by a prescribed displacement
IMPEDANCE_FIG5 = FIG5.with_(name="Fig. 5 system, impedance port")

#: the time-domain target cases of the default fit (docs/fits.md), by name
TARGETS = {c.name: c for c in (
    FIG5.with_(name="Fig. 5: b = 0, k = 5e8 N/m"),
    FIG5.with_(name="b = 4.375e6, k = 0", b=4.375e6, spring=0.0),
    FIG5.with_(name="b = 4.375e6, k = 5e8 N/m", b=4.375e6),
    FIG5.with_(name="moment, b = 0, k = 0", spring=0.0, dof="moment"),
    FIG5.with_(name="moment, b = 4.375e6, k = 0", b=4.375e6, spring=0.0, dof="moment"),
    FIG5.with_(name="EB, b = 4.375e6, k = 0", b=4.375e6, spring=0.0, model="euler-bernoulli"),
    FIG5.with_(name="EB, b = 4.375e6, k = 5e8 N/m", b=4.375e6, model="euler-bernoulli"),
    FIG5.with_(name="EB moment, b = 4.375e6, k = 0", b=4.375e6, spring=0.0, dof="moment", model="euler-bernoulli"),
)}
