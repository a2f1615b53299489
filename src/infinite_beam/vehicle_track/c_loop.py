"""The vehicle-track step loop in the project's C (``native/steps.c``): the backend "c" of ``compiled``,
the step of ``numba_loop`` function for function (docs/vehicle-track.md, "Speed").

The source is compiled once per machine with its C compiler (``$CC``, else cc, gcc or clang) into a shared
library in the user's cache (``library_dir``), named by a hash of the source, the compiler and the
flags, and loaded with ctypes, which releases the GIL during the call (a study's worker threads step
cases side by side, as Numba's ``nogil`` loop does). A process that runs it imports neither Numba nor
LLVM: Numba's import and its first load of a cached function took 0.45-0.65 s of every process.
``unavailable()`` says why the loop cannot run here (no compiler, a failed build: the compiler's
message); ``compiled`` then takes Numba's loop, and without Numba the NumPy path runs.
"""
from __future__ import annotations

import ctypes
import hashlib
import os
import re
import shlex
import shutil
import subprocess
import sys
import tempfile
import threading
from pathlib import Path

import numpy as np

__all__ = ["unavailable", "steps", "band_solve", "library_dir", "defines", "FIELDS", "ARGS"]

#: the flags of the build (part of the library's name): -O3 (its vectorised products with M and Newmark's
#: update: the example's loop 9.3-12.4 us a step against -O2's 18.5-19.8, interleaved; Numba's 9.0-11.5), for
#: any CPU of the architecture (a cache shared between machines stays valid), the sums in the source's order
#: (no fast-math: the results equal the NumPy path's to rounding, tests/test_vehicle_track_compiled.py)
FLAGS = ("-std=c99", "-O3", "-fno-math-errno", "-shared")

#: ``ib_loop``'s fields in steps.c, in its order: (name, kind), kind "i" an int64, "d" a double, "I" an int64
#: array, "D" a float64 array
FIELDS = ([(n, "i") for n in ("k0", "k1", "every")] + [("h", "d")]
          + [(n, "i") for n in ("nb", "n_c", "n_q", "n_e", "n_s", "n_dc", "n_cv", "win", "chunk", "n_snap", "n_x",
                                "n_out", "c_band", "behind", "ahead")]
          + [("MT", "D"), ("C_ij", "I"), ("C_v", "D")]
          + [(n, "D") for n in ("L", "R", "dinv", "R0", "Ab", "VL", "VR", "Vdinv", "V0", "SL", "SR", "Sdinv", "SU",
                                "Sb")]
          + [("seg", "I"), ("pos", "I"), ("E_pos", "I"), ("E_H", "D"), ("E_D", "D"), ("E_dc", "I"), ("P_ptr", "I"),
             ("P_rc", "I"), ("P_val", "D"), ("E_s", "D"), ("u", "D"), ("v", "D"), ("a", "D"), ("first", "I"),
             ("N", "D"), ("loc", "D"), ("r", "D"), ("A_inv", "D"), ("Mv", "D"), ("Cv", "D"), ("Gv", "D"),
             ("cdofs", "I"), ("f_sys", "D"), ("hold", "D"), ("ramp_f", "D"), ("kH", "D"), ("qv", "D"),
             ("snap_k", "I"), ("snaps", "D"), ("Fp", "D"), ("F_out", "D"), ("w_out", "D"), ("q_out", "D")])

#: the arguments of ``steps``, those of ``numba_loop._steps`` in its order
ARGS = ("k0", "k1", "every", "h", "MT", "C_ij", "C_v", "c_band", "L", "R", "dinv", "R0", "Ab", "VL", "VR", "Vdinv",
        "V0", "SL", "SR", "Sdinv", "SU", "Sb", "seg", "pos", "E_pos", "E_H", "E_D", "E_dc", "P_ptr", "P_rc", "P_val",
        "E_s", "u", "v", "a", "first", "N", "loc", "r", "A_inv", "Mv", "Cv", "Gv", "cdofs", "f_sys", "hold",
        "ramp_f", "kH", "qv", "snap_k", "snaps", "Fp", "F_out", "w_out", "q_out", "behind", "ahead")

#: what ``ib_steps`` returns when it could not allocate its scratch
NO_MEMORY = -(2 ** 63)

_CT = {"i": ctypes.c_int64, "d": ctypes.c_double, "I": ctypes.POINTER(ctypes.c_int64),
       "D": ctypes.POINTER(ctypes.c_double)}
_DTYPE = {"I": np.dtype(np.int64), "D": np.dtype(np.float64)}


class _Loop(ctypes.Structure):
    _fields_ = [(name, _CT[kind]) for name, kind in FIELDS]


#: a built library's name (``_library_path``; a build in progress has a longer one)
_BUILT = re.compile(r"steps-[0-9a-f]{16}\.(so|dll)")

_lock = threading.Lock()
_state: dict = {}  # "lib": the loaded library, or "why": the reason it cannot be (``_load``, once a process)


def source() -> Path:
    return Path(__file__).with_name("native") / "steps.c"


def library_dir() -> Path:
    """Where the built loop is kept: ``$XDG_CACHE_HOME/infinite-beam/loop`` (``~/.cache/infinite-beam/loop``)."""
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "infinite-beam" / "loop"


#: the compilers looked for on the PATH, in order, when ``$CC`` is not set
COMPILERS = ("cc", "gcc", "clang")


def _compiler() -> list | None:
    """The compiler's command: ``$CC`` split as a shell would (its program found on the PATH), else the first
    of ``COMPILERS`` on the PATH; None if there is none."""
    env = shlex.split(os.environ.get("CC") or "")
    for cc in ([env] if env else [[c] for c in COMPILERS]):
        found = shutil.which(cc[0])
        if found is not None:
            return [found, *cc[1:]]
    return None


def defines() -> tuple:
    """The constants steps.c takes from ``compiled`` (one source for both backends), as -D flags."""
    from . import compiled

    return tuple(f"-D{name}={getattr(compiled, name)}" for name in ("KD", "PW"))


def _flags() -> tuple:
    return FLAGS + defines() + (() if sys.platform == "win32" else ("-fPIC",))


def _library_path(cc: list) -> Path:
    key = hashlib.sha256()
    for part in (source().read_bytes(), " ".join(cc).encode(), " ".join(_flags()).encode(), sys.platform.encode(),
                 os.uname().machine.encode() if hasattr(os, "uname") else b""):
        key.update(part)
        key.update(b"\0")
    suffix = ".dll" if sys.platform == "win32" else ".so"
    return library_dir() / f"steps-{key.hexdigest()[:16]}{suffix}"


def _build(cc: list, target: Path, note=None) -> None:
    """Compile steps.c into ``target`` (written beside it, then renamed: processes that build at once
    each leave a whole library)."""
    if note is not None:
        note("building the C step loop (once per machine: about a second)")
    target.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=target.parent, prefix=target.stem + ".", suffix=target.suffix)
    os.close(fd)
    try:
        out = subprocess.run([*cc, *_flags(), "-o", tmp, str(source()), "-lm"], capture_output=True, text=True,
                             timeout=300)
        if out.returncode != 0:
            message = (out.stderr or out.stdout).strip()[-600:]
            raise OSError(f"{' '.join(cc)} failed to build {source().name}: {message}")
        os.replace(tmp, target)
        for old in target.parent.glob("steps-*" + target.suffix):  # earlier sources' builds (a library a
            if old != target and _BUILT.fullmatch(old.name):           # process has loaded stays mapped; another
                try:                                                   # process's half-written file is left)
                    old.unlink()
                except OSError:
                    pass
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def _load(note=None):
    with _lock:
        if not _state:
            cc = _compiler()
            try:
                if cc is None:
                    raise OSError(f"no C compiler on the PATH ({os.environ.get('CC') or ', '.join(COMPILERS)}; "
                                  "$CC names another)")
                path = _library_path(cc)
                if not path.exists():
                    _build(cc, path, note)
                lib = ctypes.CDLL(str(path))
                lib.ib_steps.argtypes = [ctypes.POINTER(_Loop)]
                lib.ib_steps.restype = ctypes.c_int64
                lib.ib_band_solve.argtypes = [_CT["D"]] * 5 + [ctypes.c_int64] * 2
                lib.ib_band_solve.restype = None
                _state["lib"] = lib
            except (OSError, subprocess.SubprocessError) as exc:
                _state["why"] = f"the C step loop cannot be built here: {exc}"
        return _state.get("lib")


def _library():
    """The loaded library; RuntimeError with the reason where it cannot be built."""
    lib = _load()
    if lib is None:
        raise RuntimeError(_state["why"])
    return lib


def unavailable(note=None) -> str | None:
    """Why the C loop cannot run in this process (None: it can; built first if it is not yet).
    ``note(text)``: told when it is built."""
    _load(note)
    return _state.get("why")


def steps(*args) -> int:
    """``numba_loop._steps`` in C: the same arguments (``ARGS``), the same return value. The arrays must be
    C-ordered of the dtype the loop reads (float64, and int64 for indices): a copy would lose what the
    loop writes, so anything else is refused."""
    lib = _library()
    a = dict(zip(ARGS, args, strict=True))
    sizes = dict(nb=a["dinv"].size, n_c=a["first"].shape[0], chunk=a["first"].shape[1], win=a["N"].shape[2],
                 n_q=a["qv"].shape[1], n_e=a["E_s"].shape[0], n_s=a["E_s"].shape[1], n_dc=a["E_dc"].shape[1],
                 n_cv=a["C_v"].size, n_snap=a["snap_k"].size, n_x=a["snaps"].shape[1], n_out=a["F_out"].shape[1])
    st = _Loop()
    for name, kind in FIELDS:
        if kind in "id":
            setattr(st, name, sizes[name] if name in sizes else a[name])
            continue
        x = a[name]
        if x.dtype != _DTYPE[kind] or not x.flags.c_contiguous:
            raise ValueError(f"the C step loop's {name} must be a C-ordered {_DTYPE[kind]} array; "
                             f"received {x.dtype}, C-ordered {x.flags.c_contiguous}")
        setattr(st, name, x.ctypes.data_as(_CT[kind]))
    out = int(lib.ib_steps(ctypes.byref(st)))
    if out == NO_MEMORY:
        raise MemoryError("the C step loop could not allocate its scratch")
    return out


def band_solve(L, R, dinv, b, y, repeat: int = 1) -> None:
    """y = A^-1 b, ``repeat`` times, for A = U^T U in ``compiled.sweep_rows``'s form (L, R, dinv): one banded
    back-substitution, the yardstick of a step's cost (tests/benchmarks/vehicle_track_speed.py)."""
    lib = _library()
    arrays = (L, R, dinv, b, y)
    if any(x.dtype != np.float64 or not x.flags.c_contiguous for x in arrays) or L.shape != (dinv.size, 5) \
            or R.shape != L.shape or b.shape != dinv.shape or y.shape != dinv.shape:
        raise ValueError("band_solve takes C-ordered float64 arrays L, R (n, 5) and dinv, b, y (n)")
    lib.ib_band_solve(*(x.ctypes.data_as(_CT["D"]) for x in arrays), dinv.size, repeat)
