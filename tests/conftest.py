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


@pytest.fixture(autouse=True, scope="session")
def _private_fit_cache(tmp_path_factory):
    """FMUs store fits they compute in the user cache: keep the tests' own."""
    import os

    old = os.environ.get("INFINITE_BEAM_CACHE")
    os.environ["INFINITE_BEAM_CACHE"] = str(tmp_path_factory.mktemp("fit_cache"))
    yield
    if old is None:
        os.environ.pop("INFINITE_BEAM_CACHE", None)
    else:
        os.environ["INFINITE_BEAM_CACHE"] = old
