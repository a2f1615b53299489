"""The win64 binaries of the native FMUs (cross-compiled with MinGW-w64) as a Windows master uses them:
a win64 build of the project's C host (no Python) loads ``binaries/win64/<id>.dll`` under Wine, runs its
behaviour list and the same steps as the linux64 binary in the linux64 host.

Reference values: the linux64 binary of the same FMU in the linux64 C host; the target (issue: win64
under Wine == linux64 to <= 1e-14 of the peak) is met bit for bit (measured: identical rows for the
Timoshenko and Euler-Bernoulli point ports and ends). CI installs the toolchain
(.ci/run: gcc-mingw-w64-x86-64, wine); where it is missing the tests say so."""
import shutil
import subprocess

import numpy as np
import pytest

pytest.importorskip("fmpy")

from fmu_helpers import unpack  # noqa: E402
from infinite_beam.fmu.native import (WIN64_CC, build_native_fmu, compile_c_host, host_command,  # noqa: E402
                                      run_in_c_host)

pytestmark = [
    pytest.mark.skipif(shutil.which(WIN64_CC) is None, reason=f"no MinGW-w64 cross compiler {WIN64_CC} "
                       "(apt-get install gcc-mingw-w64-x86-64; .ci/run installs it)"),
    pytest.mark.skipif(shutil.which("wine") is None, reason="no Wine to run the win64 host (apt-get install wine)"),
]

#: kind -> (build_native_fmu arguments, internal step h [s], outputs the run compares)
CASES = {
    "point Timoshenko": (dict(causality="admittance", params={"b": 0.0, "k": 5e8, "order": 8, "pulse_impulse": 1.0}),
                         1e-7, 5),
    "point Euler-Bernoulli": (dict(causality="admittance", params={"model": 2, "k": 5e8, "order": 8,
                                                                   "pulse_impulse": 1.0}), 1e-7, 5),
    "end Timoshenko": (dict(causality="admittance", kind="end", params={"c": 1e4, "h": 1e-6, "order": 8,
                                                                        "pulse_impulse": 1.0}), 1e-6, 5),
    "end Euler-Bernoulli": (dict(causality="admittance", kind="end", params={"model": 2, "c": 1e4, "h": 1e-6,
                                                                             "order": 8, "pulse_impulse": 1.0,
                                                                             "pulse_moment_impulse": 0.1}), 1e-6, 5),
}


@pytest.fixture(scope="module")
def hosts(tmp_path_factory):
    d = tmp_path_factory.mktemp("hosts")
    return compile_c_host(d / "fmu_host"), compile_c_host(d / "fmu_host.exe", target="win64")


@pytest.fixture(scope="module")
def fmus(tmp_path_factory):
    d = tmp_path_factory.mktemp("win64")
    return {name: build_native_fmu(out=d / f"{i}.fmu", **kw) for i, (name, (kw, _, _)) in enumerate(CASES.items())}


def test_every_native_fmu_carries_both_binaries_importing_system_dlls_only(fmus, tmp_path):
    objdump = shutil.which("x86_64-w64-mingw32-objdump")
    for name, path in fmus.items():
        d, ident, _ = unpack(path, tmp_path)
        assert (d / "binaries" / "linux64" / f"{ident}.so").is_file(), name
        dll = d / "binaries" / "win64" / f"{ident}.dll"
        assert dll.is_file(), name
        if objdump:  # a master on Windows needs nothing but the system's DLLs
            info = subprocess.run([objdump, "-p", str(dll)], capture_output=True, text=True).stdout
            dlls = {line.split(":")[1].strip().lower() for line in info.splitlines() if "DLL Name" in line}
            assert dlls <= {"kernel32.dll", "msvcrt.dll"}, (name, dlls)
            exported = {ln.split()[-1] for ln in info.splitlines() if "] fmi2" in ln}
            nm = subprocess.run(["nm", "-D", "--defined-only", str(d / "binaries" / "linux64" / f"{ident}.so")],
                                capture_output=True, text=True).stdout
            linux = {ln.split()[-1] for ln in nm.splitlines() if ln.split()[-1].startswith("fmi2")}
            assert exported == linux and len(exported) == 34, (name, exported ^ linux)  # FMI 2.0 CS: 34


@pytest.mark.parametrize("name", list(CASES))
def test_win64_binary_under_wine_equals_linux64(name, fmus, hosts):
    _, h, n_out = CASES[name]
    linux, windows = hosts
    a = run_in_c_host(linux, fmus[name], dt=2 * h, n_steps=3000, start_time=0.3, n_outputs=n_out)
    b = run_in_c_host(windows, fmus[name], dt=2 * h, n_steps=3000, start_time=0.3, n_outputs=n_out)
    assert a.shape == b.shape == (3000, n_out + 1)
    peak = np.max(np.abs(a[:, 1:]), axis=0)
    driven = peak > 0  # the force pulse drives w, v, energy (and the rotation at the end)
    assert driven[0] and driven[1], peak
    assert np.max(np.abs(a - b)[:, 1:][:, driven] / peak[driven]) <= 1e-14


@pytest.mark.parametrize("name", list(CASES))
def test_win64_host_behaviour_list_under_wine(name, fmus, hosts, tmp_path):
    # the C host's behaviour list (rollback before the first step, start time, NaN input, bad steps, state
    # into another instance, corrupt blobs, fixed parameters, reset) against the win64 DLL
    _, h, _ = CASES[name]
    d, ident, guid = unpack(fmus[name], tmp_path)
    prefix, env = host_command(hosts[1])
    r = subprocess.run([*prefix, "check", str(d), ident, guid, repr(h)], capture_output=True, text=True,
                       env=env, timeout=300)
    assert r.returncode == 0 and "FAIL" not in r.stdout and r.stdout.count("ok ") >= 20, r.stdout + r.stderr
