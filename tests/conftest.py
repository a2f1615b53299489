import sys
from pathlib import Path

import numpy as np
import pytest

from infinite_beam import uic60

# tests/fmu_helpers.py and tests/fmi_behaviour.py
sys.path.insert(0, str(Path(__file__).resolve().parent))


@pytest.fixture
def beam_b():
    """The paper's 60E1 rail with its Winkler bed, Eq. (77)."""
    return uic60()


@pytest.fixture
def beam0():
    """The same rail with b = 0 (the time-domain example, Fig. 2)."""
    return uic60(b=0.0)


@pytest.fixture
def rng():
    return np.random.default_rng(20070415)


#: the fits the suite asks the fit cache for, recorded by ``python tests/ship_fits.py --tests`` (each
#: one the fitting code's own result for its key: the key holds the code's hash, so after any change
#: of the fitting code they are not found, and the tests fit afresh, only slower)
TEST_FITS = Path(__file__).resolve().parent / "fits"
RECORD = "INFINITE_BEAM_RECORD_TEST_FITS"


def pytest_configure(config):
    import os
    import shutil

    if os.environ.get(RECORD) and not hasattr(config, "workerinput"):  # the controller: start afresh
        shutil.rmtree(TEST_FITS, ignore_errors=True)
        TEST_FITS.mkdir()


@pytest.fixture(autouse=True, scope="session")
def _private_fit_cache(tmp_path_factory):
    """FMUs store fits they compute in the user cache: keep the tests' own, seeded with the fits the
    suite recorded (``TEST_FITS``)."""
    import os
    import shutil

    old = os.environ.get("INFINITE_BEAM_CACHE")
    cache = tmp_path_factory.mktemp("fit_cache")
    for f in TEST_FITS.glob("*.json"):
        shutil.copy(f, cache / f.name)
    os.environ["INFINITE_BEAM_CACHE"] = str(cache)
    yield
    if os.environ.get(RECORD):
        for f in cache.glob("*.json"):
            if not (TEST_FITS / f.name).exists():
                shutil.copy(f, TEST_FITS / f.name)
    if old is None:
        os.environ.pop("INFINITE_BEAM_CACHE", None)
    else:
        os.environ["INFINITE_BEAM_CACHE"] = old
