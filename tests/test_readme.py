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
