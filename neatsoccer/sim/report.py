"""Text summaries of trials, for the command line."""

from __future__ import annotations

from collections.abc import Mapping

from neatsoccer.fitness.trace import Trace


def scored_by(event, attacks: Mapping[str, str]) -> str:
    """``team left`` for a goal event (``team left, own goal`` when the last touch was the
    other team's); ``attacks`` maps robot names to their teams."""
    own = event.robot is not None and event.robot in attacks and \
        attacks[event.robot] != event.scoring_team
    return f"team {event.scoring_team}" + (", own goal" if own else "")


def describe_event(event, control_dt: float,
                   attacks: Mapping[str, str] | None = None) -> str | None:
    """One line for an event worth printing (touches, kicks that hit, goals), else None.
    With ``attacks`` (robot name -> team), a goal says which team it counts for."""
    t = f"t={event.tick * control_dt:5.1f} s"
    if event.kind == "goal":
        scorer = f", last touch {event.robot}" if event.robot else ""
        team = f": {scored_by(event, attacks)}" if attacks is not None else ""
        return f"{t}  GOAL in the {event.goal} goal{scorer}{team}"
    if event.kind == "touch":
        return f"{t}  {event.robot} touches the ball"
    if event.kind == "kick" and event.hit:
        return f"{t}  {event.robot} kicks the ball"
    return None


def trial_summary(trace: Trace) -> str:
    """``player: scored in the left goal at 12.3 s`` or ``no goal in 25.0 s``, plus counts."""
    goals = [e for e in trace.events if e.kind == "goal"]
    if goals:
        first = goals[0]
        result = f"goal in the {first.goal} goal at {first.tick * trace.control_dt:.1f} s" + (
            f" (last touch {first.robot})" if first.robot else "") + \
            f" for {scored_by(first, getattr(trace, 'attacks', {}))}"
    else:
        result = f"no goal in {trace.duration:.1f} s"
    # A "kick" is the kicker hitting the ball, as the event list prints it; the kicker firing
    # with the ball out of its zone is a "missed kick" (both are kick events).
    counts = {"touch": 0, "kick": 0, "missed kick": 0, "stall": 0, "collision": 0}
    for event in trace.events:
        kind = "missed kick" if event.kind == "kick" and not event.hit else event.kind
        if kind in counts:
            counts[kind] += 1
    plural = {"touch": "touches"}
    tally = ", ".join(f"{n} {kind if n == 1 else plural.get(kind, kind + 's')}"
                      for kind, n in counts.items())
    return f"{result}; {tally}"


def trial_lines(trace: Trace) -> list[str]:
    lines = [f"world {trace.world_id}, scenario seed {trace.scenario_seed}: " + ", ".join(
        f"{name} = {trace.controllers.get(name, 'stop')}" for name in trace.robots)]
    for event in trace.events:
        text = describe_event(event, trace.control_dt, getattr(trace, "attacks", {}))
        if text:
            lines.append("  " + text)
    lines.append(trial_summary(trace))
    return lines
