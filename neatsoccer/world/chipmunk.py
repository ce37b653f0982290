"""Direct Chipmunk calls for the per-tick hot path.

pymunk's properties (``body.position = ...``) wrap one Chipmunk function each but cost 0.3 to
0.6 microseconds a call in Python glue; calling the same C function through pymunk's cffi
``lib`` costs a third of that, and ``Space.step``'s wrapper costs more than the step itself for
a small space. The world makes 48 such calls per control tick besides its steps
(``benchmarks/call_costs.py``), so it calls these. The functions are the very ones pymunk's
properties call, so results are the same bit for bit.
pymunk is pinned below 8, the major version these names belong to.
"""

from __future__ import annotations

from typing import Any

from pymunk._chipmunk import lib

get_position = lib.cpBodyGetPosition
set_position = lib.cpBodySetPosition
get_velocity = lib.cpBodyGetVelocity
set_velocity = lib.cpBodySetVelocity
get_angle = lib.cpBodyGetAngle
set_angle = lib.cpBodySetAngle
get_rotation = lib.cpBodyGetRotation
get_angular_velocity = lib.cpBodyGetAngularVelocity
set_angular_velocity = lib.cpBodySetAngularVelocity
set_pivot_anchor_a = lib.cpPivotJointSetAnchorA
space_step = lib.cpSpaceStep


def handle(obj: Any) -> Any:
    """The Chipmunk pointer behind a pymunk Body, Space or Constraint."""
    for name in ("_body", "_space", "_constraint"):
        pointer = getattr(obj, name, None)
        if pointer is not None:
            return pointer
    raise TypeError(f"no Chipmunk handle on {obj!r}")
