"""The exact transient reference: ``loads`` (load histories with their Laplace
transforms) and ``yardstick`` (the exact port response by inverse transform,
docs/theory.md "yardstick"); ``end_yardstick`` (the semi-infinite end's); ``moving_irregularity``
(a wheel over a small irregularity: the linear model with the exact moving receptance)."""
from .loads import Load, raised_cosine_pulse, rectangular_pulse, sampled_load
from .yardstick import Response, exact_response, inverse_response, relative_l2_error

__all__ = ["Load", "raised_cosine_pulse", "rectangular_pulse", "sampled_load", "Response", "exact_response",
           "inverse_response", "relative_l2_error"]
