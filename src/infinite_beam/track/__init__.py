"""The finite track, in the order a track model is built: ``supports``
(discrete pads, sleepers, ballast and their equivalent bed) -> ``periodic``
(the exact end stiffness of the semi-infinite sleepered rail) -> ``element``
(the beam element, exact statically also on a bed: its shape functions and local deflection) ->
``load_kernel`` (how a wheel's force enters the mesh and the rail under it is read) -> ``section``
(a section of elements, Newmark-stepped, with absorbing or other ends: the
semi-infinite rail of ``ports.end`` as a super-element) -> ``reflection``
(what an end reflects; the periodic track's Bloch waves) -> ``moving_load``
(a load moving over a section, and the closed-form steady state).

The main names are importable from here (loaded on first use)."""
from .._lazy import lazy_exports

_EXPORTS = {
    "supports": ("DiscreteSupports",),
    "element": ("shear_parameter", "element_matrices", "element_stiffness", "shape_functions", "local_deflection",
                "BeamElement", "exact_bed_element"),
    "load_kernel": ("LoadKernel", "kernel_local_compliance"),
    "section": ("ENDS", "TrackSection", "BandedCholesky", "factorize"),
    "periodic": ("support_stiffness", "element_dynamic_stiffness", "bay_stiffness", "bloch_waves",
                 "periodic_end_stiffness_laplace", "periodic_end_stiffness"),
    "reflection": ("END_CONDITIONS", "reflection_coefficient", "periodic_reflection"),
    "moving_load": ("critical_speed", "steady_deflection", "moving_load_response"),
}
__getattr__, __dir__, __all__ = lazy_exports(__name__, _EXPORTS)
