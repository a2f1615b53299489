"""A clean process exit for a host that ran a pythonfmu FMU (Linux).

pythonfmu 0.7's binary keeps its interpreter state in a global
``std::shared_ptr`` and also resets that pointer in a library destructor
(``onLibraryUnload`` -> ``finalizePythonInterpreter``). At process exit the
C++ static destructor releases the pointer first and the library destructor
then releases the same control block again: a double free, which glibc
reports as "corrupted double-linked list" (SIGABRT) in some runs and which
valgrind shows as an invalid read in ``finalizePythonInterpreter``.

The binary exports ``finalizePythonInterpreter``. Called once while the
process is still whole — a Python ``atexit`` handler of the host's own
interpreter — it drops the state then; at exit both destructors find an
empty pointer and do nothing. Only on Linux (on Windows the library's
``DllMain`` runs before the static destructors, so there is no double free),
and from Python only when the interpreter is the host's own (its main thread
is the process's main thread). When pythonfmu itself started the interpreter
(a C host), releasing the state from Python would finalise the interpreter
the call runs in; there ``finalizePythonInterpreter`` itself is
registered with the C library's exit handlers instead (``_release_at_c_exit``).
The environment variable ``INFINITE_BEAM_EXIT_GUARD=0`` turns the guard off
(to measure what it prevents: tests/benchmarks/pythonfmu_exit.py).

Module order (a known weakness, measured): in a C host the guard's
finalisation is a full ``Py_FinalizeEx``, whose last garbage collection
clears scipy's ``_uarray`` functions; with ``scipy.signal`` imported when
the FMU loads (``reference.loads`` does) the C host exits cleanly (0 of 52
runs when the guard was made, 8 of 8 clean on 2026-12-17), but with it
imported where it is used the same host crashed in that collection (SIGSEGV
in ``free`` under ``_uarray Function::clear``, 4 of 6 runs). So ``fmu.slave`` imports it at
module level (the library imports it where used, ``reference.loads``); an exit that does not depend on the modules loaded
(skipping the finalisation in a C host) is still to be found. Measured the
same day with the C host of tests/test_fmu.py, 2000 steps, fresh processes:
0 of 30 crashes at exit with the interpreter the tests ran in, but 3 of 30
when the packages come from a virtual environment over that interpreter
(7 of 30 with the code of 2babf45; a ``gc.freeze`` before the finalisation:
5 of 40) — the guard does not yet make a C host's exit safe there.
"""
from __future__ import annotations

import atexit
import ctypes
import os
import sys
import threading
from pathlib import Path

__all__ = ["guard_library_exit", "host_owns_interpreter"]

_GUARDED: set[str] = set()


def host_owns_interpreter() -> bool:
    """True when the interpreter runs in the process's main thread (a Python host such as fmpy), False
    when pythonfmu started it in a thread of its own (a C host)."""
    return threading.main_thread().native_id == os.getpid()


def _mapped_binaries(fmu_root: Path) -> list[str]:
    """The shared libraries mapped into this process from ``fmu_root/binaries`` (Linux)."""
    prefix = os.path.realpath(fmu_root / "binaries") + os.sep
    try:
        with open("/proc/self/maps") as f:
            paths = {line.split(None, 5)[-1].strip() for line in f if "/" in line}
    except OSError:
        return []
    return sorted(p for p in paths if os.path.realpath(p).startswith(prefix))


def _release(path: str) -> None:
    try:
        release = getattr(ctypes.CDLL(path), "finalizePythonInterpreter", None)
    except OSError:
        return
    if release is not None:
        release()


def _release_at_c_exit(path: str) -> None:
    """A C host: register ``finalizePythonInterpreter`` itself (a C function, no Python frame) with the C
    library's exit handlers. It runs on the host's thread at exit, before the C++ static destructors
    (registered earlier, when the binary was loaded) and without the interpreter lock held (the host is
    between calls), so pythonfmu's own thread finalises the interpreter as it intends, and both
    destructors then find an empty pointer. The binary is pinned (RTLD_NODELETE) so that the handler
    stays mapped even if the host unloads the FMU."""
    lib = ctypes.CDLL(path, mode=os.RTLD_NOW | os.RTLD_NOLOAD | os.RTLD_NODELETE)
    release = getattr(lib, "finalizePythonInterpreter", None)
    if release is None:
        return
    cxa_atexit = ctypes.CDLL(None).__cxa_atexit
    cxa_atexit.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_void_p]
    cxa_atexit.restype = ctypes.c_int
    cxa_atexit(ctypes.cast(release, ctypes.c_void_p), None, None)


def guard_library_exit(resources) -> list[str]:
    """Register, once per FMU binary, the release of pythonfmu's interpreter state at exit (module
    docstring): at the host interpreter's exit in a Python host, among the C library's exit handlers in
    a C host. ``resources``: the FMU's resources folder (the slave's ``self.resources``). Returns the
    binaries newly guarded (none where it does not apply)."""
    if not sys.platform.startswith("linux") or resources is None or os.environ.get("INFINITE_BEAM_EXIT_GUARD") == "0":
        return []
    new = [p for p in _mapped_binaries(Path(resources).parent) if p not in _GUARDED]
    for path in new:
        _GUARDED.add(path)
        if host_owns_interpreter():
            atexit.register(_release, path)
        else:
            _release_at_c_exit(path)
    return new
