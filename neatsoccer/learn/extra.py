"""The optional libraries of the environment faces, imported with one clear error if absent."""

from __future__ import annotations

import importlib
from types import ModuleType

from neatsoccer.errors import NeatsoccerError

EXTRA = "env"
"""The install extra that brings the libraries: ``pip install 'neatsoccer[env]'``."""


def require(module: str, face: str) -> ModuleType:
    """Import ``module`` (``pettingzoo``, ``gymnasium``) for ``face`` (what needs it), or raise
    a NeatsoccerError that says which extra installs it."""
    try:
        return importlib.import_module(module)
    except ImportError as exc:
        raise NeatsoccerError(
            f"{face} needs {module.partition('.')[0]}, which is not installed ({exc}); "
            f"install the extra: pip install 'neatsoccer[{EXTRA}]'") from None
