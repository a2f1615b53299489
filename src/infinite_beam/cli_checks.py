"""What a command checks before it works: output paths, time grids, sizes,
workers, schedulers and optional extras (docs/cli.md, "Input checks").

Every check raises ``InputError`` (or the ``ParameterError`` of ``checks``) with
one line naming the flag, its unit, the allowed range and the value received,
so that the command line reports it with status 2 before any work is done.
The sizes are checked against an estimate of the memory a command needs
(``estimate_bytes``) and a limit, ``--max-memory`` [GiB] (default
``DEFAULT_MAX_MEMORY_GIB``).
"""
from __future__ import annotations

import importlib.util
import math
import os
import socket
import tempfile
from pathlib import Path
from urllib.parse import urlparse

from .checks import check_real
from .exceptions import InputError

__all__ = ["DEFAULT_MAX_MEMORY_GIB", "BYTES", "check_output_file", "check_output_folder", "check_time_grid",
           "check_memory", "check_workers", "check_scheduler", "require_extra", "fresh_folder", "check_flag"]

#: memory a command may plan to use unless ``--max-memory`` says otherwise [GiB]
DEFAULT_MAX_MEMORY_GIB = 4.0

#: the estimate of what a command holds in memory, per unit of its size [bytes]; measured with
#: tracemalloc on the 60E1 rail (peak / size, rounded up, x1.5 for headroom): exact stiffness 274
#: per frequency, stepped port 115 per step (end 830 with its fit), yardstick 620 per output step
#: at dt = 1e-7 (3 700 at dt = 1e-5: its internal grid is finer than dt), track section ~9 kB per
#: DOF for a 20 m section (dominated by the end fit, 35 MB in all)
BYTES = {"frequency": 420, "step": 1300, "exact_step": 1000, "exact_dt_ref": 2e-6, "dof": 3000,
         "fixed": 64 * 2**20}


def check_flag(flag: str, value, unit: str, **bounds) -> float:
    """``checks.check_real`` naming the command-line flag (``--t-end``)."""
    return check_real(flag, value, unit, error=InputError, **bounds)


def _probe_writable(folder: Path, what: str) -> None:
    try:
        with tempfile.TemporaryFile(dir=folder):
            pass
    except OSError as exc:
        raise InputError(f"{what}: cannot write in the folder {folder} ({exc.strerror or exc})") from None


def check_output_file(path, *, force: bool = False, flag: str = "--out") -> Path | None:
    """A file the command will write: its folder exists and is writable, it is not a
    folder, and it does not exist unless ``force``. ``None`` (stdout) passes."""
    if path is None:
        return None
    p = Path(path)
    if p.is_dir():
        raise InputError(f"{flag} {p} is a folder; give a file name")
    if p.exists() and not force:
        raise InputError(f"{flag} {p} exists; pass --force to overwrite it")
    parent = p.parent if str(p.parent) else Path(".")
    if not parent.is_dir():
        raise InputError(f"{flag} {p}: the folder {parent} does not exist")
    _probe_writable(parent, f"{flag} {p}")
    return p


def check_output_folder(path, *, force: bool = False, flag: str = "--out") -> Path:
    """A folder the command will write into: created now (with its parents) if
    missing, writable, and empty unless ``force`` (files of the same name are then
    overwritten)."""
    p = Path(path)
    if p.exists() and not p.is_dir():
        raise InputError(f"{flag} {p} is a file, not a folder")
    if p.is_dir() and any(p.iterdir()) and not force:
        raise InputError(f"{flag} {p} already holds files; pass --force to write into it")
    try:
        p.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(f"{flag} {p}: cannot create the folder ({exc.strerror or exc})") from None
    _probe_writable(p, f"{flag} {p}")
    return p


def fresh_folder(base) -> Path:
    """``base`` if it is missing or empty, else the first missing ``base-2``, ``base-3``, ..."""
    p = Path(base)
    k = 2
    while p.exists() and (not p.is_dir() or any(p.iterdir())):
        p = Path(f"{base}-{k}")
        k += 1
    return p


def check_time_grid(dt, t_end, *, dt_flag: str = "--dt", t_end_flag: str = "--t-end") -> int:
    """The number of steps of a run over (0, t_end] with step dt; both finite and
    > 0, t_end >= dt."""
    dt = check_flag(f"time step {dt_flag}", dt, "s", low=0.0, low_open=True)
    t_end = check_flag(f"end time {t_end_flag}", t_end, "s", low=0.0, low_open=True)
    if t_end < dt * (1.0 - 1e-9):
        raise InputError(f"end time {t_end_flag} [s] must be >= the time step {dt_flag} = {dt:g} s (at least one "
                         f"step); received {t_end!r}")
    return max(int(round(t_end / dt)), 1)


def _human(n_bytes: float) -> str:
    for unit in ("B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"):
        if n_bytes < 1024 or unit == "EiB":
            return f"{n_bytes:.3g} {unit}"
        n_bytes /= 1024
    return f"{n_bytes:.3g} EiB"  # pragma: no cover


def check_memory(n_bytes: float, limit_gib, *, what: str, hint: str) -> None:
    """Refuse a run whose estimated memory ``n_bytes`` exceeds ``limit_gib`` GiB."""
    limit = check_flag("--max-memory", limit_gib, "GiB", low=0.0, low_open=True)
    if not math.isfinite(n_bytes) or n_bytes > limit * 2**30:
        raise InputError(f"{what} needs about {_human(n_bytes)}, more than --max-memory = {limit:g} GiB; "
                         f"{hint}, or raise --max-memory")


def check_workers(workers) -> int | None:
    """Workers of a local cluster (threads or processes): an integer >= 1 (None: the default)."""
    if workers is None:
        return None
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise InputError(f"--workers [-] must be an integer >= 1; received {workers!r}")
    n_cpu = os.cpu_count() or 1
    if workers > 64 * n_cpu:
        raise InputError(f"--workers [-] must be at most 64 per CPU ({64 * n_cpu} here); received {workers!r}")
    return workers


def check_scheduler(address, *, timeout: float = 2.0) -> str | None:
    """A dask scheduler address (tcp://host:port) that answers within ``timeout`` seconds."""
    if address is None:
        return None
    url = urlparse(address if "://" in address else f"tcp://{address}")
    try:
        port = url.port
    except ValueError:
        port = None
    if url.scheme not in ("tcp", "tls") or not url.hostname or port is None:
        raise InputError(f"--scheduler must be tcp://HOST:PORT (e.g. tcp://10.0.0.5:8786); received {address!r}")
    try:
        with socket.create_connection((url.hostname, port), timeout=timeout):
            pass
    except OSError as exc:
        raise InputError(f"--scheduler {address}: no scheduler answers there within {timeout:g} s "
                         f"({exc.strerror or type(exc).__name__})") from None
    return address


def require_extra(modules, extra: str, feature: str) -> None:
    """Refuse a feature whose optional packages are missing, naming the extra that installs them."""
    missing = [m for m in ((modules,) if isinstance(modules, str) else modules) if importlib.util.find_spec(m) is None]
    if missing:
        raise InputError(f"{feature} needs {', '.join(missing)}: pip install 'infinite-beam[{extra}]'")
