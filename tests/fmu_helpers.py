"""Helpers of the FMU tests: an fmpy slave that keeps the FMU's log."""
from fmpy import read_model_description
from fmpy.fmi2 import FMU2Slave

from infinite_beam.fmu.validation import unzipped


_LOGS: dict = {}  # instance name -> its log of (status, message)
_CALLBACKS = []


def _dispatch(component, instance, status, category, message):
    log = _LOGS.get(instance.decode() if instance else "")
    if log is not None:
        log.append((status, message.decode()))


def _callbacks():
    """One set of callbacks for every Slave: fmpy's native proxy formats "%s"-style messages with their
    arguments (which ctypes cannot pass) and calls one Python logger, which keeps one proxy for all
    instances (the proxy holds a single logger: one per instance would route every message to the last)."""
    if not _CALLBACKS:
        from ctypes import byref

        from fmpy.fmi2 import defaultCallbacks, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE
        from fmpy.logging import addLoggerProxy

        logger = fmi2CallbackLoggerTYPE(_dispatch)
        cb = fmi2CallbackFunctions()
        cb.logger = logger
        cb.allocateMemory = defaultCallbacks.allocateMemory
        cb.freeMemory = defaultCallbacks.freeMemory
        _CALLBACKS.append((cb, logger))  # keep references (the C side holds only pointers)
        addLoggerProxy(byref(cb))
    return _CALLBACKS[0][0]


class Slave:
    """A small fmpy wrapper that collects the FMU's log messages."""

    def __init__(self, path, name="inst", params=None, init=True, start_time=0.0):
        self.md = read_model_description(str(path))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.log = []

        if self.md.fmiVersion == "3.0":
            self.s = FMI3AsFMI2(self.md, str(path), name, self.log)
        else:
            self._cb = _callbacks()
            _LOGS[name] = self.log  # the logger dispatches by instance name (unique among live Slaves)
            self.s = FMU2Slave(guid=self.md.guid, unzipDirectory=unzipped(path),
                               modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=name)
            self.s.instantiate(loggingOn=True, callbacks=self._cb)
        self.s.setupExperiment(startTime=start_time)
        self.s.enterInitializationMode()
        for k, v in (params or {}).items():
            (self.s.setInteger if isinstance(v, int) else self.s.setReal)([self.vr[k]], [v])
        if init:
            self.s.exitInitializationMode()

    def set(self, **kw):
        self.s.setReal([self.vr[k] for k in kw], list(kw.values()))

    def get(self, *names):
        return self.s.getReal([self.vr[n] for n in names])


class FMI3AsFMI2:
    """fmpy's FMU3Slave behind the FMI 2.0 call names the behaviour checks use (setReal -> setFloat64,
    setupExperiment + enterInitializationMode -> enterInitializationMode(startTime), the FMU state calls),
    with its log kept: the same checks then drive an FMI 3.0 FMU."""

    def __init__(self, md, path, name, log):
        from fmpy.fmi3 import FMU3Slave

        def keep(env, status, category, message):
            log.append((status, message.decode()))

        self.fmu = FMU3Slave(guid=md.guid, unzipDirectory=unzipped(path), modelIdentifier=md.coSimulation.modelIdentifier,
                             instanceName=name)
        self.fmu.instantiate(loggingOn=True, logMessage=keep)
        self._start = 0.0

    def setupExperiment(self, startTime=0.0, **_):
        self._start = startTime

    def enterInitializationMode(self):
        self.fmu.enterInitializationMode(startTime=self._start)

    def doStep(self, t, dt):
        return self.fmu.doStep(t, dt)

    def reset(self):
        self.fmu.reset()
        self._start = 0.0

    def getDirectionalDerivative(self, unknowns, knowns, seed):
        return self.fmu.getDirectionalDerivative(unknowns, knowns, seed)

    def __getattr__(self, name):
        names = {"setReal": "setFloat64", "getReal": "getFloat64", "setInteger": "setInt32",
                 "getInteger": "getInt32", "getFMUstate": "getFMUState", "setFMUstate": "setFMUState",
                 "freeFMUstate": "freeFMUState", "serializeFMUstate": "serializeFMUState",
                 "deSerializeFMUstate": "deserializeFMUState"}
        return getattr(self.fmu, names.get(name, name))


def fmutool_check(path) -> str:
    """The FMU Manipulation Toolbox's conformity and semantic checks of an FMU (``fmutool -check``;
    it exits 0 whatever it finds, so its report is read): "" if it found nothing, else its report."""
    import shutil
    import subprocess

    exe = shutil.which("fmutool")
    if exe is None:
        import pytest

        pytest.skip("fmutool (pip install fmu-manipulation-toolbox, in the test extra) is not installed")
    r = subprocess.run([exe, "-input", str(path), "-check"], capture_output=True, text=True, timeout=120)
    out = r.stdout + r.stderr
    ok = (("seems to be compliant with FMI-2.0" in out or "seems to be compliant with FMI-3.0" in out)
          and "No semantic error" in out
          and not any(tag in out for tag in ("CRITICAL", "ERROR ", "WARNING")))
    return "" if ok and r.returncode == 0 else out


def no_python_env() -> dict:
    """The environment of a host process without Python: no Python variables, no preloaded libpython."""
    import os

    return {k: v for k, v in os.environ.items() if not k.startswith("PYTHON") and k != "LD_PRELOAD"}


def unpack(path, directory):
    """Extract an FMU into directory/<its stem>; returns (folder, model identifier, GUID)."""
    import zipfile
    from pathlib import Path

    d = Path(directory) / Path(path).stem
    with zipfile.ZipFile(path) as z:
        z.extractall(d)
    md = read_model_description(str(d))
    return d, md.coSimulation.modelIdentifier, md.guid


def example(name: str):
    """The example script ``examples/<name>.py`` as a module (run as a user runs it: its own file,
    nothing added to sys.path)."""
    import importlib.util
    import sys
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "examples" / f"{name}.py"
    if name in sys.modules:
        return sys.modules[name]
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module  # (dataclasses in the script look their module up)
    spec.loader.exec_module(module)
    return module


def drive_with_library(path, model, amp, *, n=3000, t0=0.3):
    """The FMU at ``path`` (through fmpy) and the library component ``model`` (``fmu.component``, its
    parameters set; initialised here) under the same inputs (sines of amplitude ``amp(name)``) and
    communication steps of 1, 2 and 3 internal steps from the start time t0 [s]. Returns (outputs
    names, FMU outputs, library outputs), one row per communication step."""
    import numpy as np

    from infinite_beam.fmu.validation import open_slave

    s, vr = open_slave(path, name="x", start_time=t0)
    model.initialize(t0)
    ins, outs = list(model.input_table()), list(model.output_table())
    t, A, B = t0, [], []
    for i in range(n):
        m = (1, 1, 2, 3, 1)[i % 5]
        u = {name: float(np.sin(0.01 * i + j) * amp(name)) for j, name in enumerate(ins)}
        s.setReal([vr[k] for k in ins], list(u.values()))
        model.inputs.update(u)
        s.doStep(t, m * model.h)
        model.do_step(t, m * model.h)
        t += m * model.h
        A.append(s.getReal([vr[k] for k in outs]))
        B.append([model.outputs[k] for k in outs])
    s.terminate()
    s.freeInstance()
    return outs, np.array(A), np.array(B)


FMUSIM_DIR = __import__("pathlib").Path(__file__).resolve().parent / "third_party" / "fmusim"


def build_fmusim(directory):
    """Compile the vendored C fmusim (third_party/fmusim/README.md) into directory/fmusim; skips the
    calling test with the reason when the compiler, libxml2 or minizip is missing."""
    import shutil
    import subprocess
    from pathlib import Path

    import pytest

    cc = shutil.which("cc") or shutil.which("gcc")
    xml, minizip = Path("/usr/include/libxml2"), Path("/usr/include/minizip")
    if cc is None or not (xml / "libxml" / "parser.h").is_file() or not (minizip / "unzip.h").is_file():
        pytest.skip("fmusim needs a C compiler, libxml2 and minizip headers (apt-get install libxml2-dev "
                    "libminizip-dev zlib1g-dev; .ci/run installs them)")
    d = FMUSIM_DIR
    sources = sorted((d / "fmusim").glob("*.c")) + sorted((d / "src").glob("*.c"))
    exe = Path(directory) / "fmusim"
    cmd = [cc, "-O2", "-w", "-DFMUSIM_VERSION=", "-I", str(d / "fmusim"), "-I", str(d / "include"), "-I", str(xml),
           "-I", str(minizip), *map(str, sources), "-o", str(exe), "-lxml2", "-lminizip", "-lz", "-lm", "-ldl"]
    r = subprocess.run(cmd, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr[-2000:]
    return exe
