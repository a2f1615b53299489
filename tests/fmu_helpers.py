"""Helpers of the FMU tests: an fmpy slave that keeps the FMU's log."""
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave


class Slave:
    """A small fmpy wrapper that collects the FMU's log messages."""

    def __init__(self, path, name="inst", params=None, init=True, start_time=0.0):
        self.md = read_model_description(str(path))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.log = []

        from fmpy.fmi2 import fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, defaultCallbacks

        def logger(component, instance, status, category, message):
            self.log.append((status, message.decode()))

        self._logger = fmi2CallbackLoggerTYPE(logger)  # keep a reference
        cb = fmi2CallbackFunctions()
        cb.logger = self._logger
        cb.allocateMemory = defaultCallbacks.allocateMemory
        cb.freeMemory = defaultCallbacks.freeMemory
        from ctypes import byref

        from fmpy.logging import addLoggerProxy

        addLoggerProxy(byref(cb))  # fmpy's native proxy formats "%s"-style messages with their arguments
        self._cb = cb
        self.s = FMU2Slave(guid=self.md.guid, unzipDirectory=extract(str(path)),
                           modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=name)
        self.s.instantiate(loggingOn=True, callbacks=cb)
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
    ok = ("seems to be compliant with FMI-2.0" in out and "No semantic error" in out
          and not any(tag in out for tag in ("CRITICAL", "ERROR ", "WARNING")))
    return "" if ok and r.returncode == 0 else out
