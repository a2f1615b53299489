"""Benchmark: doStep throughput of InfiniteBeam.fmu through fmpy, next to a
trivial pythonfmu FMU, in one run; and instantiation + initialisation time.

    python tests/benchmarks/fmu_throughput.py [N]

Each step is setReal(F) + doStep + getReal(w, v) with fmpy's FMU2Slave, the
communication step = the internal step h = 1e-7 s, a pulse on F. Cases:
Timoshenko (M = 8), Euler-Bernoulli (b = 0, fast history), the defaults
(order auto: M = 15 force, M = 32 moment, fits shipped in the FMU) and a bed
stiffness whose fits are not shipped (first initialisation fits them; the
user cache is a temporary folder here). Goals: <= 1.3x (Timoshenko) and
<= 1.5x (Euler-Bernoulli fast) of the trivial FMU's time per step;
instantiation + initialisation (fit included) < 1 s.

The machine is shared: all instances are created first, then timed in
interleaved blocks (REPEATS rounds, each FMU in turn), and the fastest block of
each is compared, so that load changes hit all cases alike.
"""
from __future__ import annotations

import os
import sys
import tempfile
import textwrap
import time
from pathlib import Path

from fmpy import read_model_description
from fmpy.fmi2 import FMU2Slave

from infinite_beam.fmu.build import build_fmu
from infinite_beam.fmu.validation import unzipped

TRIVIAL = '''
from pythonfmu import Fmi2Causality, Fmi2Initial, Fmi2Slave, Fmi2Variability, Real


class IbBenchTrivial(Fmi2Slave):
    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.F = 0.0
        self.w = 0.0
        self.v = 0.0
        self.register_variable(Real("F", causality=Fmi2Causality.input, variability=Fmi2Variability.continuous))
        for n in ("w", "v"):
            self.register_variable(Real(n, causality=Fmi2Causality.output,
                                        variability=Fmi2Variability.continuous, initial=Fmi2Initial.exact))

    def do_step(self, t, dt):
        self.w = self.w + self.F * dt
        self.v = self.F
        return True
'''


def instantiate(path, name, params):
    md = read_model_description(str(path))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    t0 = time.perf_counter()
    s = FMU2Slave(guid=md.guid, unzipDirectory=unzipped(path),
                  modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
    s.instantiate()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    for k, v in params.items():
        (s.setInteger if isinstance(v, int) else s.setReal)([vr[k]], [v])
    s.exitInitializationMode()
    return s, vr, time.perf_counter() - t0


def steps_per_second(s, vr, n, start=0):
    F, out = [vr["F"]], [vr["w"], vr["v"]]
    dt = 1e-7
    t0 = time.perf_counter()
    for i in range(start, start + n):
        s.setReal(F, [1e6 if i < 10 else 0.0])
        s.doStep(i * dt, dt)
        s.getReal(out)
    return n / (time.perf_counter() - t0)


REPEATS = 7


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    n = int(argv[0]) if argv else 5000
    with tempfile.TemporaryDirectory() as d:
        d = Path(d)
        os.environ["INFINITE_BEAM_CACHE"] = str(d / "cache")  # a cold user cache
        (d / "ib_bench_trivial.py").write_text(textwrap.dedent(TRIVIAL))
        from pythonfmu import FmuBuilder

        trivial = FmuBuilder.build_FMU(d / "ib_bench_trivial.py", dest=d)
        beam = build_fmu("admittance", d)
        cases = [("trivial pythonfmu FMU", trivial, {}),
                 ("InfiniteBeam, Timoshenko M = 8", beam, {"b": 0.0, "k": 5e8, "order": 8}),
                 ("InfiniteBeam, Euler-Bernoulli fast", beam, {"model": 2, "b": 0.0, "k": 5e8, "history": 1}),
                 ("InfiniteBeam, defaults (b = 4.375e6, order auto)", beam, {}),
                 ("InfiniteBeam, b = 2e7, order auto (fits not shipped)", beam, {"b": 2e7})]
        inst = []
        for k, (name, path, params) in enumerate(cases):
            s, vr, t_init = instantiate(path, f"case{k}", params)
            steps_per_second(s, vr, 500)  # warm-up
            inst.append([name, s, vr, t_init, 500, 0.0])
        for _ in range(REPEATS):
            for row in inst:
                rate = steps_per_second(row[1], row[2], n, start=row[4])
                row[4] += n
                row[5] = max(row[5], rate)
        rows = [(name, rate, t_init) for name, _, _, t_init, _, rate in inst]
        for row in inst:
            row[1].terminate()
            row[1].freeInstance()
    base = rows[0][1]
    print(f"{'FMU':<55} {'steps/s':>9} {'us/step':>8} {'ratio':>6} {'instantiate+init [s]':>21}")
    for name, rate, t_init in rows:
        print(f"{name:<55} {rate:>9.0f} {1e6 / rate:>8.1f} {base / rate:>5.2f}x {t_init:>21.3f}")
    print("goals: Timoshenko <= 1.3x, Euler-Bernoulli fast <= 1.5x of the trivial FMU; init < 1 s")


if __name__ == "__main__":
    main()
