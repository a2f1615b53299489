import numpy as np
import pytest

from infinite_beam import uic60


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
