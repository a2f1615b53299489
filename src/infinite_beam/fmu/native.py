"""Native FMU export: the boundary as C99 source, compiled, no Python at run time.

``build_native_fmu`` validates the parameters exactly as the pythonfmu FMU
does (``fmu.port.PortModel``), builds the same library boundaries
(``fmu.parameters.build_boundaries``: fits and discretisation happen here, at
build time), writes what their public ``export()`` gives into ``config.h``
(sizes and constants, the tolerances from the library's settings) and
``model_data.c`` (the arrays, C99 designated initialisers), and compiles them
with the fixed sources in ``fmu/native`` (the Reference-FMUs layout: the model
interface ``model.h``, the models ``port.c`` and ``end.c`` with their types
headers, and the FMI 2.0 shell ``fmi2.c``) into
``binaries/<platform>/<model identifier>.so`` and, where the MinGW-w64 cross
compiler is installed (Debian: ``gcc-mingw-w64-x86-64``), also into
``binaries/win64/<model identifier>.dll``. The FMU carries its sources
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
from .description import model_description
from .description import _tables
from .end_port import EndPortModel
from .parameters import STEP_RTOL, STEP_ULPS, TIME_TOL, build_boundaries, build_end_boundary
from .port import PortModel

__all__ = ["NATIVE_NAMES", "END_NATIVE_NAMES", "COMPONENT_NATIVE_NAMES", "native_parameters", "build_native_fmu", "native_sources_dir",
           "compile_native", "fmi2_headers_dir", "WIN64_CC", "binary_platforms", "build_description"]

#: causality -> model identifier of the native FMU (point port, end)
NATIVE_NAMES = {"admittance": "InfiniteBeamNative", "impedance": "InfiniteBeamImpedanceNative"}
END_NATIVE_NAMES = {"admittance": "InfiniteBeamEndNative", "impedance": "InfiniteBeamEndImpedanceNative"}
#: co-simulation component -> model identifier of its native FMU (docs/cosimulation.md; causality "component")
COMPONENT_NATIVE_NAMES = {"track": "InfiniteBeamTrackNative", "vehicle": "InfiniteBeamVehicleNative"}
#: value references: parameters 0.., inputs and outputs from these; FMI 3.0 arrays (the end's) from VR_ARR
VR_IN, VR_OUT, VR_ARR = 100, 200, 300
#: FMI 3.0: the independent variable time [s] (get only)
VR_TIME = 99
STOP_TIME = 4.5e-3
#: the cross compiler of the win64 binaries (MinGW-w64; Debian package gcc-mingw-w64-x86-64)
WIN64_CC = "x86_64-w64-mingw32-gcc"
_SUFFIX = {"linux64": ".so", "win64": ".dll", "darwin64": ".dylib"}


def native_sources_dir() -> Path:
    """The fixed C sources (``FIXED_SOURCES``: the model's interface and code, the FMI 2.0 shell)."""
    from .build import fmu_dir

    return fmu_dir() / "native"


def fmi2_headers_dir() -> Path:
    """The standard's FMI 2.0 and FMI 3.0 headers (from fmpy, which ships them)."""
    try:
        import fmpy
    except ImportError:
        raise ParameterError("building a native FMU needs fmpy (for the FMI 2.0 headers): "
                             "pip install fmpy") from None
    d = Path(fmpy.__file__).resolve().parent / "c-code"
    if not (d / "fmi2Functions.h").is_file():
        raise ParameterError(f"the FMI 2.0 headers are not in {d}")
    return d


def parameter_list(causality: str, kind: str = "point") -> list:
    """The parameters of an FMU of this kind and causality, in value-reference order."""
    return [n for n in _tables(kind)[0] if not (causality == "impedance" and n.startswith("pulse_"))]


def _arr(name, values) -> str:
    v = np.asarray(values, dtype=float).ravel()
    if v.size == 0:
        return f"static const double {name}[1] = {{0.0}};\n"
    body = ",\n  ".join(", ".join(repr(float(x)) for x in v[i:i + 4]) for i in range(0, v.size, 4))
    return f"static const double {name}[{v.size}] = {{\n  {body}}};\n"


def _csr(prefix, rows) -> str:
    """C arrays prefix_ptr, prefix_col, prefix_val of the nonzeros of a matrix's rows (compressed
    sparse rows, row-major order)."""
    rows = np.asarray(rows, dtype=float)
    ptr, col = [0], []
    for row in rows:
        nz = np.flatnonzero(row)
        col += nz.tolist()
        ptr.append(ptr[-1] + nz.size)
    return _ints(prefix + "_ptr", ptr) + _ints(prefix + "_col", col) + _arr(prefix + "_val", rows[rows != 0])


def _init(fields: dict) -> str:
    """A C99 designated initialiser of the fields (name -> C text); the others are zero."""
    return "{" + ", ".join(f".{k} = {v}" for k, v in fields.items()) + "}"


def _frac_data(prefix, e: dict) -> tuple[str, str, int]:
    """C arrays and the ib_frac_data initialiser of one fast-history operator (from its ``export()``)."""
    text = _arr(prefix + "_Cm", e["Cm"]) + _arr(prefix + "_E", e["E"]) + _arr(prefix + "_rB", e["rB"])
    init = _init({"L": e["L"], "scale": repr(e["scale"]), "w0": repr(e["w0"]), "Cm": prefix + "_Cm",
                  "E": prefix + "_E", "rB": prefix + "_rB"})
    return text, init, e["W"] + e["L"]


def _frac_op(prefix, e: dict, nu: float, h: float) -> tuple[str, str, int]:
    """C arrays and the ib_frac_op initialiser (frac.h) of one fractional operator, from its ``export()``:
    its fast history and, with a starting correction, the correction's constants and shadow operator."""
    text, D, nf = _frac_data(prefix + "_D", e)
    f = {"D": D, "h": repr(float(h)), "nu": repr(float(nu))}
    corr = e["correction"]
    if corr is not None:
        t, f["S"], nf2 = _frac_data(prefix + "_S", corr["shadow"])
        text += t
        nf = max(nf, nf2)
        f.update({"has_corr": 1, "gamma": repr(corr["gamma"]), "exact_coef": repr(corr["exact_coef"]),
                  "rho": repr(corr["rho"]), "h_gamma": repr(corr["h_gamma"])})
    return text, _init(f), nf


def _dof_data(name, bd) -> tuple[str, str, int, int]:
    """C arrays and the ib_dof_data initialiser of one boundary, from its public ``export()``."""
    e = bd.export()
    n = e["n"]
    if e["model"] == "timoshenko":
        f = {"n": n, "d": repr(e["d"]), "spring": repr(e["spring"]), "h": repr(e["h"])}
        if e["causality"] == "admittance":
            return _csr(name, e["held_input_kernel"]), _init(
                {"kind": "IB_TIM_ADM", **f, **{k: f"{name}_{k}" for k in ("ptr", "col", "val")}}), n, 1
        # Phi of the modal rational part is block diagonal: compressed, as the admittance kernel
        text = _csr(name, e["Phi"]) + "".join(_arr(name + "_" + k, e[k]) for k in ("G0", "G1", "C"))
        return text, _init({"kind": "IB_TIM_IMP", **f, **{k: f"{name}_{k}" for k in ("ptr", "col", "val", "G0", "G1", "C")}}), n, 1
    text = ""
    f = {"kind": "IB_EB", "n": n, "spring": repr(e["spring"]), "c": repr(e["c"]),
         "cg1": repr(e["cg1"]), "bdf2": int(e["bdf2"]), "h": repr(e["h"])}
    if n:  # the G0 slot holds G0 - G1, the G1 slot G1 (the linear step's columns, stepping.RationalPart)
        text = "".join(_arr(f"{name}_{k}", a) for k, a in zip(("Phi", "G0", "G1", "C"), e["rational"]))
        f.update({k: f"{name}_{k}" for k in ("Phi", "G0", "G1", "C")})
    t, f["F"], nf = _frac_op(name, e["fractional"], e["nu"], e["h"])
    text += t
    if e["held"] is not None:
        text += _arr(name + "_Hm", e["held"]["Dm"])
        f.update({"has_held": 1, "H": _init({"p": 1, "Dm": name + "_Hm"})})
    return text, _init(f), n, nf


def _common_config(p, causality, kind, nz, nf) -> str:
    """The defines every native FMU has: sizes, causality, step, value references and the library's
    own tolerances and fast-history sizes (one source of truth)."""
    from ..fractional import N_BATCH, N_LOCAL
    from ..ports.held_load import N_HELD
    from .description import arrays

    ins, outs = _tables(kind)[1][causality]
    # the fast history's ring is always sized (a Timoshenko build never runs its loops, but a compiler
    # that sees them index beyond a shorter array warns of undefined behaviour)
    nf = max(nf, N_LOCAL + N_BATCH)
    one_step = kind in COMPONENT_NATIVE_NAMES
    return (
        f"#define IB_MODEL_TYPES \"{_MODELS[kind][0]}\"\n"
        f"#define IB_NZ_MAX {nz + 1}\n#define IB_FZ_MAX {nf}\n"
        f"#define IB_CAUSALITY {CAUSALITY_CODES[causality]}\n"
        f"#define IB_ONE_STEP {int(one_step)}  /* 1: dt = h only (a co-simulation component's coupling) */\n"
        f"#define IB_HAS_JACOBIAN {int(not one_step)}  /* directional derivatives of the step */\n"
        f"#define IB_H {float(p['h'])!r}\n"
        f"#define IB_VR_IN {VR_IN}\n#define IB_VR_OUT {VR_OUT}\n#define IB_VR_TIME {VR_TIME}\n"
        f"#define IB_VR_ARR {VR_ARR}\n#define IB_N_ARRAYS {len(arrays(kind, causality))}\n"
        f"#define IB_N_IN {len(ins)}\n#define IB_N_OUT {len(outs)}\n"
        f"#define IB_N_PARAMS {len(parameter_list(causality, kind))}\n"
        f"#define IB_N_LOCAL {N_LOCAL}  /* fractional.N_LOCAL: exact local window of the fast history */\n"
        f"#define IB_N_BATCH {N_BATCH}  /* fractional.N_BATCH: values folded into the exponentials together */\n"
        f"#define IB_N_HELD {N_HELD}  /* ports.held_load.N_HELD: jumps of the held load the correction keeps */\n"
        f"#define IB_STEP_RTOL {STEP_RTOL!r}  /* parameters.STEP_RTOL: dt = n h within this relative tolerance */\n"
        f"#define IB_STEP_ULPS {STEP_ULPS}  /* parameters.STEP_ULPS: ... plus this many ulp of |t| + dt */\n"
        f"#define IB_TIME_TOL {TIME_TOL!r}  /* parameters.TIME_TOL: the communication point within this * h */\n")


def _array_data(kind, causality) -> str:
    """The FMI 3.0 array variables (``description.arrays``) as ib_arrays (model_data.c; the FMI 2.0 shell
    ignores it)."""
    from .description import arrays

    rows = [f"{{{len(el)}, {int(role == 'output')}, {{{', '.join(str(i) for i in el)}}}}}"
            for _, _, role, el, _, _ in arrays(kind, causality)]
    return (f"const ib_array ib_arrays[IB_N_ARRAYS > 0 ? IB_N_ARRAYS : 1] = {{{', '.join(rows) or '{0, 0, {0}}'}}};\n")


def _common_data(p, causality, kind) -> str:
    """The parameter table, the input names and units and the FMI 3.0 arrays (model_data.c)."""
    table = _tables(kind)[0]
    names = parameter_list(causality, kind)
    prm = ",\n  ".join(
        f'{{"{n}", "{table[n].unit}", "{table[n].description}", {1 if table[n].type == "Integer" else 0}, '
        f'{float(p[n])!r}}}' for n in names)
    ins = _tables(kind)[1][causality][0]
    return (f"const ib_param ib_params[IB_N_PARAMS] = {{\n  {prm}}};\n"
            + "const char *const ib_in_names[IB_N_IN] = {" + ", ".join(f'"{n}"' for n in ins) + "};\n"
            + "const char *const ib_in_units[IB_N_IN] = {" + ", ".join(f'"{u}"' for u, _ in ins.values()) + "};\n"
            + _array_data(kind, causality))


def model_config(p: dict, causality: str, bds, kind: str = "point") -> tuple[str, str]:
    """The generated ``config.h`` (sizes and constants; without its hash and GUID lines) and
    ``model_data.c`` (the arrays) of a native FMU of this kind ("point", "end", or a co-simulation
    component "track" or "vehicle": ``bds`` is then its initialised model)."""
    if kind == "end":
        return _end_config(p, causality, bds["end"])
    if kind in COMPONENT_NATIVE_NAMES:
        return _component_config(p, kind, bds)
    parts, inits, nz, nf = [], [], 1, 1
    for dof, bd in bds.items():
        text, init, n, f = _dof_data("ib_" + dof, bd)
        parts.append(text)
        inits.append(init)
        nz, nf = max(nz, n), max(nf, f)
    pulse = (p["pulse_impulse"], p["pulse_duration"]) if causality == "admittance" else (0.0, 1.0)
    config = (_common_config(p, causality, kind, nz, nf)
              + f"#define IB_PULSE_IMPULSE {float(pulse[0])!r}\n#define IB_PULSE_DURATION {float(pulse[1])!r}\n")
    data = ('#include "model.h"\n\n' + "".join(parts)
            + f"\nconst ib_dof_data ib_dofs[2] = {{\n  {inits[0]},\n  {inits[1]}}};\n" + _common_data(p, causality, kind))
    return config, data


def _ints(name, values) -> str:
    body = ", ".join(str(int(v)) for v in values) or "0"
    return f"static const int {name}[{max(len(values), 1)}] = {{{body}}};\n"


def _mat(a) -> str:
    return "{" + ", ".join(repr(float(x)) for x in np.asarray(a, dtype=float).ravel()) + "}"


def _end_config(p, causality, bd) -> tuple[str, str]:
    """config.h and model_data.c of the end FMU, from ``TimoshenkoEnd.export()`` or
    ``EulerBernoulliEnd.export()``."""
    e = bd.export()
    pulses = ((p["pulse_impulse"], p["pulse_moment_impulse"], p["pulse_duration"]) if causality == "admittance"
              else (0.0, 0.0, 1.0))
    if e["model"] == "timoshenko":
        arrays, init, nz, nf, n_ops = _tim_end_data(e)
    else:
        arrays, init, nz, nf, n_ops = _eb_end_data(e)
    config = (_common_config(p, causality, "end", nz, nf)
              + f"#define IB_END_OPS {n_ops}\n"
              + f"#define IB_PULSE_IMPULSE {float(pulses[0])!r}\n#define IB_PULSE_MOMENT_IMPULSE {float(pulses[1])!r}\n"
              f"#define IB_PULSE_DURATION {float(pulses[2])!r}\n")
    data = ('#include "model.h"\n\n' + arrays + f"\nconst ib_end_data ib_end = {init};\n"
            + _common_data(p, causality, "end"))
    return config, data


def _tim_end_data(e: dict) -> tuple:
    """The Timoshenko end's arrays and ib_end_data initialiser: the kernel's z' rows (the modes' as pairs,
    the others compressed), its y rows with the lagged history force's product (``post``), the 2 x 2
    matrices."""
    m = e["m"]
    rows = e["K"][np.r_[0:m, m + 4:m + 6]]  # z' and y (the four rows between are zero)
    lag = rows[m:, :m] @ rows[:m]  # the trial commit and the history force's y rows in one product
    rows = rows.copy()
    if e["causality"] == "admittance":  # its load is held over the step (du = 0): those columns add exact zeros
        rows[:, m + 2:m + 4] = 0.0
    # the modes' rows (two state columns: their 2 x 2 or 1 x 1 block; two input columns: the admittance end's
    # load, or the impedance end's u0 and du of the mode's channel) as pairs, summed in column order as the
    # compressed rows are (a zero column fills a row with fewer entries: it adds an exact zero)
    pair_row, pair_col, pair_in, pair_val = [], [], [], []
    for r in range(m):
        state, inputs = np.flatnonzero(rows[r, :m]), np.flatnonzero(rows[r, m:])
        if 1 <= state.size <= 2 and inputs.size <= 2:
            st = [int(c) for c in state] + [int(c) for c in range(m) if c not in state][:2 - state.size]
            ins = [int(i) for i in inputs] + [j for j in range(4) if j not in inputs][:2 - inputs.size]
            st.sort(), ins.sort()
            pair_row.append(r), pair_col.append(st), pair_in.append(ins)
            pair_val.append([rows[r, st[0]], rows[r, st[1]], rows[r, m + ins[0]], rows[r, m + ins[1]]])
            rows[r] = 0.0  # (the compressed rows keep the others: [w, phi], dense)
    z_rows = rows[:m]
    split = np.cumsum([0] + [np.count_nonzero(r) for r in z_rows[:-1]]) + [np.count_nonzero(r[:m]) for r in z_rows]
    # the y rows and the lagged history force's, interleaved (m, 4): each kernel product and super-element
    # reads them in one pass over z
    post = np.column_stack([rows[m, :m], rows[m + 1, :m], lag[0, :m], lag[1, :m]])
    arrays = (_csr("ib_end", z_rows) + _ints("ib_end_split", split) + _arr("ib_end_lag", lag.ravel())
              + _arr("ib_end_post", post.ravel()) + _arr("ib_end_post_in", rows[m:, m:m + 4].ravel())
              + _ints("ib_end_pair_row", pair_row) + _ints("ib_end_pair_col", np.ravel(pair_col))
              + _ints("ib_end_pair_in", np.ravel(pair_in)) + _arr("ib_end_pair_val", pair_val))
    init = _init({"model": "IB_END_TIM", "m": m, "ptr": "ib_end_ptr", "col": "ib_end_col", "val": "ib_end_val",
                  "split": "ib_end_split", "n_pair": len(pair_row), "pair_row": "ib_end_pair_row",
                  "pair_col": "ib_end_pair_col", "pair_in": "ib_end_pair_in", "pair_val": "ib_end_pair_val",
                  "lag": "ib_end_lag", "post": "ib_end_post", "post_in": "ib_end_post_in", "Dinv": _mat(e["Dinv"]),
                  "D": _mat(e["D"]), "EK": _mat(e["EK"]),
                  "Keff": _mat(e["K_eff"]), "Klag": _mat(e["K_lag"]), "h": repr(float(e["h"]))})
    return arrays, init, m, 1, 1


#: the Euler-Bernoulli end's operators in the order of end_types.h (IB_OP_*)
_EB_END_OPS = ("w15", "w1", "p1", "p05")


def _eb_end_data(e: dict) -> tuple:
    """The Euler-Bernoulli end's arrays and ib_end_data initialiser: the four fractional operators
    (frac.h), the rational part (row-major), the asymptote's coefficients and the end springs."""
    n, c, arrays, ops, nf = e["n"], e["c"], "", [], 1
    for k in _EB_END_OPS:
        nu, fe = e["ops"][k]
        text, init, f = _frac_op(f"ib_end_{k}", fe, nu, e["h"])
        arrays += text
        ops.append(init)
        nf = max(nf, f)
    fields = {"model": "IB_END_EB", "h": repr(float(e["h"])), "n": n, "Ks": _mat(e["Ks"]), "Klag": _mat(e["K_lag"]),
              "c11": repr(float(c[0, 0])), "c12": repr(float(c[0, 1])), "c22": repr(float(c[1, 1])),
              "CG1": _mat(e["rational"]["CG_new"] if n else np.zeros((2, 2))),
              "ops": "{" + ", ".join(ops) + "}"}
    if e["held"] is not None:  # (the admittance end)
        arrays += _arr("ib_end_Hm", e["held"]["Dm"])
        fields["H"] = _init({"p": 2, "Dm": "ib_end_Hm"})
    if n:  # the columns of q_{n-1}, q_{n-2} and q_n (G0, G2, G1 slots; stepping.RationalPart, quadratic)
        r = e["rational"]
        for k, a in (("Phi", r["Phi"]), ("G0", r["G_prev"]), ("G2", r["G_prev2"]), ("G1", r["G_new"]), ("C", r["C"])):
            arrays += _arr(f"ib_end_{k}", a)
            fields[k] = f"ib_end_{k}"
    return arrays, _init(fields), max(n, 1), nf, len(_EB_END_OPS)


def _io_defines(kind, causality) -> str:
    """IB_IN_<name> and IB_OUT_<name>: the index of every input and output (the component models
    address them by name)."""
    ins, outs = _tables(kind)[1][causality]
    return "".join(f"#define IB_IN_{n} {k}\n" for k, n in enumerate(ins)) + \
        "".join(f"#define IB_OUT_{n} {k}\n" for k, n in enumerate(outs))


def _component_config(p, kind, model) -> tuple[str, str]:
    """config.h and model_data.c of a co-simulation component (``cosim.models``: the track section or
    the vehicle), from its public ``export()``."""
    e = model.export()
    config = _common_config(p, "component", kind, 0, 1) + _io_defines(kind, "component")
    if kind == "vehicle":
        n_q, n_c = e["n_q"], e["n_c"]
        G, G0, G1 = (np.zeros((n_q, 2)), np.zeros((2, 2)), np.zeros((2, 2)))
        G[:, :n_c], G0[:n_c, :n_c], G1[:n_c, :n_c] = e["G"], e["G0"], e["G1"]
        cdof = list(e["cdof"]) + [0] * (2 - n_c)
        fields = {"n_q": n_q, "n_c": n_c, **{k: _mat(e[k]) for k in ("A_inv", "M", "C", "f", "hold", "q_static")},
                  "G": _mat(G), "cdof": "{" + ", ".join(str(int(c)) for c in cdof) + "}", "G0": _mat(G0),
                  "G1": _mat(G1), "h": repr(float(e["h"])), "ramp": repr(float(e["ramp"])),
                  "implicit": int(e["implicit"])}
        data = '#include "model.h"\n\n' + f"const ib_vehicle_data ib_vehicle = {_init(fields)};\n"
        return config, data + _common_data(p, "component", kind)
    k = e["kernel"]
    if k["window"] > 2 * 64 + 2 or k["degree"] >= 64:
        raise ParameterError(f"the contact kernel's window ({k['window']} DOFs) is wider than the native track FMU "
                             "takes (130): a contact width of at most about 9 elements")
    ci, cj, cv = e["C"]
    arrays = (_arr("ib_t_L", e["L"]) + _arr("ib_t_R", e["R"]) + _arr("ib_t_dinv", e["dinv"]) + _arr("ib_t_Mb", e["Mb"])
              + _ints("ib_t_ci", ci) + _ints("ib_t_cj", cj) + _arr("ib_t_cv", cv) + _ints("ib_t_pos", e["pos"])
              + _arr("ib_t_Z", e["Z"]) + _arr("ib_t_table", k["table"]) + _arr("ib_t_Nw", k["Nw"])
              + _arr("ib_t_xi", k["xi"]))
    fields = {"nb": e["nb"], "L": "ib_t_L", "R": "ib_t_R", "dinv": "ib_t_dinv", "Mb": "ib_t_Mb",
              "n_c_entries": len(cv), "ci": "ib_t_ci", "cj": "ib_t_cj", "cv": "ib_t_cv", "pos": "ib_t_pos",
              "end_pos": "{" + ", ".join(str(int(x)) for x in e["end_pos"]) + "}", "Z": "ib_t_Z", "ZE": _mat(e["ZE"]),
              "h": repr(float(e["h"])), "length": repr(float(e["length"])),
              **{n: int(k[n]) for n in ("n_el", "n_window", "window", "degree")},
              **{n: repr(float(k[n])) for n in ("l", "width", "radius", "local_compliance")},
              "table": "ib_t_table", "Nw": "ib_t_Nw", "xi": "ib_t_xi", "n_c": e["n_c"],
              "x0": repr(float(e["x0"])), "speed": repr(float(e["speed"])),
              "offset": _mat(list(e["offsets"]) + [0.0] * (2 - e["n_c"])), "k_H": repr(float(e["k_H"])),
              "irregularity": e["irregularity"], **{n: repr(float(e[n])) for n in ("x_irr", "alpha", "ramp_length",
                                                                                   "depth", "dip_length")},
              "contact_implicit": int(e["contact_implicit"]), "ends_implicit": int(e["ends_implicit"])}
    if e["KD"] != 4:
        raise ParameterError(f"the track's band must be 4 (track_types.h IB_KD); received {e['KD']}")
    config += f"#define IB_NB {e['nb']}\n#define IB_WINDOW {k['window']}\n"
    data = '#include "model.h"\n\n' + arrays + f"\nconst ib_track_data ib_track = {_init(fields)};\n"
    return config, data + _common_data(p, "component", kind)


#: causality -> IB_CAUSALITY (config.h): the ports' two, and a co-simulation component's none
CAUSALITY_CODES = {"admittance": 1, "impedance": 2, "component": 0}
#: the FMI shell of each FMI version (the same models under both)
SHELLS = {2: "fmi2.c", 3: "fmi3.c"}
_MODELS = {"point": ("port_types.h", "port.c"), "end": ("end_types.h", "end.c"),
           "track": ("track_types.h", "track.c"), "vehicle": ("vehicle_types.h", "vehicle.c")}
#: (kind, FMI version) -> the fixed C sources (``native_sources_dir``; config.h and model_data.c are
#: generated), and the C files compiled, as the FMU lists them
FIXED_SOURCES = {(kind, v): ("model.h", "shell.h", "frac.h", "held.h", *files, shell) for kind, files in _MODELS.items()
                 for v, shell in SHELLS.items()}
C_FILES = {(kind, v): (shell, files[1], "model_data.c") for kind, files in _MODELS.items()
           for v, shell in SHELLS.items()}
#: FMI 2.0 platform folder -> FMI 3.0 platform tuple (binaries/<tuple>/)
PLATFORM_TUPLES = {"linux64": "x86_64-linux", "win64": "x86_64-windows", "darwin64": "x86_64-darwin"}


def compile_native(sources: Path, binary: Path, *, cc: str = "cc", kind: str = "point",
                   target: str | None = None, fmi: int = 2) -> None:
    """Compile the sources into a shared library (C99, -O2, libm only); ``target`` "win64" cross-compiles
    a DLL with ``cc`` (the MinGW-w64 compiler), linking libgcc statically (it imports KERNEL32 and msvcrt
    only)."""
    binary.parent.mkdir(parents=True, exist_ok=True)
    flags = ["-static-libgcc"] if target == "win64" else ["-fPIC"]
    cmd = [cc, "-std=c99", "-O2", *flags, "-shared", "-fvisibility=hidden", "-Wall", "-Wextra",
           "-Werror=implicit-function-declaration", "-I", str(sources), "-I", str(fmi2_headers_dir()),
           *(str(sources / f) for f in C_FILES[kind, fmi]), "-o", str(binary), "-lm"]
    try:
        r = subprocess.run(cmd, capture_output=True, text=True)
    except FileNotFoundError:
        raise ParameterError(f"no C compiler {cc!r} found: the native FMU needs one at build time "
                             "(e.g. apt-get install gcc)") from None
    if r.returncode != 0:
        raise ParameterError(f"compiling the native FMU failed:\n{' '.join(cmd)}\n{r.stderr}")


def binary_platforms(platforms=None) -> tuple[str, ...]:
    """The platforms a native FMU gets binaries for: this machine's, and win64 where the MinGW-w64
    cross compiler is installed (``None``, the default); or exactly those named (a compiler missing for
    one of them is an error)."""
    import fmpy

    if platforms is None:
        return (fmpy.platform,) + (("win64",) if fmpy.platform == "linux64" and shutil.which(WIN64_CC) else ())
    platforms = tuple(dict.fromkeys(platforms))
    for name in platforms:
        if name not in (fmpy.platform, "win64") or (name == "win64" and fmpy.platform != "linux64"):
            raise ParameterError(f"platform must be this machine's ({fmpy.platform}) or win64 (cross-compiled "
                                 f"on linux64); received {name!r}")
        if name == "win64" and name != fmpy.platform and shutil.which(WIN64_CC) is None:
            raise ParameterError(f"the win64 binary needs the MinGW-w64 cross compiler {WIN64_CC} "
                                 "(Debian: apt-get install gcc-mingw-w64-x86-64)")
    return platforms


def native_parameters(kind: str, causality: str, params: dict | None = None) -> dict:
    """The validated parameters of a native FMU of this kind and causality (the pythonfmu FMU's checks,
    and what the native runtime implements); ParameterError naming the first it refuses."""
    if kind in COMPONENT_NATIVE_NAMES:
        return _component_parameters(kind, causality, params)
    names = NATIVE_NAMES if kind == "point" else END_NATIVE_NAMES if kind == "end" else None
    if names is None:
        raise ParameterError(f"native FMU kind must be one of {('point', 'end', *COMPONENT_NATIVE_NAMES)}; "
                             f"received {kind!r}")
    if causality not in names:
        raise ParameterError(f"causality must be one of {tuple(names)}; received {causality!r}")
    port = (PortModel if kind == "point" else EndPortModel)(causality)
    for name, value in (params or {}).items():
        if name not in port.PARAMETERS:
            raise ParameterError(f"{name} is not a parameter of the {'point' if kind == 'point' else 'end'} FMU; "
                                 f"its parameters: {', '.join(port.PARAMETERS)}")
        port.set_parameter(name, value)
    p = port.validated()
    if kind == "point" and p["history"] != 1 and p["model"] == 2:
        raise ParameterError("parameter history [-]: the native FMU implements the fast history only (1); "
                             f"received {p['history']}")
    if kind == "end" and p["model"] == 2 and p["history"] != 1:
        raise ParameterError("parameter history [-]: the native Euler-Bernoulli end implements the fast history "
                             f"only (1); received {p['history']}")
    return p


def _component_parameters(kind, causality, params) -> dict:
    """The validated parameters of a co-simulation component's native FMU (causality "component")."""
    from .component import component
    from .parameters import validated

    if causality != "component":
        raise ParameterError(f"causality of the {kind} FMU must be 'component'; received {causality!r}")
    m = component(kind)
    for name, value in (params or {}).items():
        if name not in m.PARAMETERS:
            raise ParameterError(f"{name} is not a parameter of the {kind} FMU; its parameters: {', '.join(m.PARAMETERS)}")
        m.set_parameter(name, value)
    return validated(m.params, m.PARAMETERS)


def _boundaries(p, causality, kind, stiffness) -> tuple:
    """(the boundaries to export, the note on a stiffness of the user's own for the description); a
    co-simulation component: its initialised model (which refuses what its FMU would refuse)."""
    if kind in COMPONENT_NATIVE_NAMES:
        if stiffness is not None:
            raise ParameterError(f"the {kind} FMU takes no stiffness table")
        from .component import component

        m = component(kind)
        for name, value in p.items():
            m.set_parameter(name, value)
        m.initialize(0.0)
        return m, ""
    if kind == "point":
        bds = build_boundaries(p, causality, force=stiffness)
        return bds, "" if stiffness is None else (f"force port: the point stiffness {stiffness.name} (fit M = "
                                                  f"{bds['force'].fit.order}), moment port: the beam's")
    bds = build_end_boundary(p, causality, table=stiffness)
    return bds, "" if stiffness is None else (f"the end stiffness of the table {Path(stiffness).name} (fit M = "
                                              f"{bds['end'].fit.order}; its asymptote the rail's)")


def build_native_fmu(causality: str = "admittance", out=None, *, params: dict | None = None,
                     kind: str = "point", platforms=None, fmi: int = 2, stiffness=None) -> Path:
    """Build a native FMU (no Python at run time) for fixed parameters.

    Parameters
    ----------
    causality : {"admittance", "impedance", "component"}
        The port's causality; "component" for the co-simulation's track and vehicle.
    out : path, optional
        Target file (``.fmu``) or folder; default ``fmu/dist/<identifier>.fmu``
        (``./<identifier>.fmu`` outside a source tree).
    params : dict, optional
        Changes to the FMU parameters (names of ``fmu.parameters.PARAMETERS``, or of
        ``END_PARAMETERS`` for the end; SI units), validated as the pythonfmu FMU
        validates them.
    kind : {"point", "end", "track", "vehicle"}
        The point port (both DOFs), the semi-infinite beam end (the 2 x 2 port;
        both beam models; the impedance end with its super-element outputs), or a
        co-simulation component (``cosim.models``: the track section, the vehicle;
        causality "component"; docs/cosimulation.md).
    platforms : sequence of str, optional
        Binaries to build (``binary_platforms``): default this machine's, plus win64 where the
        MinGW-w64 cross compiler is installed.
    fmi : {2, 3}
        The FMI version: 2.0 (default) or 3.0 co-simulation (the same model and numbers; FMI 3.0
        declares the internal step as ``fixedInternalStepSize``; binaries in ``binaries/<platform
        tuple>``, the sources listed in ``sources/buildDescription.xml``).
    stiffness : point_stiffness.PointStiffness or path, optional
        The point FMU's force port from this stiffness (a function or a table; docs/user-stiffness.md)
        instead of the beam's, fitted now with the FMU's fit parameters (the moment port stays the
        beam's); for the end, the path of an end-stiffness table (``end_table``).

    Returns
    -------
    Path of the FMU. A fit that misses its tolerance warns (``RuntimeWarning``),
    as the library's fits do.
    """
    import fmpy

    if fmi not in SHELLS:
        raise ParameterError(f"FMI version must be one of {tuple(SHELLS)}; received {fmi!r}")
    p = native_parameters(kind, causality, params)
    targets = binary_platforms(platforms)
    bds, note = _boundaries(p, causality, kind, stiffness)
    ident = (NATIVE_NAMES if kind == "point" else END_NATIVE_NAMES if kind == "end" else COMPONENT_NATIVE_NAMES)[
        causality if kind in ("point", "end") else kind]
    config, data = model_config(p, causality, bds, kind)
    digest = hashlib.sha256((config + data).encode()).hexdigest()
    guid = str(uuid.UUID(digest[:32]))
    stamp = f"/* generated by infinite-beam build-fmu --native: {kind} {causality}, do not edit */\n"
    config = (stamp + "#ifndef IB_CONFIG_H\n#define IB_CONFIG_H\n"
              f"#define IB_GUID \"{{{guid}}}\"\n#define IB_MODEL_HASH 0x{digest[:16]}ULL\n" + config + "#endif\n")
    out = _target(out, ident)
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        src = root / "sources"
        src.mkdir()
        for f in FIXED_SOURCES[kind, fmi]:
            shutil.copy(native_sources_dir() / f, src / f)
        (src / "config.h").write_text(config)
        (src / "model_data.c").write_text(stamp + data)
        for target in targets:
            cross = target != fmpy.platform
            folder = target if fmi == 2 else PLATFORM_TUPLES[target]
            compile_native(src, root / "binaries" / folder / (ident + _SUFFIX[target]), kind=kind,
                           cc=WIN64_CC if cross else "cc", target=target, fmi=fmi)
        xml = model_description(causality, p, identifier=ident, guid="{" + guid + "}",
                                parameters=parameter_list(causality, kind), vr_in=VR_IN, vr_out=VR_OUT,
                                step=float(p["h"]), stop=_stop_time(kind, bds), kind=kind, fmi=fmi, note=note)
        if fmi == 3:
            (src / "buildDescription.xml").write_text(build_description(ident, C_FILES[kind, fmi]))
        (root / "modelDescription.xml").write_text(xml)
        out.parent.mkdir(parents=True, exist_ok=True)
        with zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as z:
            for f in sorted(root.rglob("*")):
                if f.is_file():
                    z.write(f, f.relative_to(root).as_posix())
    return out


#: a co-simulation component's DefaultExperiment: at most this many steps of h (fmpy's ``simulate_fmu``
#: steps by h up to 1000 steps and by doubled intervals beyond, which a component, dt = h only, refuses)
COMPONENT_STEPS = 1000


def _stop_time(kind, model) -> float:
    """The DefaultExperiment's stop time [s]: the port's 4.5 ms; a component's COMPONENT_STEPS steps,
    for the track no more than it takes before a wheel would leave the section."""
    if kind not in COMPONENT_NATIVE_NAMES:
        return STOP_TIME
    n = model.steps_on_section() if kind == "track" else None
    return min(COMPONENT_STEPS, COMPONENT_STEPS if n is None else n) * model.h


def build_description(ident: str, files) -> str:
    """FMI 3.0 ``sources/buildDescription.xml``: the C99 files that build the binary; the headers are
    beside them (and the standard FMI 3.0 headers, which every FMI tool ships)."""
    rows = "\n".join(f'      <SourceFile name="{f}"/>' for f in files)
    return ('<?xml version="1.0" encoding="UTF-8"?>\n<fmiBuildDescription fmiVersion="3.0">\n'
            f'  <BuildConfiguration modelIdentifier="{ident}">\n    <SourceFileSet language="C99">\n'
            f'{rows}\n    </SourceFileSet>\n    <Library name="m"/>\n  </BuildConfiguration>\n</fmiBuildDescription>\n')


def _target(out, ident) -> Path:
    if out is None:
        from .build import fmu_dir

        try:
            return fmu_dir() / "dist" / f"{ident}.fmu"
        except ParameterError:
            return Path.cwd() / f"{ident}.fmu"
    out = Path(out)
    return out if out.suffix == ".fmu" else out / f"{ident}.fmu"



def compile_c_host(exe: Path, *, cc: str = "cc", target: str | None = None) -> Path:
    """Compile the minimal C master ``fmu/native/fmu_host.c`` (dlopen, no Python); ``target`` "win64"
    cross-compiles a static ``.exe`` with the MinGW-w64 compiler (run it under Wine: ``run_in_c_host``)."""
    exe = Path(exe)
    exe.parent.mkdir(parents=True, exist_ok=True)
    if target == "win64":
        cmd = [WIN64_CC, "-std=c99", "-O2", "-static", "-I", str(fmi2_headers_dir()),
               str(native_sources_dir() / "fmu_host.c"), "-o", str(exe), "-lpthread", "-lm"]
    else:
        cmd = [cc, "-std=c99", "-D_POSIX_C_SOURCE=200809L", "-O2", "-I", str(fmi2_headers_dir()),
               str(native_sources_dir() / "fmu_host.c"), "-o", str(exe), "-ldl", "-lpthread", "-lm"]
    try:
        r = subprocess.run(cmd, capture_output=True, text=True)
    except FileNotFoundError:
        raise ParameterError(f"no C compiler {cmd[0]!r} found for the C host") from None
    if r.returncode != 0:
        raise ParameterError(f"compiling the C host failed:\n{' '.join(cmd)}\n{r.stderr}")
    return exe


def host_command(host: Path) -> tuple[list[str], dict]:
    """The command prefix and environment that run the C host: directly, or a win64 ``.exe`` under Wine
    (its diagnostics off); no Python variables, no preloaded libraries."""
    import os

    env = {k: v for k, v in os.environ.items() if not k.startswith("PYTHON") and k != "LD_PRELOAD"}
    if Path(host).suffix == ".exe":
        return ["wine", str(host)], {**env, "WINEDEBUG": "-all"}
    return [str(host)], env


def run_in_c_host(host: Path, fmu: Path, *, dt: float, n_steps: int, start_time: float = 0.0,
                  n_outputs: int = 1) -> np.ndarray:
    """Run a native FMU in the C host (a win64 host under Wine), in a process without Python variables;
    returns rows (t, outputs...) after each step."""
    from fmpy import read_model_description

    prefix, env = host_command(host)
    with tempfile.TemporaryDirectory() as tmp:
        with zipfile.ZipFile(fmu) as z:
            z.extractall(tmp)
        md = read_model_description(tmp)
        r = subprocess.run([*prefix, "run", tmp, md.coSimulation.modelIdentifier, md.guid, repr(dt),
                            str(n_steps), repr(start_time), str(n_outputs)], capture_output=True, text=True,
                           env=env)
    if r.returncode != 0:
        raise ParameterError(f"the C host failed: {r.stderr[-500:]}")
    return np.loadtxt(r.stdout.splitlines(), delimiter=",", ndmin=2)
