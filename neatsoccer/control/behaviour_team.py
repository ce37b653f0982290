"""Seed 003's team: how ``bolivia`` (and ``bolivia:home``) plays every robot of a team.

Werger's "Spirit of Bolivia" fielded four fielders and a goalie (section 3.2: "the team's four
'fielders' ... our goalie, whose behavior was much simpler though very effective"). Its team
play was "an extremely simple modification" of the one-robot system (section 5): the fielders
all run the same behaviours, differ only in a few of Patrol's parameters (minimal
heterogeneity, sections 2.2 and 4.2), and cooperate through the environment alone: Safety and
**Disperse** on their sonars (5.1), no communication and no telling a teammate from an
opponent (5.1.3).

:func:`team_controller` builds that lineup, robot by robot, from the world file. A robot alone
on its team's field (the study's 1 vs 1 worlds) gets the fielder as it always had it: its
world's sonar if the world mounts one, else a blind Safety, so the one-robot figures stand. A
robot with field teammates gets

- the team's goalie, if the team has no goalie robot of its own: its last field robot plays
  :class:`~neatsoccer.control.behaviour.BoliviaGoalie` (the paper's composition, a goalie
  behind the fielders; a team world with goalies gives the team its own);
- otherwise a fielder (:class:`~neatsoccer.control.behaviour.Bolivia`) carrying the Pioneer's
  sonar ring (:data:`~neatsoccer.control.behaviour.PIONEER_SONAR`) where the world mounts none:
  Safety on its forward beams keeps it from driving head-on into robots, "repulsion from each
  other" (5.1.1), and Disperse on its side beams turns it away from a robot or wall close
  beside it; with the "attraction" to the ball these make the paper's formations. The
  fielders alternate Patrol's direction of rotation (counter-clockwise first), so that they
  "tend to patrol separate territories" (4.2), and, for ``bolivia``, their territory ranges:
  the first offensive, the second at home (:data:`~neatsoccer.control.behaviour.HOME_TERRITORY`),
  and so on (5.1.3: "a Patrol behavior ... which assigns a rough territory to each player").
  ``bolivia:home`` gives every fielder the home ranges.

Every robot still sees through the trial's camera (the study's colours: ball, goals and the
other robots it knows, never its teammate as a teammate) and reads from the global view only
the fixed facts :class:`~neatsoccer.control.behaviour.Bolivia` reads (which colour is the
ball, which goal is whose). The carried sonar is computed from the robot's own pose exactly as
a mounted one (:func:`neatsoccer.world.sonar.read_sonar`), noise-free, drawing nothing.
"""

from __future__ import annotations

from collections.abc import Mapping

from neatsoccer.control.behaviour import PIONEER_SONAR, Bolivia, BoliviaGoalie, home_player
from neatsoccer.world.spec import WorldSpec

TEAM_SETTINGS: Mapping[str, float] = {"patrol_turn": 0.4, "full_speed_range": 0.25,
                                       "disperse_range": 0.5, "disperse_gain": 0.3}
"""The :class:`~neatsoccer.control.behaviour.Bolivia` parameters of every fielder of a team
(Patrol's rotation changes sign from one fielder to the next). Safety allows full speed from
0.25 m of forward clearance (1 m for a lone fielder): chosen on tuning scenarios (seed 7100,
docs/baselines.md), where 0.25 m lost fewer duels for the ball than 1 m. Disperse turns away
at up to 0.3 of full rotation from a side reading under 0.5 m: the paper's "a little bit",
our numbers."""


def field_mates(spec: WorldSpec, robot: str) -> tuple[str, ...]:
    """The field robots (every role but ``goalie``) of ``robot``'s team, the robots attacking
    the goal it attacks, in world-file order; ``robot`` among them if it is one."""
    side = spec.robot(robot).attacks
    return tuple(r.name for r in spec.robots if r.attacks == side and r.role != "goalie")


def has_goalie(spec: WorldSpec, robot: str) -> bool:
    """Whether ``robot``'s team has a robot of role ``goalie``."""
    side = spec.robot(robot).attacks
    return any(r.attacks == side and r.role == "goalie" for r in spec.robots)


def team_controller(name: str, spec: WorldSpec, robot: str) -> Bolivia | BoliviaGoalie:
    """``bolivia`` or ``bolivia:home`` for ``robot`` of ``spec``: its place in the team's
    lineup (see the module)."""
    if name not in ("bolivia", "bolivia:home"):
        raise ValueError(f"{name!r}: the seed-003 team is bolivia or bolivia:home")
    beams = spec.robot(robot).sonar.beams or None
    home = name == "bolivia:home"
    mates = field_mates(spec, robot)
    if robot not in mates or len(mates) < 2:
        return home_player(beams=beams) if home else Bolivia(beams=beams)
    index = mates.index(robot)
    if not has_goalie(spec, robot) and index == len(mates) - 1:
        return BoliviaGoalie()
    settings: dict[str, object] = {**TEAM_SETTINGS, "beams": beams, "name": name,
                                   "carry_sonar": None if beams else PIONEER_SONAR}
    settings["patrol_turn"] = TEAM_SETTINGS["patrol_turn"] * (1 if index % 2 == 0 else -1)
    if home or index % 2 == 1:
        return home_player(**settings)
    return Bolivia(**settings)  # type: ignore[arg-type]
