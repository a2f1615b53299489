"""Native FMU export: the boundary as C99 source, compiled, no Python at run time.

``build_native_fmu`` validates the parameters exactly as the pythonfmu FMU
does (``fmu_port.PortModel``), builds the same library boundaries
(``fmu_port.build_boundaries``: fits and discretisation happen here, at build
time), writes their matrices into ``ib_model.h``, and compiles that with the
fixed runtime ``fmu/native/infinite_beam.c`` into
``binaries/<platform>/<model identifier>.so``. The FMU carries its sources
(listed in the model description) so it can be rebuilt for another platform
(docs/native-fmu.md). Every parameter is baked in: declared ``fixed`` with
its value; setting another value is an error.
"""
from __future__ import annotations

import hashlib
import shutil
import subprocess
import tempfile
import uuid
import zipfile
from pathlib import Path

import numpy as np

from ..exceptions import ParameterError
from ..ports import TimoshenkoBoundary
from .description import model_description
from .parameters import DEFAULT_STEP, PARAMETERS, VARIABLES, build_boundaries
from .port import PortModel

__all__ = ["NATIVE_NAMES", "build_native_fmu", "native_sources_dir", "compile_native", "fmi2_headers_dir"]

#: causality -> model identifier of the native FMU
NATIVE_NAMES = {"admittance": "InfiniteBeamNative", "impedance": "InfiniteBeamImpedanceNative"}
#: value references: parameters 0.., inputs and outputs from these
VR_IN, VR_OUT = 100, 200
STOP_TIME = 4.5e-3


def native_sources_dir() -> Path:
    """The fixed C sources (``ib_types.h``, ``infinite_beam.c``)."""
    from .build import fmu_dir

    return fmu_dir() / "native"


def fmi2_headers_dir() -> Path:
    """The FMI 2.0 headers (from fmpy, which ships the standard's headers)."""
    try:
        import fmpy
    except ImportError:
        raise ParameterError("building a native FMU needs fmpy (for the FMI 2.0 headers): "
                             "pip install fmpy") from None
    d = Path(fmpy.__file__).resolve().parent / "c-code"
    if not (d / "fmi2Functions.h").is_file():
        raise ParameterError(f"the FMI 2.0 headers are not in {d}")
    return d


def parameter_list(causality: str) -> list:
    """The parameters of an FMU of this causality, in value-reference order."""
    return [n for n in PARAMETERS if not (causality == "impedance" and n.startswith("pulse_"))]


def _arr(name, values) -> str:
    v = np.asarray(values, dtype=float).ravel()
    if v.size == 0:
        return f"static const double {name}[1] = {{0.0}};\n"
    body = ",\n  ".join(", ".join(repr(float(x)) for x in v[i:i + 4]) for i in range(0, v.size, 4))
    return f"static const double {name}[{v.size}] = {{\n  {body}}};\n"


def _frac_data(prefix, D) -> tuple[str, str, int]:
    """C arrays and the initializer of one fast-history operator."""
    text = _arr(prefix + "_Cm", D._C) + _arr(prefix + "_E", D._E) + _arr(prefix + "_rB", D._rB)
    init = (f"{{{D._L}, {float(D.scale)!r}, {float(D._w_local[0])!r}, {prefix}_Cm, {prefix}_E, "
            f"{prefix}_rB}}")
    return text, init, D._W + D._L


def _dof_data(name, bd, causality) -> tuple[str, str, int, int]:
    """C arrays and the ib_dof_data initializer of one boundary object."""
    zero = "{0, 0.0, 0.0, 0, 0, 0}"
    if isinstance(bd, TimoshenkoBoundary):
        if causality == "admittance":
            text = _arr(name + "_Mzoh", bd.held_input_kernel)
            init = (f"{{IB_TIM_ADM, {bd.n_states}, {name}_Mzoh, 0, 0, 0, 0, {bd.d!r}, {bd.spring!r}, "
                    f"0.0, 0.0, 0.0, 0, {bd.h!r}, {zero}, 0, 0.0, 0.0, 0.0, 0.0, {zero}}}")
            return text, init, bd.n_states, 1
        n = bd.n_states
        text = "".join(_arr(name + suffix, a) for suffix, a in zip(("_Phi", "_G0", "_G1", "_C"), bd.matrices))
        init = (f"{{IB_TIM_IMP, {n}, 0, {name}_Phi, {name}_G0, {name}_G1, {name}_C, {bd.d!r}, {bd.spring!r}, "
                f"0.0, 0.0, 0.0, 0, {bd.h!r}, {zero}, 0, 0.0, 0.0, 0.0, 0.0, {zero}}}")
        return text, init, n, 1
    n = bd.n_states
    text = ""
    if n:  # the G0 slot holds G0 - G1 (the kernel's column)
        text = "".join(_arr(name + suffix, a) for suffix, a in zip(("_Phi", "_G0", "_G1", "_C"), bd.matrices))
    rat = f"{name}_Phi, {name}_G0, {name}_G1, {name}_C" if n else "0, 0, 0, 0"
    D = bd._D
    t, Dinit, nf = _frac_data(name + "_D", D)
    text += t
    corr = "0, 0.0, 0.0, 0.0, 0.0, " + zero
    if D.correction is not None:
        t, Sinit, nf2 = _frac_data(name + "_S", D._shadow)
        text += t
        nf = max(nf, nf2)
        g = float(D.correction)
        corr = f"1, {g!r}, {float(D._exact_coef)!r}, {float(D._rho)!r}, {float(D.h ** g)!r}, {Sinit}"
    init = (f"{{IB_EB, {n}, 0, {rat}, 0.0, {bd.spring!r}, {bd.c!r}, {float(bd.nu)!r}, {float(bd._cg1)!r}, "
            f"{1 if bd.scheme == 'bdf2' else 0}, {bd.h!r}, {Dinit}, {corr}}}")
    return text, init, n, nf


def model_header(p: dict, causality: str, bds: dict) -> str:
    """The generated ``ib_model.h`` (without its hash and GUID lines)."""
    parts, inits, nz, nf = [], [], 1, 1
    for dof, bd in bds.items():
        text, init, n, f = _dof_data("ib_" + dof, bd, causality)
        parts.append(text)
        inits.append(init)
        nz, nf = max(nz, n), max(nf, f)
    names = parameter_list(causality)
    prm = ",\n  ".join(
        f'{{"{n}", "{PARAMETERS[n][2]}", "{PARAMETERS[n][3]}", {1 if PARAMETERS[n][0] == "Integer" else 0}, '
        f'{float(p[n])!r}}}' for n in names)
    ins, outs = VARIABLES[causality]
    pulse = (p["pulse_impulse"], p["pulse_duration"]) if causality == "admittance" else (0.0, 1.0)
    return (
        f"#define IB_NZ_MAX {nz + 1}\n#define IB_FZ_MAX {nf}\n"
        f"#define IB_CAUSALITY {1 if causality == 'admittance' else 2}\n"
        f"#define IB_H {float(p['h'])!r}\n"
        f"#define IB_PULSE_IMPULSE {float(pulse[0])!r}\n#define IB_PULSE_DURATION {float(pulse[1])!r}\n"
        f"#define IB_VR_IN {VR_IN}\n#define IB_VR_OUT {VR_OUT}\n"
        f"#define IB_N_IN {len(ins)}\n#define IB_N_OUT {len(outs)}\n#define IB_N_PARAMS {len(names)}\n"
        '#include "ib_types.h"\n\n'
        + "".join(parts)
        + f"\nstatic const ib_dof_data ib_dofs[2] = {{\n  {inits[0]},\n  {inits[1]}}};\n"
        + f"static const ib_param ib_params[IB_N_PARAMS] = {{\n  {prm}}};\n"
        + "static const char *ib_in_names[] = {" + ", ".join(f'"{n}"' for n in ins) + "};\n"
        + "static const char *ib_in_units[] = {" + ", ".join(f'"{u}"' for u, _ in ins.values()) + "};\n")


def compile_native(sources: Path, binary: Path, *, cc: str = "cc") -> None:
    """Compile the sources into a shared library (C99, -O2, libm only)."""
    binary.parent.mkdir(parents=True, exist_ok=True)
    cmd = [cc, "-std=c99", "-O2", "-fPIC", "-shared", "-Wall", "-Wextra", "-Werror=implicit-function-declaration",
           "-I", str(sources), "-I", str(fmi2_headers_dir()), str(sources / "infinite_beam.c"), "-o", str(binary),
           "-lm"]
    try:
        r = subprocess.run(cmd, capture_output=True, text=True)
    except FileNotFoundError:
        raise ParameterError(f"no C compiler {cc!r} found: the native FMU needs one at build time "
                             "(e.g. apt-get install gcc)") from None
    if r.returncode != 0:
        raise ParameterError(f"compiling the native FMU failed:\n{' '.join(cmd)}\n{r.stderr}")


def build_native_fmu(causality: str = "admittance", out=None, *, params: dict | None = None) -> Path:
    """Build a native FMU (no Python at run time) for fixed parameters.

    Parameters
    ----------
    causality : {"admittance", "impedance"}
    out : path, optional
        Target file (``.fmu``) or folder; default ``fmu/dist/<identifier>.fmu``
        (``./<identifier>.fmu`` outside a source tree).
    params : dict, optional
        Changes to the FMU parameters (names of ``fmu_port.PARAMETERS``, SI
        units), validated as the pythonfmu FMU validates them.

    Returns
    -------
    Path of the FMU. A fit that misses its tolerance warns (``RuntimeWarning``),
    as the library's fits do.
    """
    import fmpy

    if causality not in NATIVE_NAMES:
        raise ParameterError(f"causality must be one of {tuple(NATIVE_NAMES)}; received {causality!r}")
    port = PortModel(causality)
    for name, value in (params or {}).items():
        port.set_parameter(name, value)
    p = port.validated()
    if p["history"] != 1 and p["model"] == 2:
        raise ParameterError("parameter history [-]: the native FMU implements the fast history only (1); "
                             f"received {p['history']}")
    bds = build_boundaries(p, causality)
    ident = NATIVE_NAMES[causality]
    header = model_header(p, causality, bds)
    digest = hashlib.sha256(header.encode()).hexdigest()
    guid = str(uuid.UUID(digest[:32]))
    header = (f"/* generated by infinite-beam build-fmu --native: {causality}, do not edit */\n"
              f"#define IB_GUID \"{{{guid}}}\"\n#define IB_MODEL_HASH 0x{digest[:16]}ULL\n" + header)
    out = _target(out, ident)
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        src = root / "sources"
        src.mkdir()
        for f in ("ib_types.h", "infinite_beam.c"):
            shutil.copy(native_sources_dir() / f, src / f)
        (src / "ib_model.h").write_text(header)
        compile_native(src, root / "binaries" / fmpy.platform / (ident + fmpy.sharedLibraryExtension))
        xml = model_description(causality, p, identifier=ident, guid="{" + guid + "}",
                                parameters=parameter_list(causality), vr_in=VR_IN, vr_out=VR_OUT,
                                step=DEFAULT_STEP, stop=STOP_TIME)
        (root / "modelDescription.xml").write_text(xml)
        out.parent.mkdir(parents=True, exist_ok=True)
        with zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as z:
            for f in sorted(root.rglob("*")):
                if f.is_file():
                    z.write(f, f.relative_to(root).as_posix())
    return out


def _target(out, ident) -> Path:
    if out is None:
        from .build import fmu_dir

        try:
            return fmu_dir() / "dist" / f"{ident}.fmu"
        except ParameterError:
            return Path.cwd() / f"{ident}.fmu"
    out = Path(out)
    return out if out.suffix == ".fmu" else out / f"{ident}.fmu"



def compile_c_host(exe: Path, *, cc: str = "cc") -> Path:
    """Compile the minimal C master ``fmu/native/fmu_host.c`` (dlopen, no Python)."""
    exe = Path(exe)
    exe.parent.mkdir(parents=True, exist_ok=True)
    cmd = [cc, "-std=c99", "-D_POSIX_C_SOURCE=200809L", "-O2", "-I", str(fmi2_headers_dir()),
           str(native_sources_dir() / "fmu_host.c"), "-o", str(exe), "-ldl", "-lpthread", "-lm"]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise ParameterError(f"compiling the C host failed:\n{' '.join(cmd)}\n{r.stderr}")
    return exe


def run_in_c_host(host: Path, fmu: Path, *, dt: float, n_steps: int, start_time: float = 0.0,
                  n_outputs: int = 1) -> np.ndarray:
    """Run a native FMU in the C host, in a process without Python variables;
    returns rows (t, outputs...) after each step."""
    import os

    from fmpy import read_model_description

    with tempfile.TemporaryDirectory() as tmp:
        with zipfile.ZipFile(fmu) as z:
            z.extractall(tmp)
        md = read_model_description(tmp)
        env = {k: v for k, v in os.environ.items() if not k.startswith("PYTHON") and k != "LD_PRELOAD"}
        r = subprocess.run([str(host), "run", tmp, md.coSimulation.modelIdentifier, md.guid, repr(dt),
                            str(n_steps), repr(start_time), str(n_outputs)], capture_output=True, text=True,
                           env=env)
    if r.returncode != 0:
        raise ParameterError(f"the C host failed: {r.stderr[-500:]}")
    return np.loadtxt(r.stdout.splitlines(), delimiter=",", ndmin=2)
