"""The semi-infinite beam end at an FMU port (docs/end.md): ``PortModel``'s
sub-stepping, time, energy and state format with the 2 x 2 ``EndBoundary``.

Admittance (``InfiniteBeamEnd``): F, M held over the step (plus the built-in
end pulses) -> w, v, phi, phi_dot. Impedance (``InfiniteBeamEndImpedance``):
w, v, phi, phi_dot at the step end, reached linearly -> F, M, and the
super-element of the next step: K11, K12, K21, K22 and F_hist, M_hist with
[F, M] = K [w, phi] + [F_hist, M_hist] for the trapezoidal velocity. An
implicit master that owns the end node uses those and need not iterate.
"""
from __future__ import annotations

import numpy as np

from .parameters import END_PARAMETERS, END_VARIABLES, build_end_boundary
from .port import PortModel

__all__ = ["EndPortModel"]


class EndPortModel(PortModel):
    """The end port as an FMU slave needs it (``PortModel``'s interface)."""

    PARAMETERS, VARIABLES = END_PARAMETERS, END_VARIABLES
    WHAT = "end of a semi-infinite beam"

    def _build(self, p: dict) -> dict:
        return build_end_boundary(p, self.causality)

    def initialize(self, start_time: float = 0.0) -> None:
        super().initialize(start_time)
        self._pulsed = self.p["pulse_impulse"] != 0 or self.p["pulse_moment_impulse"] != 0
        self._super_outputs()

    def _super_outputs(self):
        if self.causality != "impedance":
            return
        bd, o = self.bd["end"], self.outputs
        K, f = bd.K_eff, bd.history_force()
        o["K11"], o["K12"], o["K21"], o["K22"] = (float(x) for x in K.ravel())
        o["F_hist"], o["M_hist"] = float(f[0]), float(f[1])
        KL, fl = bd.lagged_super_element()
        o["KL11"], o["KL12"], o["KL21"], o["KL22"] = (float(x) for x in KL.ravel())
        o["F_lag"], o["M_lag"] = float(fl[0]), float(fl[1])

    def _step_admittance(self, n_sub):
        bd, o, i = self.bd["end"], self.outputs, self.inputs
        q = np.array([o["w"], o["phi"]])
        E = self._energy
        for j in range(n_sub):
            F, M = i["F"], i["M"]
            if self._pulsed:
                F += self.pulse_force(self.n_internal + j)
                M += self.pulse_force(self.n_internal + j, self.p["pulse_moment_impulse"])
            w, v, phi, phid = bd.step(F, M)
            E += F * (w - q[0]) + M * (phi - q[1])
            q = np.array([w, phi])
        self.n_internal += n_sub
        self._energy = E
        o["w"], o["v"], o["phi"], o["phi_dot"] = w, v, phi, phid

    def _step_impedance(self, n_sub):
        bd, i, p = self.bd["end"], self.inputs, self._prev_in
        F, M = self.outputs["F"], self.outputs["M"]
        E = self._energy
        for j in range(1, n_sub + 1):
            a = j / n_sub
            lin = {k: p[k] + a * (i[k] - p[k]) for k in i}
            w0 = p["w"] + (a - 1.0 / n_sub) * (i["w"] - p["w"])
            f0 = p["phi"] + (a - 1.0 / n_sub) * (i["phi"] - p["phi"])
            F1, M1 = bd.step(lin["w"], lin["v"], lin["phi"], lin["phi_dot"])
            E += 0.5 * (F + F1) * (lin["w"] - w0) + 0.5 * (M + M1) * (lin["phi"] - f0)
            F, M = F1, M1
        self.n_internal += n_sub
        self._energy = E
        self.outputs["F"], self.outputs["M"] = F, M
        self._prev_in = {k: float(v) for k, v in i.items()}
        self._super_outputs()
