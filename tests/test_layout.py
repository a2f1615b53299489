"""The package layout (docs/design.md): the README's names are exported (and
load on first use), the typed fit report, and no function grows past about 80 lines."""
import ast
import subprocess
import sys
from pathlib import Path


import infinite_beam
from infinite_beam import fit_paper, fit_stiffness, uic60

SRC = Path(infinite_beam.__file__).resolve().parent


def test_the_package_and_the_command_line_import_without_scipy_signal():
    # the command line answers bad input within a second: importing it must not load the heavy parts
    code = "import sys, infinite_beam.cli; print('scipy.signal' in sys.modules, 'scipy.stats' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.split() == ["False", "False"]


def test_readme_names_are_exported():
    for name in ("uic60", "Beam", "fit_stiffness", "fit_paper", "TimoshenkoBoundary", "EulerBernoulliBoundary",
                 "rectangular_pulse", "exact_response", "relative_l2_error", "dynamic_stiffness", "PoleResidue"):
        assert name in infinite_beam.__all__ and hasattr(infinite_beam, name)


def test_typed_fit_report():
    fit = fit_stiffness(uic60(b=0.0), spring=5e8, order=8)
    d = fit.diagnostics
    assert d.impulse_error == fit.report["impulse_error"] and d.spring == 5e8 and d.h is None
    assert fit_paper(uic60(), order=5).diagnostics is None


def test_no_function_longer_than_80_lines():
    long = []
    for f in SRC.rglob("*.py"):
        for node in ast.walk(ast.parse(f.read_text())):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                n = node.end_lineno - node.lineno + 1
                if n > 80:
                    long.append(f"{f.relative_to(SRC)}:{node.lineno} {node.name} ({n} lines)")
    assert not long, long


def test_every_subpackage_is_in_the_wheel():
    # pyproject lists the packages explicitly: a subpackage missing there is missing from an installed wheel
    import tomllib

    root = Path(__file__).resolve().parents[1]
    listed = set(tomllib.loads((root / "pyproject.toml").read_text())["tool"]["setuptools"]["packages"])
    src = root / "src"
    found = {".".join(p.parent.relative_to(src).parts) for p in (src / "infinite_beam").rglob("__init__.py")}
    assert found <= listed, sorted(found - listed)
