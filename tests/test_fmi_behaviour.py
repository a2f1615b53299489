"""The FMI behaviour table as tests (tests/fmi_behaviour.py; docs/fmi-behaviour.md is the table
these checks print): every cell "yes", "n/a" where the row does not apply, or a documented
limit of pythonfmu 0.7 (``LIMITS``)."""
import warnings

import pytest

pytest.importorskip("pythonfmu")

import fmi_behaviour as fb  # noqa: E402

KINDS = {k.name: k for k in fb.kinds()}



# one worker builds this module's fixture (pytest-xdist, --dist loadgroup in pyproject.toml)
pytestmark = pytest.mark.xdist_group("behaviour")

@pytest.fixture(scope="module")
def built(tmp_path_factory):
    d = tmp_path_factory.mktemp("behaviour")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        for k in KINDS.values():
            k.path = k.build(d)
    return KINDS


@pytest.mark.parametrize("row", list(fb.ROWS))
@pytest.mark.parametrize("name", list(KINDS))
def test_cell(built, name, row):
    status, note = fb.cell(built[name], row)
    if status == "limit":
        assert (name, row) in fb.LIMITS, f"an undocumented limit: {note}"
    else:
        assert status in ("yes", "n/a"), note
        assert (name, row) not in fb.LIMITS, "a documented limit that is no longer one: update LIMITS and the docs"
