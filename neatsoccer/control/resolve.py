"""Controllers named on the command line or in a config.

- ``goalie`` (the world file's goalie mode), ``goalie:static``, ``goalie:track``,
  ``goalie:active``: the study's scripted goalie.
- ``stop``: stands still; ``chase``: the scripted ball chaser; ``striker``: the scripted
  striker that aims beside the goalie.
- ``field:attack``, ``field:defend``, ``field:support``, ``field:pass``,
  ``field:pass-forward``: seed 000's potential-field behaviours; ``field:team``: its scripted
  team rule (see ``neatsoccer.control.field_play``).
- ``bolivia``, ``bolivia:home``, ``bolivia:goalie``: seed 003's behaviour-based fielder
  (offensive and home territory) and a goalie in its style, driven by the robot's own camera
  and sonars (:mod:`neatsoccer.control.behaviour`); where ``bolivia`` or ``bolivia:home``
  plays a robot with field teammates, it plays the paper's team lineup
  (:mod:`neatsoccer.control.behaviour_team`).
- ``block``, ``pressure``, ``mark``: seed 001's defensive tactics (block the lane of shooting,
  pressurize the ball, delay by marking; :mod:`neatsoccer.control.tactics`).
- a controller family another package registers in the ``neatsoccer.controllers`` entry-point
  group (``family`` or ``family:argument``): neatsoccer's own ``uct``, ``uct:200``,
  ``uct:50ms`` (seed 002's planner, in the learn room, which this room must not import).
- a path to a genome file (``.json``): the evolved network it holds; or to a policy file of
  another learner (``kind`` ``qlambda``: seed 000's Q table, :mod:`neatsoccer.control.qpolicy`),
  played greedily.
- ``package.module:Class``: a user's own controller class, built with no arguments; it must
  have ``reset(rng)`` and ``act(observation)``.
"""

from __future__ import annotations

import importlib
from functools import cache
from importlib.metadata import EntryPoint, entry_points
from pathlib import Path

from neatsoccer.control.behaviour import Bolivia, BoliviaGoalie, home_player
from neatsoccer.control.behaviour_team import team_controller
from neatsoccer.control.field_play import FIELD_CONTROLLERS
from neatsoccer.control.genome_file import load_genome_file
from neatsoccer.control.goalie import GOALIE_MODES, Goalie
from neatsoccer.control.protocol import Controller, Stop
from neatsoccer.control.qpolicy import load_policy_file, policy_kind
from neatsoccer.control.scripted import Chaser, Striker
from neatsoccer.control.tactics import TACTICS
from neatsoccer.errors import NeatsoccerError, SpecError
from neatsoccer.world.spec import WorldSpec

SEED_CONTROLLERS = {"bolivia": Bolivia, "bolivia:home": home_player,
                    "bolivia:goalie": BoliviaGoalie, **TACTICS, **FIELD_CONTROLLERS}
"""The source documents' scripted systems, by name (seed 003's, seed 001's, seed 000's)."""

BUILT_IN = ("goalie", *(f"goalie:{m}" for m in GOALIE_MODES), "stop", "chase", "striker",
            *SEED_CONTROLLERS)


CONTROLLER_PLUGINS = "neatsoccer.controllers"
"""The entry-point group of controller families from rooms above this one or other packages:
each entry point's name is the family (``uct``), its object a factory called as
``factory(name, spec, robot, key)``. Through it this room resolves a higher room's
controller without importing it."""


@cache
def controller_plugins() -> dict[str, EntryPoint]:
    """The registered controller families, by name (read once per process)."""
    return {point.name: point for point in entry_points(group=CONTROLLER_PLUGINS)}


_FAMILIES = {n.partition(":")[0] for n in BUILT_IN if ":" in n}
"""Built-in names of the form ``family:member`` (``field``, ``goalie``, ``bolivia``): a
mistyped member is an unknown member, not a module to import."""


def names_genome_file(name: str) -> bool:
    """Whether :func:`resolve_controller` reads ``name`` as a genome file: not a built-in
    name, and ending in ``.json`` or naming a file."""
    if name in BUILT_IN or name.startswith("goalie:"):
        return False
    return name.endswith(".json") or Path(name).is_file()


def resolve_controller(name: str, spec: WorldSpec, robot: str,
                       key: str = "controller") -> Controller:
    """The controller ``name`` stands for, for ``robot`` in ``spec``.

    ``key`` names where the name came from (a command-line option or config key), for errors.
    """
    if name == "goalie" or name.startswith("goalie:"):
        mode = name.partition(":")[2] or spec.robot(robot).goalie_mode or "active"
        if mode not in GOALIE_MODES:
            raise SpecError("command line", key, name,
                            f"unknown goalie mode; valid: {', '.join(GOALIE_MODES)}")
        return Goalie(mode)  # type: ignore[arg-type]
    if name == "stop":
        return Stop()
    if name == "chase":
        return Chaser()
    if name == "striker":
        return Striker()
    if name in ("bolivia", "bolivia:home"):
        return team_controller(name, spec, robot)
    if name in SEED_CONTROLLERS:
        return SEED_CONTROLLERS[name]()
    plugin = controller_plugins().get(name.partition(":")[0])
    if plugin is not None:
        return plugin.load()(name, spec, robot, key)
    if names_genome_file(name):
        if policy_kind(name) == "qlambda":
            return load_policy_file(name).controller(spec, robot)
        return load_genome_file(name).controller(spec, robot)
    family = name.partition(":")[0]
    if ":" in name and family in _FAMILIES:
        members = [n for n in BUILT_IN if n.partition(":")[0] == family]
        raise SpecError("command line", key, name,
                        f"unknown {family} controller; valid: {', '.join(members)}")
    if ":" in name:
        return _user_controller(name, key)
    known = ", ".join((*BUILT_IN, *controller_plugins()))
    raise SpecError("command line", key, name,
                    f"not a controller; give one of {known}, a genome file (.json) or "
                    f"package.module:Class")


def _user_controller(name: str, key: str) -> Controller:
    module_name, _, class_name = name.partition(":")
    try:
        module = importlib.import_module(module_name)
    except ImportError as exc:
        raise SpecError("command line", key, name, f"cannot import {module_name!r} ({exc})") \
            from None
    factory = getattr(module, class_name, None)
    if factory is None:
        raise SpecError("command line", key, name, f"module {module_name!r} has no "
                                                   f"{class_name!r}")
    try:
        controller = factory()
    except Exception as exc:
        raise NeatsoccerError(f"{key} = {name!r}: building the controller failed: {exc}") \
            from None
    if not callable(getattr(controller, "act", None)) or \
            not callable(getattr(controller, "reset", None)):
        raise SpecError("command line", key, name,
                        "a controller needs methods reset(rng) and act(observation)")
    return controller
