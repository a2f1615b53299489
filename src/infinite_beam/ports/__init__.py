"""The infinite beam as a time-stepped port: one boundary class per beam
model (``timoshenko``, ``euler_bernoulli``), each with one step kernel;
``common`` holds what they share (causalities, checks, the spring/h rule)."""
from .common import CAUSALITIES
from .euler_bernoulli import EulerBernoulliBoundary
from .timoshenko import REALIZATIONS, TimoshenkoBoundary

__all__ = ["TimoshenkoBoundary", "EulerBernoulliBoundary", "CAUSALITIES", "REALIZATIONS"]
