"""Lazy public names of a package (PEP 562): ``import infinite_beam`` and the
command line start without loading the numerics they do not use."""
from __future__ import annotations

import importlib

__all__ = ["lazy_exports"]


def lazy_exports(package: str, exports: dict) -> tuple:
    """(__getattr__, __dir__, __all__) for a package whose ``exports`` map each
    submodule to the names it defines, imported on first use."""
    where = {name: module for module, names in exports.items() for name in names}
    namespace = importlib.import_module(package).__dict__

    def __getattr__(name):
        if name not in where:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(f"{package}.{where[name]}"), name)
        namespace[name] = value
        return value

    def __dir__():
        return sorted(set(namespace) | set(where))

    return __getattr__, __dir__, list(where)
