"""What every FMU of the project is made of, without pythonfmu: a component.

A component is the model behind one FMU (the point port ``port.PortModel``, the
end ``end_port.EndPortModel``, the co-simulation's ``cosim.models.VehicleModel``
and ``TrackModel``, the wheel ``cosim.wheel.WheelModel``). The one pythonfmu
slave (``slave.Slave``) and the model descriptions read only this protocol:

* ``parameter_table()`` -> {name: Parameter}, ``input_table()`` and
  ``output_table()`` -> {name: (unit, description)};
* ``params``, ``inputs``, ``outputs``: the current values by name;
* ``set_parameter(name, value)`` (refused after initialisation with another
  value), ``initialize(start_time)``, ``do_step(t, dt)`` (raises before it
  changes anything), ``get_state()`` and ``set_state(state)`` (plain data;
  refused unchanged if it is not a state of this component);
* ``description`` and ``EXPERIMENT`` (start, stop, step [s]) for the FMU.
"""
from __future__ import annotations

from typing import NamedTuple, Protocol

__all__ = ["Parameter", "Component", "COMPONENT_KINDS", "component"]


class Parameter(NamedTuple):
    """One parameter of an FMU: its FMI type ("Real" or "Integer"), default, SI unit, description,
    and range (``checks.check_real`` keyword arguments for a Real, the allowed values for an Integer)."""

    type: str
    default: float
    unit: str
    description: str
    range: object


class Component(Protocol):
    description: str
    EXPERIMENT: tuple
    params: dict
    inputs: dict
    outputs: dict

    def parameter_table(self) -> dict: ...
    def input_table(self) -> dict: ...
    def output_table(self) -> dict: ...
    def set_parameter(self, name, value) -> None: ...
    def initialize(self, start_time: float = 0.0) -> None: ...
    def do_step(self, t: float, dt: float) -> None: ...
    def get_state(self) -> dict: ...
    def set_state(self, state: dict) -> None: ...


#: the components by kind; a kind with causalities takes one
COMPONENT_KINDS = ("point", "end", "vehicle", "track", "wheel")


def component(kind: str, causality: str | None = None) -> Component:
    """A new component of this kind (imported on demand: a port FMU loads no co-simulation code)."""
    if kind == "point":
        from .port import PortModel

        return PortModel(causality or "admittance")
    if kind == "end":
        from .end_port import EndPortModel

        return EndPortModel(causality or "admittance")
    if kind in ("vehicle", "track"):
        from ..cosim.models import TrackModel, VehicleModel

        return (VehicleModel if kind == "vehicle" else TrackModel)()
    if kind == "wheel":
        from ..cosim.wheel import WheelModel

        return WheelModel()
    raise ValueError(f"component kind must be one of {COMPONENT_KINDS}; received {kind!r}")
