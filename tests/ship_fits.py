"""Regenerate the end fits that ship with the package (``rational.cache.shipped_cache_dir``): the
default vehicle-track cases of ``vehicle_track.case.SHIPPED_END_FITS``, so that a run of them never
fits. Run after any change of the fitting code (``tests/test_fit_cache.py`` says when):

    python tests/ship_fits.py            # the package's fits
    python tests/ship_fits.py --tests    # and the fits the test suite asks for (tests/fits; runs the suite)

The test suite's fits (``conftest.TEST_FITS``) only save the suite the time of fitting: without
them (or stale) every test fits afresh.
"""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
import time
from pathlib import Path


def main() -> None:
    from infinite_beam.rational.cache import export_fit, shipped_cache_dir
    from infinite_beam.vehicle_track.case import shipped_end_fits

    d = shipped_cache_dir()
    shutil.rmtree(d, ignore_errors=True)
    for beam, options in shipped_end_fits():
        t0 = time.perf_counter()
        path = export_fit(beam, d, **options)
        what = (f"periodic end, {options['supports']}" if options["kind"] == "periodic-end" else
                f"{options['model']:>15}, b = {beam.b:.4g} N/m^2, c = {beam.c:.4g} N s/m^2")
        print(f"{what}, h = {options['h']:g} s: {path.name} ({path.stat().st_size / 1e3:.0f} kB, "
              f"{time.perf_counter() - t0:.1f} s)")
    if "--tests" in sys.argv[1:]:
        record_test_fits()


def record_test_fits() -> None:
    """Run the suite recording the fits it asks the fit cache for into tests/fits."""
    env = dict(os.environ, INFINITE_BEAM_RECORD_TEST_FITS="1")
    root = Path(__file__).resolve().parents[1]
    r = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider"], cwd=root, env=env)
    n = len(list((root / "tests" / "fits").glob("*.json")))
    print(f"tests/fits: {n} fits recorded (the suite {'passed' if r.returncode == 0 else 'FAILED'})")
    if r.returncode:
        sys.exit(r.returncode)


if __name__ == "__main__":
    main()
