"""The README's measured blocks are those tests/benchmarks/readme_numbers.py regenerates: every
block it has is in the script, every block of the script in the README, each filled."""
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "benchmarks"))

import readme_numbers  # noqa: E402


def test_every_readme_block_is_generated():
    text = (ROOT / "README.md").read_text()
    opened = re.findall(r"<!-- readme_numbers: (\w+) -->", text)
    closed = re.findall(r"<!-- /readme_numbers: (\w+) -->", text)
    assert opened == closed and len(set(opened)) == len(opened)
    assert set(opened) == set(readme_numbers.BLOCKS)
    for name in opened:
        body = readme_numbers._pattern(name).search(text).group(2)
        assert body.strip(), f"block {name} is empty: run python tests/benchmarks/readme_numbers.py {name}"


def test_the_quick_start_runs_and_is_within_its_bound():
    # the README's quick start as a user runs it: its printed error is the Fig. 5 row of the results
    # table (3.1e-4 measured), within the fit's bound 5e-4 and far from the paper's fit (0.11)
    import contextlib
    import io

    text = (ROOT / "README.md").read_text()
    code = text.split("## Quick start", 1)[1].split("```python\n", 1)[1].split("```", 1)[0]
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(code, "README quick start", "exec"), {})
    assert 0.0 < float(out.getvalue().split()[-1]) <= 5e-4


def test_port_response_is_the_held_load_stepped_from_rest():
    import numpy as np

    from infinite_beam import TimoshenkoBoundary, fit_stiffness, port_response, rectangular_pulse, uic60

    fit = fit_stiffness(uic60(b=0.0), spring=5e8)
    load = rectangular_pulse(1.0, 1e-6)
    r = port_response(TimoshenkoBoundary(fit, h=1e-7), load, t_end=1e-4)
    by_hand = np.concatenate([[0.0], TimoshenkoBoundary(fit, h=1e-7).run(load((np.arange(1000) + 0.5) * 1e-7))])
    assert r.t.size == 1001 and abs(r.t[-1] - 1e-4) <= 1e-18 and np.array_equal(r.w, by_hand)
