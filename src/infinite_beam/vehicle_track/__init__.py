"""Vehicles on the track, in the order a study runs: ``vehicles`` (a wheel, a
bogie: linear systems with their contacts) and ``irregularities`` (dipped
joints, wheel flats, random roughness) -> ``solver`` (the monolithic step:
vehicle + Hertz contacts + a ``track.section``) -> ``case`` (a case from TOML:
build, run, metrics, files; its settings, one record each, in ``settings``) -> ``impact`` (P1/P2 and the equivalent track) and
``plots``. The co-simulation of the same system is ``cosim``, studies of
many cases ``sweep``.

The main names are importable from here (loaded on first use)."""
from .._lazy import lazy_exports

_EXPORTS = {
    "vehicles": ("VehicleSystem", "Wheel", "Bogie", "GRAVITY"),
    "irregularities": ("dipped_joint", "dipped_joint_angle", "wheel_flat", "fra_psd", "random_roughness"),
    "solver": ("VehicleTrackResult", "simulate", "ContactSolveError", "hertz_forces", "rail_response",
               "RailResponse", "VehicleIntegrator", "rolling_wheel_response"),
    "case": ("Case", "BuiltCase", "Geometry", "DEFAULTS"),
    "settings": ("SETTINGS",),
    "impact": ("track_receptance", "equivalent_track", "jenkins_p2", "low_passed", "impact_forces", "P2_CUTOFF"),
    "plots": ("plot_case", "contact_force_figure", "displacement_figure", "snapshot_figure"),
}
__getattr__, __dir__, __all__ = lazy_exports(__name__, _EXPORTS)
