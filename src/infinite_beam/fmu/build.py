"""Build the FMUs (pythonfmu) from the thin shells under ``fmu/``.

The FMU bundles this package in its resources (plus ``requirements.txt``
naming numpy and scipy), so the target needs only Python with numpy and
scipy; infinite-beam itself need not be installed there.
"""
from __future__ import annotations

import tempfile
from pathlib import Path

from ..cases import FIG5
from ..exceptions import ParameterError

__all__ = ["FMU_NAMES", "fmu_dir", "build_fmu", "BUNDLED_PARAMETER_SETS", "c_host_environment"]

#: Parameter sets (changes to the FMU defaults) whose fits are computed at
#: build time and shipped in the FMU (``resources/fit_cache``), so that they
#: initialise in well under a second: the defaults (60E1 rail on its bed,
#: Timoshenko), the Fig. 5 start values, and the Euler-Bernoulli model.
BUNDLED_PARAMETER_SETS = ({}, FIG5.fmu_parameters(pulse=False), {"model": 2})
#: the same for the end FMUs: the defaults (right end, no end springs), both sides
BUNDLED_END_PARAMETER_SETS = ({}, {"side": 2})

#: causality -> (slave script, model identifier)
FMU_NAMES = {
    "admittance": ("infinite_beam_admittance.py", "InfiniteBeam"),
    "impedance": ("infinite_beam_impedance.py", "InfiniteBeamImpedance"),
    "wheel": ("ib_wheel_contact.py", "WheelOnContactSpring"),  # coupling partner for tests/examples
    "end": ("infinite_beam_end.py", "InfiniteBeamEnd"),  # the semi-infinite beam end (docs/end.md)
    "end-impedance": ("infinite_beam_end_impedance.py", "InfiniteBeamEndImpedance"),
    "vehicle": ("infinite_beam_vehicle.py", "InfiniteBeamVehicle"),  # vehicle-track co-simulation
    "track": ("infinite_beam_track.py", "InfiniteBeamTrack"),  # (docs/cosimulation.md)
}
_COMPONENTS = ("wheel", "vehicle", "track")  # no fits to bundle, no port description to annotate


def fmu_dir() -> Path:
    """The FMU sources (slave scripts, native C sources): the package data
    ``infinite_beam._fmu`` of an installed wheel (``importlib.resources``), or
    ``fmu/`` of the source tree (an editable install)."""
    import importlib.resources

    def complete(d):
        return (d / FMU_NAMES["admittance"][0]).is_file() and (d / "native" / "fmi2.c").is_file()

    try:
        wheel = Path(str(importlib.resources.files("infinite_beam._fmu")))
    except ModuleNotFoundError:
        wheel = None
    tree = Path(str(importlib.resources.files("infinite_beam"))).parents[1] / "fmu"  # src/infinite_beam -> fmu
    for d in (wheel, tree):
        if d is not None and complete(d):
            return d
    raise ParameterError(f"the FMU sources (slave scripts, native C sources) are not installed (looked in "
                         f"{wheel or 'the package data infinite_beam._fmu'} and {tree}): reinstall infinite-beam")


def build_fmu(causality: str = "admittance", out=None) -> Path:
    """Build ``InfiniteBeam.fmu`` (admittance) or ``InfiniteBeamImpedance.fmu``.

    Parameters
    ----------
    causality : {"admittance", "impedance", "wheel", "end", "end-impedance", "vehicle", "track"}
        "wheel" builds the coupling partner ``WheelOnContactSpring.fmu``;
        "end" and "end-impedance" the semi-infinite beam end; "vehicle" and
        "track" the components of the vehicle-track co-simulation.
    out : path, optional
        Target file (``.fmu``) or folder; default ``fmu/dist/<name>.fmu``.

    Returns
    -------
    Path of the FMU.
    """
    import warnings

    if causality not in FMU_NAMES:
        raise ParameterError(f"causality must be one of {tuple(FMU_NAMES)}; received {causality!r}")
    from pythonfmu import FmuBuilder

    script, name = FMU_NAMES[causality]
    src = fmu_dir()
    out = Path(out) if out is not None else src / "dist" / f"{name}.fmu"
    if out.suffix != ".fmu":
        out = out / f"{name}.fmu"
    out.parent.mkdir(parents=True, exist_ok=True)
    package = Path(__file__).resolve().parents[1]  # the infinite_beam package, bundled whole
    with tempfile.TemporaryDirectory() as tmp:
        files = [package, src / "resources" / "requirements.txt", src / "ib_bootstrap.py"]
        if causality not in _COMPONENTS:
            bundle = Path(tmp) / "fit_cache"
            _bundle_fits(bundle, end=causality.startswith("end"))
            files.append(bundle)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", DeprecationWarning)
            path = FmuBuilder.build_FMU(
                src / script, dest=out, project_files=files,
                canGetAndSetFMUstate=True, canSerializeFMUstate=True,
                # the vehicle and the track exchange once per internal step (cosim.models): they refuse dt != h
                canHandleVariableCommunicationStepSize=causality not in ("vehicle", "track"))
    if causality in ("vehicle", "track", "wheel"):
        _annotate(Path(path), "component", causality)
    elif causality not in _COMPONENTS:
        kind = "end" if causality.startswith("end") else "point"
        _annotate(Path(path), "impedance" if causality.endswith("impedance") else "admittance", kind)
    return Path(path)


def _annotate(path: Path, causality: str, kind: str = "point") -> None:
    """Rewrite the FMU's model description with units, ranges and output
    dependencies (``fmu_description.annotate``)."""
    import shutil
    import zipfile

    from .description import annotate

    tmp = path.with_suffix(".tmp")
    with zipfile.ZipFile(path) as zin, zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as zout:
        for item in zin.infolist():
            data = zin.read(item.filename)
            if item.filename == "modelDescription.xml":
                data = annotate(data.decode("utf-8"), causality, kind).encode("utf-8")
            zout.writestr(item, data)
    shutil.move(tmp, path)


def _bundle_fits(directory: Path, end: bool = False) -> None:
    """Write the fits of ``BUNDLED_PARAMETER_SETS`` (both DOFs) into directory,
    or (``end``) those of ``BUNDLED_END_PARAMETER_SETS``."""
    from ..rational.cache import export_fit
    from .end_port import EndPortModel
    from .parameters import beam_from, end_fit_options, fit_options
    from .port import PortModel

    if end:
        for changes in BUNDLED_END_PARAMETER_SETS:
            port = EndPortModel("admittance")
            for name, value in changes.items():
                port.set_parameter(name, value)
            p = port.validated()
            export_fit(beam_from(p), directory, kind="end", **end_fit_options(p))
        return

    for changes in BUNDLED_PARAMETER_SETS:
        port = PortModel("admittance")
        for name, value in changes.items():
            port.set_parameter(name, value)
        p = port.validated()
        beam = beam_from(p)
        for dof in ("force", "moment"):
            if p["model"] == 2 and beam.b == 0:
                continue  # Eq. (76): no rational part
            export_fit(beam, directory, **fit_options(p, dof))


def c_host_environment(base=None) -> dict:
    """The environment a C host process needs to load these pythonfmu FMUs
    (docs/native-fmu.md, tested): libpython preloaded (the pythonfmu binary
    leaves the Python C API undefined), PYTHONHOME of this Python and a
    PYTHONPATH with numpy and scipy (the package itself is bundled in the FMU)."""
    import os
    import sys
    import sysconfig

    import numpy
    import scipy

    lib = Path(sysconfig.get_config_var("LIBDIR")) / sysconfig.get_config_var("LDLIBRARY")
    paths = dict.fromkeys(str(Path(m.__file__).resolve().parents[1]) for m in (numpy, scipy))
    return {**(os.environ if base is None else base), "LD_PRELOAD": str(lib), "PYTHONHOME": sys.base_prefix,
            "PYTHONPATH": os.pathsep.join(paths)}
