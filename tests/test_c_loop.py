"""The C step loop's build and call (vehicle_track/c_loop.py, native/steps.c): built once per source,
compiler and flags, found again by later processes, rebuilt when the source changes; arrays it would
have to copy refused by name; cases stepped side by side in threads equal to the same cases one after
the other (the loop keeps no state between calls and releases the GIL). What it computes is compared
with the NumPy path in test_vehicle_track_compiled.py."""
import shutil
import subprocess
import threading

import numpy as np
import pytest

from infinite_beam import uic60
from infinite_beam.track.section import TrackSection
from infinite_beam.track.supports import DiscreteSupports
from infinite_beam.vehicle_track import c_loop, compiled
from infinite_beam.vehicle_track.solver import simulate
from infinite_beam.vehicle_track.vehicles import Bogie

pytestmark = pytest.mark.skipif(c_loop._compiler() is None, reason="no C compiler")

H = 5e-5


@pytest.fixture
def fresh_cache(tmp_path, monkeypatch):
    """An empty library cache, and the process's loaded loop forgotten."""
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    monkeypatch.setattr(c_loop, "_state", {})
    return tmp_path / "infinite-beam" / "loop"


def test_the_loop_is_built_once_for_its_source(fresh_cache, monkeypatch, tmp_path):
    builds = []
    build = c_loop._build
    monkeypatch.setattr(c_loop, "_build", lambda *a, **k: (builds.append(a[1]), build(*a, **k)))
    notes = []
    assert c_loop.unavailable(notes.append) is None
    first = sorted(fresh_cache.iterdir())
    assert len(builds) == 1 and first == builds and notes == ["building the C step loop (once per machine: about "
                                                              "a second)"]
    monkeypatch.setattr(c_loop, "_state", {})  # (as a later process: it finds the library)
    assert c_loop.unavailable() is None and len(builds) == 1
    other = fresh_cache / (first[0].stem + ".k3x9_q.so")  # (another process's build in progress: left alone)
    other.write_bytes(b"")
    changed = tmp_path / "steps.c"  # another source: another library, the earlier one removed
    shutil.copy(c_loop.source(), changed)
    changed.write_text(changed.read_text() + "\n/* changed */\n")
    monkeypatch.setattr(c_loop, "source", lambda: changed)
    monkeypatch.setattr(c_loop, "_state", {})
    assert c_loop.unavailable() is None and len(builds) == 2
    assert sorted(fresh_cache.iterdir()) == sorted([builds[1], other]) and builds[1] != first[0]


def test_cc_may_carry_flags_and_a_first_run_with_progress_says_it_builds(fresh_cache, monkeypatch, capsys):
    monkeypatch.setenv("CC", "cc -DIB_UNUSED=1")  # (split as a shell would; part of the library's name)
    sec = TrackSection(uic60(b=4e7, c=1e5), length=4.0, element_size=0.05, h=H, ends="clamped")
    res = simulate(sec, Bogie(), speed=20.0, x0=1.5, t_end=2e-3, ramp=1e-3, engine="c", progress=True)
    assert res.engine == "c" and len(list(fresh_cache.glob("steps-*.so"))) == 1
    assert "building the C step loop (once per machine: about a second)" in capsys.readouterr().err


def test_without_cc_the_first_compiler_on_the_path_builds(monkeypatch):
    monkeypatch.delenv("CC", raising=False)
    monkeypatch.setattr(c_loop.shutil, "which", lambda name: f"/opt/bin/{name}" if name in ("gcc", "clang") else None)
    assert c_loop._compiler() == ["/opt/bin/gcc"]  # (cc, gcc, clang: the first found)
    monkeypatch.setattr(c_loop.shutil, "which", lambda name: None)
    assert c_loop._compiler() is None


def test_a_compiler_that_fails_leaves_its_message_and_no_library(fresh_cache, monkeypatch):
    monkeypatch.setenv("CC", "false")  # (/bin/false: exits 1)
    why = c_loop.unavailable()
    assert why.startswith("the C step loop cannot be built here: ") and "false failed to build steps.c" in why
    assert not any(fresh_cache.glob("steps-*"))  # (not even the half-written file)
    with pytest.raises(RuntimeError, match="cannot be built here"):
        c_loop.steps()


def test_arrays_the_loop_would_have_to_copy_are_refused_by_name():
    n = 12
    L = np.zeros((n, 5))
    with pytest.raises(ValueError, match=r"band_solve takes C-ordered float64 arrays"):
        c_loop.band_solve(np.asfortranarray(np.zeros((n, 5))), L, np.ones(n), np.ones(n), np.zeros(n))
    args = {name: np.zeros(1, dtype=np.int64 if kind == "I" else float) for name, kind in c_loop.FIELDS if kind in "ID"}
    args.update(first=np.zeros((1, 1), dtype=np.int64), N=np.zeros((1, 1, 1)), qv=np.zeros((3, 1)),
                E_s=np.zeros((0, 0)), E_dc=np.zeros((0, 0), dtype=np.int64), snaps=np.zeros((0, 1)),
                F_out=np.zeros((1, 1)))
    args["u"] = np.zeros(4)[::2]  # (a view with a stride: the loop's writes would not reach it)
    scalars = dict(k0=1, k1=1, every=1, h=H, c_band=False, behind=8, ahead=40)
    with pytest.raises(ValueError, match=r"the C step loop's u must be a C-ordered float64 array; received float64, "
                                         r"C-ordered False"):
        c_loop.steps(*(scalars[a] if a in scalars else args[a] for a in c_loop.ARGS))


def test_cases_stepped_side_by_side_in_threads_equal_them_one_by_one():
    assert compiled.backend("c")[0] == "c"
    beam = uic60(b=4e7, c=1e5)
    kw = dict(x0=2.0, t_end=0.03, ramp=0.01, engine="c")
    speeds = (20.0, 35.0, 50.0)
    make = lambda: TrackSection(beam, length=8.0, element_size=0.05, h=H, ends="clamped")  # noqa: E731
    alone = [simulate(make(), Bogie(), speed=v, **kw).F for v in speeds]
    together = [None] * len(speeds)

    def run(i):
        together[i] = simulate(make(), Bogie(), speed=speeds[i], **kw).F

    threads = [threading.Thread(target=run, args=(i,)) for i in range(len(speeds))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for a, b in zip(alone, together):
        assert np.array_equal(a, b)


#: a Windows process without Python: loads the loop's DLL, checks both exports, and runs one banded solve of
#: the arrays in L.bin, R.bin, dinv.bin, b.bin (n = the file size of dinv.bin / 8) into y.bin
_WIN64_HOST = r"""
#include <windows.h>
#include <stdio.h>
#include <stdint.h>
#include <stdlib.h>
typedef void (*bs_t)(const double *, const double *, const double *, const double *, double *, int64_t, int64_t);
static double *slurp(const char *name, long *bytes) {
    FILE *f = fopen(name, "rb"); fseek(f, 0, SEEK_END); *bytes = ftell(f); fseek(f, 0, SEEK_SET);
    double *x = malloc(*bytes); fread(x, 1, *bytes, f); fclose(f); return x;
}
int main(int argc, char **argv) {
    HMODULE h = LoadLibraryA(argv[1]);
    if (!h) { printf("load failed\n"); return 1; }
    bs_t bs = (bs_t)GetProcAddress(h, "ib_band_solve");
    if (!bs || !GetProcAddress(h, "ib_steps")) { printf("symbols missing\n"); return 1; }
    long nbytes, ignored;
    double *dinv = slurp("dinv.bin", &nbytes), *L = slurp("L.bin", &ignored), *R = slurp("R.bin", &ignored),
           *b = slurp("b.bin", &ignored);
    int64_t n = nbytes / 8;
    double *y = calloc(n, 8);
    bs(L, R, dinv, b, y, n, 1);
    FILE *f = fopen("y.bin", "wb"); fwrite(y, 8, n, f); fclose(f);
    printf("solved %lld\n", (long long)n);
    return 0;
}
"""


@pytest.mark.skipif(shutil.which("x86_64-w64-mingw32-gcc") is None or shutil.which("wine") is None,
                    reason="no MinGW-w64 cross compiler or no Wine (.ci/run installs both)")
def test_the_loop_built_for_windows_loads_and_solves_as_on_linux(tmp_path):
    # steps.c as a win64 DLL (MinGW-w64, the flags of a Windows build): a Windows process finds both exports,
    # and its banded solve of the example's section factor equals this platform's library bit for bit
    cc = "x86_64-w64-mingw32-gcc"
    dll = tmp_path / "steps.dll"
    subprocess.run([cc, *c_loop.FLAGS, *c_loop.defines(), "-Wall", "-Wextra", "-Werror", "-o", str(dll), str(c_loop.source()), "-lm"],
                   check=True)
    (tmp_path / "host.c").write_text(_WIN64_HOST)
    subprocess.run([cc, "-O2", "-o", str(tmp_path / "host.exe"), str(tmp_path / "host.c")], check=True)
    sec = TrackSection(uic60(b=0.0), length=6.0, element_size=0.05, h=H, supports=DiscreteSupports())
    d = sec.linear_description()
    L, R, dinv = compiled.sweep_rows(d["U"], d["bandwidth"])
    b = np.random.default_rng(3).normal(size=dinv.size)
    for name, x in (("L", L), ("R", R), ("dinv", dinv), ("b", b)):
        np.ascontiguousarray(x).tofile(tmp_path / f"{name}.bin")
    out = subprocess.run(["wine", str(tmp_path / "host.exe"), "steps.dll"], cwd=tmp_path, capture_output=True,
                         text=True, timeout=300)
    assert f"solved {dinv.size}" in out.stdout, out.stdout + out.stderr[-500:]
    y_linux = np.zeros_like(b)
    c_loop.band_solve(L, R, dinv, b, y_linux)
    assert np.array_equal(np.fromfile(tmp_path / "y.bin"), y_linux)
