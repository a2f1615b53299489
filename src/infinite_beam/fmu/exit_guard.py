"""A clean process exit for a Python host that ran a pythonfmu FMU (Linux).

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
empty pointer and do nothing. Only done where it is safe: on Linux (on
Windows the library's ``DllMain`` runs before the static destructors, so
there is no double free) and when the interpreter is the host's own (its
main thread is the process's main thread). When pythonfmu itself started
the interpreter (a C host), releasing the state would finalise the
interpreter the call runs in; nothing is done there (docs/native-fmu.md:
use the native FMU in a C host).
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


def guard_library_exit(resources) -> list[str]:
    """Register, once per FMU binary, the release of pythonfmu's interpreter state at the host
    interpreter's exit (module docstring). ``resources``: the FMU's resources folder (the slave's
    ``self.resources``). Returns the binaries newly guarded (none where it does not apply)."""
    if not sys.platform.startswith("linux") or resources is None or not host_owns_interpreter():
        return []
    new = [p for p in _mapped_binaries(Path(resources).parent) if p not in _GUARDED]
    for path in new:
        _GUARDED.add(path)
        atexit.register(_release, path)
    return new
