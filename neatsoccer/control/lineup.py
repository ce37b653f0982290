"""A lineup: which controller plays each robot of a world, by role and by robot name.

In the study's worlds a controller per role is enough (``--player``, ``--defender``,
``--goalie``). A team world has several robots of one role and roles of its own, so a lineup
also takes robot-by-robot choices (``--robot player2=striker``), which win over the role's.
What is left gets its role's default: a goalie plays the study's scripted goalie (in its world
file's ``goalie_mode``), every other robot the scripted ball chaser ``chase``.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from neatsoccer.control.protocol import Controller
from neatsoccer.control.resolve import resolve_controller
from neatsoccer.errors import SpecError
from neatsoccer.world.spec import WorldSpec

ROLE_DEFAULTS: dict[str, str] = {"player": "chase", "defender": "chase", "goalie": "goalie"}
"""The controller a robot of each of the study's roles plays when nothing names one."""
OTHER_DEFAULT = "chase"
"""The controller a robot of any other role plays when nothing names one."""


def parse_assignment(text: str, key: str = "--robot") -> tuple[str, str]:
    """``NAME=CONTROLLER`` as (robot name, controller name); a SpecError names ``key``."""
    name, sep, controller = text.partition("=")
    if not sep or not name.strip() or not controller.strip():
        raise SpecError("command line", key, text,
                        "must be NAME=CONTROLLER, e.g. player2=striker")
    return name.strip(), controller.strip()


def lineup_names(spec: WorldSpec, by_role: Mapping[str, str | None] | None = None,
                 by_robot: Sequence[tuple[str, str]] = (),
                 key: str = "--robot") -> dict[str, tuple[str, str]]:
    """Robot name -> (controller name, where it came from) for every robot of ``spec``.

    ``by_role``: role -> controller name for every robot of that role (None: the default);
    ``by_robot``: (robot name, controller name) pairs, which win over ``by_role``; naming a
    robot the world does not have, or one robot twice, is a SpecError. "Where it came from"
    is ``--<role>``, ``--robot NAME`` or ``default``, for error messages.
    """
    chosen: dict[str, tuple[str, str]] = {}
    for name, controller in by_robot:
        if name not in spec.robot_names:
            raise SpecError("command line", key, f"{name}={controller}",
                            f"world {spec.id} has no robot {name!r}; robots: "
                            f"{', '.join(spec.robot_names)}")
        if name in chosen:
            raise SpecError("command line", key, f"{name}={controller}",
                            f"robot {name!r} is already given {chosen[name][0]!r}")
        chosen[name] = (controller, f"{key} {name}")
    by_role = by_role or {}
    names: dict[str, tuple[str, str]] = {}
    for robot in spec.robots:
        if robot.name in chosen:
            names[robot.name] = chosen[robot.name]
        elif by_role.get(robot.role):
            names[robot.name] = (str(by_role[robot.role]), f"--{robot.role}")
        else:
            names[robot.name] = (ROLE_DEFAULTS.get(robot.role, OTHER_DEFAULT), "default")
    return names


def build_lineup(spec: WorldSpec, by_role: Mapping[str, str | None] | None = None,
                 by_robot: Sequence[tuple[str, str]] = (),
                 key: str = "--robot") -> dict[str, Controller]:
    """Robot name -> a fresh controller for every robot of ``spec`` (see :func:`lineup_names`
    for the rules); each is :func:`~neatsoccer.control.resolve.resolve_controller`'s."""
    return {name: resolve_controller(controller, spec, name, where)
            for name, (controller, where) in lineup_names(spec, by_role, by_robot, key).items()}
