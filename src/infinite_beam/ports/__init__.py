"""The infinite beam as a time-stepped port: one boundary class per beam
model (``timoshenko``, ``euler_bernoulli``), each with one step kernel;
``common`` holds what they share (causalities, checks, the spring/h rule); ``response`` the
stepped response to a load history (the twin of ``reference.exact_response``)."""
from .common import CAUSALITIES
from .euler_bernoulli import EulerBernoulliBoundary
from .response import held_samples, port_response
from .timoshenko import REALIZATIONS, TimoshenkoBoundary

__all__ = ["TimoshenkoBoundary", "EulerBernoulliBoundary", "CAUSALITIES", "REALIZATIONS", "port_response",
           "held_samples"]
