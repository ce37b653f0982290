"""The physical world: world files, pymunk bodies, stepping and events.

This layer imports nothing above it (no cv2, no neat). Everything else reads it through
:class:`WorldView` snapshots and :class:`Event` records.

Names are imported lazily, so that ``neatsoccer.world.state``, ``.geometry`` and ``.spec`` (plain
data, no pymunk) can be used by layers that must not pull in physics, such as fitness.
"""

from __future__ import annotations

import importlib
from typing import Any

_EXPORTS = {
    "Action": "state", "BallState": "state", "Event": "state", "RobotState": "state",
    "STOP": "state", "WorldView": "state",
    "FieldGeometry": "geometry", "GoalGeometry": "geometry", "WallSegment": "geometry",
    "field_geometry": "geometry",
    "RobotSpec": "spec", "WorldSpec": "spec",
    "Scenario": "scenario", "draw_scenario": "scenario",
    "find_world": "loading", "list_worlds": "loading", "load_world": "loading",
    "load_world_file": "loading",
    "World": "world", "check_world": "check",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str) -> Any:
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'neatsoccer.world' has no attribute {name!r}")
    return getattr(importlib.import_module(f"neatsoccer.world.{module}"), name)


def __dir__() -> list[str]:
    return __all__
