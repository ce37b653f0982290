"""Per-tick rewards from a fitness module.

A fitness module scores a whole Trace (:mod:`neatsoccer.fitness.module`); a learner wants a
reward every control tick. :class:`TickRewards` gives, after tick ``t``, the change in the
module's primary value from the trial of ``t`` ticks to the trial of ``t + 1``:

    reward_t = F(trace[:t + 1]) - F(trace[:t])

so no module has to be written twice. The rewards telescope: over a trial they add up to the
module's value on the whole Trace (to within float rounding of the sum; ``value`` is the exact
figure), which is what evolution selects on. For a module whose terms are counts of ticks
(``player_composite``, ``defender_composite``) a tick's reward is the weighted terms that fired
on it; for one that averages over the trial (``shaped``'s progress estimators) or judges a kick
by where the ball went afterwards, it is the change in that judgement, and the reward lands on
the tick the module's value changes. Every tick rescores the trial so far, so the cost grows
with the tick; for the two composite modules an incremental twin gives the same values at a
fixed cost per tick (:mod:`neatsoccer.learn.composite_ticks`; ``benchmarks/env_overhead.py``
measures both).
"""

from __future__ import annotations

from collections.abc import Mapping

from neatsoccer.errors import SpecError
from neatsoccer.fitness.registry import DEFAULT_MODULES, Fitness, make_fitness
from neatsoccer.learn.live import LiveTrial
from neatsoccer.world.spec import WorldSpec

FitnessChoice = str | Fitness | Mapping[str, str | Fitness] | None
"""A module name (``player_composite``, ``package.module:function``), a ready Fitness, a map
of agent name -> either, or None for each agent's role default."""


def fitness_for_agents(choice: FitnessChoice, spec: WorldSpec, agents: tuple[str, ...],
                       source: str) -> dict[str, Fitness]:
    """One Fitness per agent: ``choice`` for all, or per agent; an agent left out gets its
    role's default module (:data:`~neatsoccer.fitness.registry.DEFAULT_MODULES`). An agent
    whose role has no default, a name that is not an agent, or an unknown module is a SpecError
    naming ``source``, the key and the value."""
    if choice is None or isinstance(choice, str | Fitness):
        chosen = {agent: choice for agent in agents}
    elif isinstance(choice, Mapping):
        for agent in choice:
            if agent not in agents:
                raise SpecError(source, "fitness", agent,
                                f"not an agent; agents: {', '.join(agents)}")
        chosen = {agent: choice.get(agent) for agent in agents}
    else:
        raise SpecError(source, "fitness", choice,
                        "must be a module name, a Fitness or a map of agent -> either")
    result: dict[str, Fitness] = {}
    for agent, one in chosen.items():
        key = f"fitness[{agent!r}]"
        if isinstance(one, Fitness):
            result[agent] = one
            continue
        if one is None:
            role = spec.robot(agent).role
            one = DEFAULT_MODULES.get(role)
            if one is None:
                raise SpecError(source, key, None,
                                f"there is no default fitness for the {role}; name a module "
                                f"(one of {', '.join(sorted(DEFAULT_MODULES.values()))}, "
                                "goal_only, shaped, or package.module:function)")
        result[agent] = make_fitness(one, source=source, key=key)
    return result


class TickRewards:
    """Each agent's reward per tick: the change in its Fitness's primary value on ``trial``
    so far (see the module docstring). The composite modules keep their counts up tick by
    tick (:mod:`neatsoccer.learn.composite_ticks`, the same values bit for bit); any other
    module rescores the trial every tick."""

    def __init__(self, fitness: Mapping[str, Fitness], trial: LiveTrial) -> None:
        from neatsoccer.learn.composite_ticks import composite_counts

        self.fitness = dict(fitness)
        self.trial = trial
        self.counts = {agent: composite_counts(f, trial, agent)
                       for agent, f in self.fitness.items()}
        """Agent -> its incremental twin, or None where its module is rescored."""
        self.value: dict[str, float] = dict.fromkeys(self.fitness, 0.0)
        """Agent -> its module's primary value on the trial so far: exact, where the sum of
        the rewards is exact only to rounding."""

    def reset(self) -> None:
        """Start a trial (after the LiveTrial's reset): before its first tick every value is
        0, so the rewards of a trial add up to the module's value on its whole Trace."""
        self.value = dict.fromkeys(self.fitness, 0.0)
        for counts in self.counts.values():
            if counts is not None:
                counts.reset()

    def step(self) -> dict[str, float]:
        """The rewards for the tick the trial just played."""
        rewards = {}
        value, counts = self.value, self.counts
        for agent, fitness in self.fitness.items():
            twin = counts[agent]
            now = twin.update() if twin is not None else \
                fitness.evaluate(self.trial.trace(), agent).primary
            rewards[agent] = now - value[agent]
            value[agent] = now
        return rewards
