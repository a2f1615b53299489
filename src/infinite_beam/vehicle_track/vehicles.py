"""Vehicles that roll over a track section (docs/vehicle-track.md): a single
wheel, and a two-axle bogie. One rail's share throughout: the masses and
loads are those carried by one rail (half a wheelset, half a bogie frame).

A vehicle is linear; ``system()`` gives its mass, damping and stiffness
matrices M, C, K, its static load vector f (gravity and the car body's load,
downward positive like every displacement here), and its contacts: the DOF
of each wheel, the wheel's position ahead of the vehicle's reference point
[m] and its Hertz constant k_H [N/m^1.5].

Bogie DOFs [z_w1, z_w2, z_b, theta_b]: the leading and trailing wheel, the
frame's bounce and pitch (theta_b > 0: the front goes down). The primary
suspension (k_1, c_1 per wheel) acts on z_b + s_i a theta_b - z_wi with
s_1 = +1, s_2 = -1 and a the half wheelbase; the car body is a static load
W_c on the frame (its own dynamics lie below the band of interest here).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..checks import check_fields

__all__ = ["VehicleSystem", "Wheel", "Bogie", "GRAVITY"]

GRAVITY = 9.81  # [m/s^2]


@dataclass(frozen=True)
class VehicleSystem:
    """The linear vehicle seen by the solver (module docstring)."""

    M: np.ndarray
    C: np.ndarray
    K: np.ndarray
    f: np.ndarray
    contact_dofs: tuple
    offsets: tuple
    k_H: tuple
    names: tuple

    @property
    def n_contacts(self) -> int:
        return len(self.contact_dofs)


@dataclass(frozen=True)
class Wheel:
    """A wheel: mass m [kg] > 0, static load W [N] >= 0, Hertz constant k_H [N/m^1.5] > 0."""

    m: float = 600.0
    W: float = 1e5
    k_H: float = 9.4e10

    def __post_init__(self):
        check_fields(self, (("m", "wheel m", "kg", True), ("W", "wheel W", "N", False),
                        ("k_H", "wheel k_H", "N/m^1.5", True)))

    @property
    def static_compression(self) -> float:
        """(W / k_H)^(2/3) [m]: the contact compression under the static load."""
        return (self.W / self.k_H) ** (2.0 / 3.0)

    @property
    def static_wheel_loads(self) -> np.ndarray:
        return np.array([self.W])

    def system(self) -> VehicleSystem:
        z = np.zeros((1, 1))
        return VehicleSystem(M=np.array([[self.m]]), C=z, K=z, f=np.array([self.W]), contact_dofs=(0,),
                             offsets=(0.0,), k_H=(self.k_H,), names=("z_w",))


@dataclass(frozen=True)
class Bogie:
    """A two-axle bogie under its share of a car body (module docstring), per rail.

    Defaults (typical of a passenger bogie, one rail's share): wheel (half a
    wheelset) 600 kg, frame 1300 kg and 1000 kg m^2, half wheelbase 1.25 m,
    primary suspension 1.2e6 N/m and 1.0e4 N s/m per wheel, car-body load
    98.1 kN (10 t), k_H = 9.4e10 N/m^1.5, g = 9.81 m/s^2: 61.3 kN per wheel.
    """

    m_w: float = 600.0
    M_b: float = 1300.0
    J_b: float = 1000.0
    half_wheelbase: float = 1.25
    k_1: float = 1.2e6
    c_1: float = 1.0e4
    W_c: float = 98.1e3
    k_H: float = 9.4e10

    def __post_init__(self):
        check_fields(self, (("m_w", "wheel mass m_w", "kg", True), ("M_b", "bogie frame mass M_b", "kg", True),
                        ("J_b", "bogie pitch inertia J_b", "kg m^2", True),
                        ("half_wheelbase", "half wheelbase", "m", True),
                        ("k_1", "primary stiffness k_1", "N/m", True), ("c_1", "primary damping c_1", "N s/m", False),
                        ("W_c", "car-body load W_c", "N", False), ("k_H", "Hertz constant k_H", "N/m^1.5", True)))

    @property
    def static_wheel_loads(self) -> np.ndarray:
        """[N] per wheel: half the frame's weight and the car-body load, plus the wheel's weight."""
        return np.full(2, 0.5 * (self.W_c + self.M_b * GRAVITY) + self.m_w * GRAVITY)

    def system(self) -> VehicleSystem:
        a = self.half_wheelbase
        M = np.diag([self.m_w, self.m_w, self.M_b, self.J_b])
        K, C = np.zeros((4, 4)), np.zeros((4, 4))
        for i, s in enumerate((1.0, -1.0)):
            e = np.zeros(4)
            e[i], e[2], e[3] = -1.0, 1.0, s * a
            K += self.k_1 * np.outer(e, e)
            C += self.c_1 * np.outer(e, e)
        f = np.array([self.m_w, self.m_w, self.M_b, 0.0]) * GRAVITY + np.array([0.0, 0.0, self.W_c, 0.0])
        return VehicleSystem(M=M, C=C, K=K, f=f, contact_dofs=(0, 1), offsets=(a, -a), k_H=(self.k_H,) * 2,
                             names=("z_w1", "z_w2", "z_b", "theta_b"))
