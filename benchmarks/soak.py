"""Soak: random and extreme wheel commands in every shipped world and in worlds at each
documented bound (:mod:`neatsoccer.world.limits`), counting what must never happen.

Each robot's command each tick is drawn from a mix: uniform in [-1, 1], full forward or
reverse, and the values a broken controller sends (NaN, +-inf, +-1e9), with the kicker fired
at random. Reported per world, as JSON: control ticks run, ball escapes (its centre outside the
walls and goal recesses, :func:`~neatsoccer.world.check.ball_outside_field`), robot escapes
(a robot's centre outside them), and ticks with a non-finite position or velocity. An escaped
scenario is ended and a fresh one drawn, so one escape is counted once.

The bound worlds are ``phase2_v1`` with one bounded value at its lowest or highest allowed
figure, and with the speeds at 99% of the tunnelling rules' limits (the fastest a robot or the
ball may go for the walls' thickness and the physics step). A bound that no world can reach
alone (it breaks another check) is listed under ``skipped`` with the reason.

Not in the default test suite. Run: ``python benchmarks/soak.py [--ticks N] [--scenario-ticks
T] [--seed S]``; ``--ticks`` is per world.
"""

from __future__ import annotations

import argparse
import json
import math
import time
from typing import Any

import numpy as np

from neatsoccer.errors import SpecError
from neatsoccer.strict_toml import load_dataclass, read_toml
from neatsoccer.world.check import ball_outside_field
from neatsoccer.world.limits import BOUNDS
from neatsoccer.world.loading import find_world, list_worlds
from neatsoccer.world.spec import WorldSpec
from neatsoccer.world.state import Action
from neatsoccer.world.world import World

EXTREMES = (math.nan, math.inf, -math.inf, 1e9, -1e9, 1.0, -1.0)


def extreme_actions(world: World, rng: np.random.Generator) -> dict[str, Action]:
    actions = {}
    for name in world.robots:
        wheels = []
        for _ in range(2):
            draw = rng.random()
            wheels.append(float(rng.uniform(-1, 1)) if draw < 0.5
                          else EXTREMES[int(rng.integers(len(EXTREMES)))])
        actions[name] = Action(wheels[0], wheels[1], bool(rng.random() < 0.3))
    return actions


def robot_outside_field(world: World) -> bool:
    geometry = world.geometry
    depth = max((g.depth for g in geometry.goals.values()), default=0.0)
    for robot in world.robots.values():
        x, y = robot.body.position
        if abs(y) > geometry.half_width or abs(x) > geometry.half_length + depth:
            return True
    return False


def non_finite(world: World) -> bool:
    values = [*world.ball.position, *world.ball.velocity]
    for robot in world.robots.values():
        values += [*robot.body.position, *robot.body.velocity, robot.body.angle]
    return not all(math.isfinite(v) for v in values)


def soak(spec: WorldSpec, ticks: int, scenario_ticks: int, seed: int) -> dict[str, Any]:
    """Play ``ticks`` control ticks of extreme commands in ``spec``, a fresh scenario every
    ``scenario_ticks`` ticks (or after an escape)."""
    rng = np.random.default_rng([seed, sum(spec.id.encode())])
    found = {"ticks": 0, "scenarios": 0, "ball_escapes": 0, "robot_escapes": 0,
             "non_finite_ticks": 0, "goals": 0}
    started = time.perf_counter()
    while found["ticks"] < ticks:
        try:
            world = World.from_rng(spec, rng)
        except SpecError as exc:  # a start region the robots cannot be placed in
            found["undrawable"] = str(exc)
            break
        found["scenarios"] += 1
        for _ in range(min(scenario_ticks, ticks - found["ticks"])):
            events = world.step(extreme_actions(world, rng))
            found["ticks"] += 1
            found["goals"] += sum(1 for e in events if e.kind == "goal")
            if non_finite(world):
                found["non_finite_ticks"] += 1
                break
            if ball_outside_field(world):
                found["ball_escapes"] += 1
                break
            if robot_outside_field(world):
                found["robot_escapes"] += 1
                break
    found["seconds"] = round(time.perf_counter() - started, 2)
    return found


def _with(data: dict[str, Any], key: str, value: Any) -> dict[str, Any]:
    data = json.loads(json.dumps(data))
    table, _, rest = key.partition(".")
    targets = data[table] if table in ("robots", "goals") else [data.setdefault(table, {})]
    for target in targets:
        parts = rest.split(".")
        for part in parts[:-1]:
            target = target.setdefault(part, {})
        target[parts[-1]] = value
    return data


def bound_worlds(base: str = "phase2_v1") -> tuple[list[tuple[str, WorldSpec]], list[dict]]:
    """``base`` with each bounded value at its bounds (every robot and goal alike), and at the
    tunnelling rules' limits; and the bounds that cannot be reached alone, with why."""
    path = find_world(base)
    data = read_toml(path)
    spec = load_dataclass(WorldSpec, data, path)
    dt, wall = spec.physics.physics_dt, spec.field.wall_thickness
    variants = []
    for key, bound in BOUNDS.items():
        for side, value in (("low", bound.low), ("high", bound.high)):
            if value is not None:
                variants.append((f"{key} = {value:g} ({side})", _with(data, key, value)))
    fastest_robot = 0.99 * min(wall / 2, min(spec.robots[0].length, spec.robots[0].width) / 2) \
        / dt
    variants.append((f"robots.max_wheel_speed = {fastest_robot:.4g} (tunnelling limit)",
                     _with(data, "robots.max_wheel_speed", fastest_robot)))
    fastest_ball = 0.99 * min(wall, spec.ball.radius) / dt
    variants.append((f"ball.max_speed = {fastest_ball:.4g} (tunnelling limit)",
                     _with(data, "ball.max_speed", fastest_ball)))
    thin = BOUNDS["field.wall_thickness"].low
    thinnest = _with(_with(data, "field.wall_thickness", thin), "ball.max_speed",
                     0.99 * thin / dt)
    thinnest = _with(thinnest, "robots.max_wheel_speed", 0.99 * thin / 2 / dt)
    variants.append((f"field.wall_thickness = {thin:g} with the speeds at its tunnelling "
                     "limits", thinnest))
    worlds, skipped = [], []
    for name, variant in variants:
        try:
            worlds.append((name, load_dataclass(WorldSpec, variant, f"{base} with {name}")))
        except SpecError as exc:
            skipped.append({"world": name, "reason": exc.expected})
    return worlds, skipped


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ticks", type=int, default=20_000, help="control ticks per world")
    parser.add_argument("--scenario-ticks", type=int, default=500)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    shipped = [(entry.id, load_dataclass(WorldSpec, read_toml(entry.path), entry.path))
               for entry in list_worlds()]
    bounded, skipped = bound_worlds()
    results = []
    for group, worlds in (("shipped", shipped), ("bound", bounded)):
        for name, spec in worlds:
            results.append({"group": group, "world": name,
                            **soak(spec, args.ticks, args.scenario_ticks, args.seed)})
    totals = {key: sum(r[key] for r in results)
              for key in ("ticks", "scenarios", "ball_escapes", "robot_escapes",
                          "non_finite_ticks", "goals")}
    print(json.dumps({"ticks_per_world": args.ticks, "scenario_ticks": args.scenario_ticks,
                      "seed": args.seed, "totals": totals, "worlds": results,
                      "skipped": skipped}, indent=1))


if __name__ == "__main__":
    main()
