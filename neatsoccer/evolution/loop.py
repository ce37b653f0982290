"""The co-evolution loop: two neat-python populations (or one, in phase 1), one generation at a
time, with common random numbers, opponent sampling, checkpoints and champions.

Side effects (printing, progress bars) are subscribers: objects with any of the hooks
``on_start(run)``, ``on_generation(run, line)``, ``on_checkpoint(run, path)``, ``on_end(run)``.
The statistics file, checkpoints and champion files are the loop's own output and always written.
"""

from __future__ import annotations

import dataclasses
import json
import math
import pickle
import shutil
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from time import perf_counter
from typing import Any, NamedTuple

from neatsoccer.atomic import atomic_write_text
from neatsoccer.control.genome_file import (
    GenomeRecord,
    genome_genes,
    load_genome_file,
    save_genome_file,
)
from neatsoccer.control.network import NetworkSpec
from neatsoccer.errors import NeatsoccerError
from neatsoccer.evolution.backends import Backend, make_backend
from neatsoccer.evolution.evaluate import EvaluationContext, RoleSetup
from neatsoccer.evolution.experiment import Experiment, load_experiment, relative_path
from neatsoccer.evolution.final_record import (
    FINAL_FILE,
    ConditionTally,
    FinalCandidate,
    FinalRole,
    FinalSelection,
)
from neatsoccer.evolution.guards import check_generations, new_run_dir, probe_writable
from neatsoccer.evolution.matches import (
    CHAMPION_STREAM,
    VALIDATION_STREAM,
    Entrant,
    combine,
    condition_of,
    plan_candidate_matches,
    plan_condition_matches,
    plan_matches,
    plan_rejudging,
    rank_by_condition,
)
from neatsoccer.evolution.population import RolePopulation
from neatsoccer.evolution.start import save_start
from neatsoccer.evolution.stats import STATS_FILE, RoleStats, role_statistics
from neatsoccer.evolution.storage import latest_checkpoint, save_checkpoint
from neatsoccer.vision.spec import CameraSpec
from neatsoccer.world.spec import WorldSpec

RUN_CONFIG = "experiment.json"


@dataclass
class RunState:
    """What changes from generation to generation (and what a checkpoint holds)."""

    generation: int
    populations: dict[str, dict[str, Any]]
    hall_of_fame: dict[str, list[Entrant]]
    champions: dict[str, Entrant]
    stats: list[dict[str, Any]]
    stage: int
    best_fitness: float | None
    stale_generations: int
    stopped_early: bool = False
    history: dict[str, list[Entrant]] = dataclasses.field(default_factory=dict)
    """Role -> the champions of the last ``[final] candidates`` generations (oldest first),
    the final selection's candidates."""
    selected: dict[str, Any] | None = None
    """The final selection's record once it has run (see ``FinalSelectionConfig``)."""


class Rejudging(NamedTuple):
    """What a generation's champion re-judging found."""

    champions: dict[str, dict[str, Any]]
    """Role -> the crowned candidate's record over its extra matches, and the candidates."""
    evaluations: int
    """Matches played (those of a candidate's role in a world without its robot are not)."""
    ticks: int
    timings: dict[str, float]


class Coevolution:
    """A run in a run directory. Build with :meth:`start` (new) or :meth:`resume`."""

    def __init__(self, experiment: Experiment, run_dir: Path, state: RunState | None,
                 subscribers: Sequence[Any] = (), backend: dict[str, Any] | None = None) -> None:
        self.experiment = experiment
        self.config = experiment.config
        self.run_dir = Path(run_dir)
        self.subscribers = list(subscribers)
        self.backend_options = {"kind": self.config.backend.kind,
                                "workers": self.config.backend.workers,
                                "address": self.config.backend.address,
                                "chunk_size": self.config.backend.chunk_size, **(backend or {})}
        self.populations = {role: RolePopulation(role, experiment.neat_configs[role])
                            for role in self.config.evolved}
        # A role's first robot names it (its genome file's robot); its genome plays them all.
        robots: dict[str, str] = {}
        for robot in experiment.world.robots:
            robots.setdefault(robot.role, robot.name)
        self.robots = {role: robots[role] for role in self.config.evolved}
        self.goalie = self.config.goalie.removeprefix("goalie:") if self.config.goalie != \
            "goalie" else experiment.world.goalie_mode
        if state is None:
            for role, population in self.populations.items():
                if role in experiment.start_states:
                    population.adopt(experiment.start_states[role])
                else:
                    population.create(self.config.seed)
            state = RunState(0, {}, {r: [] for r in self.populations}, {}, [], 0, None, 0)
        else:
            for role, population in self.populations.items():
                population.restore(state.populations[role])
        self.state = state
        self.last_line: dict[str, Any] | None = None
        self.checkpointed: int | None = None
        """The generation whose checkpoint is on disk as this run holds it (a resumed one's)."""

    # -- construction ---------------------------------------------------------------------

    @classmethod
    def start(cls, experiment: Experiment, run_dir: str | Path,
              subscribers: Sequence[Any] = (), backend: dict[str, Any] | None = None
              ) -> Coevolution:
        """A new run: the run directory gets copies of the experiment, its world and INIs.
        A setup that fails (the folder cannot be made or written, the disk fills) removes
        what it wrote and raises one NeatsoccerError naming the file."""
        run_dir = Path(run_dir)
        if (run_dir / RUN_CONFIG).exists():
            raise NeatsoccerError(f"{run_dir}: a run already exists here; resume it with "
                                  f"'neatsoccer resume {run_dir}' or choose another --run-dir")
        with new_run_dir(run_dir):
            return cls._start(experiment, run_dir, subscribers, backend)

    @classmethod
    def _start(cls, experiment: Experiment, run_dir: Path, subscribers: Sequence[Any],
               backend: dict[str, Any] | None) -> Coevolution:
        resolved = experiment.config.resolved()
        resolved["backend"].update(backend or {})  # kept for resume
        resolved["world"] = _copy_world(experiment, experiment.config.world,
                                        experiment.world, run_dir)
        resolved["more_worlds"] = [
            _copy_world(experiment, name, spec, run_dir)
            for name, spec in zip(experiment.config.more_worlds, experiment.more_worlds,
                                  strict=True)] if not experiment.conditions else []
        worlds = (experiment.world, *experiment.more_worlds)
        for i, (condition, planned, validation) in enumerate(zip(
                experiment.config.conditions, experiment.conditions,
                experiment.validation_conditions, strict=True)):
            table = resolved["conditions"][i]
            if condition.world:
                table["world"] = _copy_world(experiment, condition.world,
                                             worlds[planned.world], run_dir)
            if condition.validate_world:
                table["validate_world"] = _copy_world(experiment, condition.validate_world,
                                                      worlds[validation.world], run_dir)
            for role in ("player", "defender"):
                controller = getattr(planned, role)
                if controller.endswith(".json"):
                    copy = run_dir / f"condition{i}_{role}.json"
                    shutil.copyfile(controller, copy)
                    table[role] = copy.name
        for role, controller in experiment.opponents.items():
            if controller.endswith(".json"):  # a genome file: the run keeps its own copy
                copy = run_dir / f"opponent_{role}.json"
                shutil.copyfile(controller, copy)
                resolved["opponents"][role]["controller"] = copy.name
        for role, ini in experiment.neat_configs.items():
            copy = run_dir / f"neat_{role}.ini"
            shutil.copyfile(ini, copy)
            resolved["roles"][role]["neat_config"] = copy.name
            resolved["roles"][role]["fitness"] = experiment.fitness[role].to_config()
            if role in experiment.start_states:
                resolved["roles"][role]["start_from"] = save_start(
                    experiment.start_states[role], run_dir, role)
        if experiment.source.suffix == ".toml":
            shutil.copyfile(experiment.source, run_dir / "experiment.toml")
        atomic_write_text(run_dir / RUN_CONFIG, json.dumps(resolved, indent=1) + "\n")
        run = cls(load_experiment(run_dir / RUN_CONFIG), run_dir, None, subscribers, backend)
        return run

    @classmethod
    def resume(cls, run_dir: str | Path, subscribers: Sequence[Any] = (),
               backend: dict[str, Any] | None = None,
               generations: int | None = None) -> Coevolution:
        """Continue a run from its newest checkpoint (``generations`` may extend it)."""
        run_dir = Path(run_dir)
        if not (run_dir / RUN_CONFIG).is_file():
            raise NeatsoccerError(f"{run_dir}: not a run directory (no {RUN_CONFIG})")
        experiment = load_experiment(run_dir / RUN_CONFIG)
        saved = latest_checkpoint(run_dir / "checkpoints")
        check_generations(run_dir, generations, 0 if saved is None else saved["generation"])
        for folder in (run_dir, run_dir / "checkpoints"):
            if folder.is_dir():
                probe_writable(folder, "resume the run")
        if generations is not None and generations != experiment.config.generations:
            config = dataclasses.replace(experiment.config, generations=generations)
            experiment = dataclasses.replace(experiment, config=config)
            resolved = json.loads((run_dir / RUN_CONFIG).read_text())
            resolved["generations"] = generations
            atomic_write_text(run_dir / RUN_CONFIG, json.dumps(resolved, indent=1) + "\n")
        if backend:  # the run keeps the backend it was last told to use
            resolved = json.loads((run_dir / RUN_CONFIG).read_text())
            resolved["backend"].update(backend)
            atomic_write_text(run_dir / RUN_CONFIG, json.dumps(resolved, indent=1) + "\n")
            experiment = load_experiment(run_dir / RUN_CONFIG)  # generations as written above
        state = RunState(**saved["run"]) if saved is not None else None
        run = cls(experiment, run_dir, state, subscribers, backend)
        if state is not None:
            run.checkpointed = state.generation  # on disk already: never rewritten
            run._write_stats()
        return run

    # -- the loop -------------------------------------------------------------------------

    @property
    def finished(self) -> bool:
        return self.state.generation >= self.config.generations or self.state.stopped_early

    def context(self) -> EvaluationContext:
        roles = {}
        for role in self.config.evolved:
            role_config = self.config.roles[role]
            roles[role] = RoleSetup(self.robots[role], role_config.encoder, role_config.outputs,
                                    role_config.act_every,
                                    self.experiment.fitness[role].to_config())
        return EvaluationContext(self.experiment.world, self.config.camera, roles,
                                 self.config.goalie, self.config.ticks,
                                 self.config.stop_on_goal, self.experiment.more_worlds,
                                 {role: (name, self.config.opponents[role].act_every)
                                  for role, name in self.experiment.opponents.items()})

    def run(self) -> RunState:
        """Evolve until the configured generations (or early stopping); checkpoint on the way
        and on Ctrl-C. Returns the final state."""
        self._emit("on_start")
        backend: Backend | None = None
        snapshot: bytes | None = None
        written: int | None = self.checkpointed
        try:
            backend = make_backend(context=self.context(), **self.backend_options)
            while not self.finished:
                snapshot = self._snapshot()
                generation = self.state.generation
                if written != generation and (generation % self.config.checkpoint.every == 0):
                    self._checkpoint(snapshot, generation)
                    written = generation
                self._generation(backend)
            if self.config.final.trials and self.state.selected is None:
                self._select_final(backend)
                written = None  # the checkpoint must hold the selection
            if written != self.state.generation:
                self._checkpoint(self._snapshot(), self.state.generation)
        except KeyboardInterrupt:
            if snapshot is not None and written != _generation_of(snapshot):
                self._checkpoint(snapshot, _generation_of(snapshot))
            raise
        finally:
            if backend is not None:
                backend.close()
        self._emit("on_end")
        return self.state

    def _generation(self, backend: Backend) -> None:
        config, state = self.config, self.state
        generation = state.generation
        started = perf_counter()
        stages = config.curriculum
        goalie_modes = stages[state.stage].modes if stages else config.goalie_modes
        entrants = {role: self._entrants(role) for role in self.populations}
        if self.experiment.conditions:
            jobs = plan_condition_matches(self.experiment.conditions, generation, config.seed,
                                          entrants["player"], entrants.get("defender", []),
                                          state.champions, state.hall_of_fame)
        else:
            jobs = plan_matches(config.pairing.scheme, generation, config.seed, config.trials,
                                entrants["player"], entrants.get("defender", []),
                                state.champions, state.hall_of_fame, goalie_modes)
        results = backend.evaluate(jobs)

        worlds = 1 + len(self.config.more_worlds)
        primaries: dict[str, dict[int, list[tuple[Any, float]]]] = {
            r: {} for r in self.populations}
        terms: dict[str, dict[int, dict[str, float]]] = {r: {} for r in self.populations}
        goals: dict[str, dict[int, list[int]]] = {r: {} for r in self.populations}
        # Per role and condition: [matches, with a goal for the role, with one against it].
        by_condition: dict[str, dict[int, list[int]]] = {r: {} for r in self.populations}
        timings: dict[str, float] = {}
        ticks = 0
        for job, result in zip(jobs, results, strict=True):
            ticks += result.ticks
            _add_timings(timings, result.timings)
            for role, (primary, role_terms) in result.fitness.items():
                entrant = job.player if role == "player" else job.defender
                assert entrant is not None
                primaries[role].setdefault(entrant.key, []).append(
                    (condition_of(job, worlds), primary))
                if job.condition is not None:
                    tally = by_condition[role].setdefault(job.condition, [0, 0, 0])
                    tally[0] += 1
                    tally[1] += result.goals[role][0] > 0
                    tally[2] += result.goals[role][1] > 0
                bucket = terms[role].setdefault(entrant.key, {})
                for name, value in role_terms.items():
                    bucket[name] = bucket.get(name, 0.0) + value
                goals[role].setdefault(entrant.key, []).append(result.goals[role][0])

        line: dict[str, Any] = {"generation": generation,
                                "goalie": "conditions" if self.experiment.conditions else
                                "+".join(goalie_modes) if goalie_modes else self.goalie,
                                "evaluations": sum(1 for r in results if r.ticks),
                                "ticks": ticks, "roles": {}}
        fitness: dict[str, dict[int, float]] = {}
        for role, population in self.populations.items():
            fitness[role] = {}
            for key in population.genomes:
                played = primaries[role].get(key, [])
                if not played:
                    raise RuntimeError(f"{role} genome {key} played no match")
                # On the scale of `trials` matches, where a scheme gave a genome more or
                # fewer (the study summed over its 3 trials); the terms are sums.
                expected = self._expected_matches(role)
                fitness[role][key] = combine(played, expected, config.combine_trials)
                scale = expected / len(played)
                terms[role][key] = {n: v * scale for n, v in terms[role][key].items()}
            if config.combine_trials == "condition_rank":
                fitness[role] = rank_by_condition(
                    {key: primaries[role][key] for key in population.genomes},
                    self._expected_matches(role))
            population.set_fitness(fitness[role])

        crowned, rejudged = self._crown(backend, generation, entrants, goalie_modes)
        if rejudged is not None:
            line["rejudged_evaluations"] = rejudged.evaluations
            line["evaluations"] += rejudged.evaluations
            line["ticks"] += rejudged.ticks
            _add_timings(timings, rejudged.timings)
        for role, population in self.populations.items():
            champion = population.genomes[crowned[role]]
            champion_goals = goals[role][champion.key]
            all_goals = [g for per_genome in goals[role].values() for g in per_genome]
            line["roles"][role] = role_statistics(
                fitness[role], terms[role], len(population.species.species), champion.key,
                sum(champion_goals), len(champion_goals),
                sum(1 for g in all_goals if g > 0), len(all_goals))
            if rejudged is not None:
                line["roles"][role]["champion"]["rejudged"] = rejudged.champions[role]
            if by_condition[role]:
                labels = self.experiment.condition_labels
                line["roles"][role]["conditions"] = {
                    labels[c]: {"matches": n, "scoring_rate": k / n, "conceding_rate": a / n}
                    for c, (n, k, a) in sorted(by_condition[role].items())}
            entrant = next(e for e in entrants[role] if e.key == champion.key)
            state.champions[role] = entrant
            state.hall_of_fame[role] = (state.hall_of_fame[role] + [entrant])[
                -config.pairing.hall_of_fame:]
            if config.final.candidates:
                state.history[role] = (state.history.get(role, []) + [entrant])[
                    -config.final.candidates:]
            self._save_champion(role, champion, entrant, line["roles"][role])

        self._advance_curriculum(line)
        self._check_early_stop(line)
        # Always reproduce, even after the last generation: the state a checkpoint holds is
        # then the start of the next generation, so a finished run can be extended exactly.
        reproduce_started = perf_counter()
        for population in self.populations.values():
            population.reproduce(config.seed)
        timings["reproduction"] = perf_counter() - reproduce_started
        line["timings_s"] = {k: round(v, 4) for k, v in timings.items()}
        line["wall_time_s"] = round(perf_counter() - started, 4)
        state.generation = generation + 1
        state.selected = None  # a new generation makes new candidates: select again
        state.stats.append(line)
        self._write_stats()
        self.last_line = line
        self._emit("on_generation", line)

    def _crown(self, backend: Backend, generation: int, entrants: dict[str, list[Entrant]],
               goalie_modes: Sequence[str]) -> tuple[dict[str, int], Rejudging | None]:
        """Each role's champion key, and what re-judging found (None when ``[champion]
        trials`` is 0). See :class:`~neatsoccer.evolution.experiment.ChampionConfig`."""
        rule = self.config.champion
        ranked = {role: population.ranked() for role, population in self.populations.items()}
        if rule.trials == 0:
            return {role: genomes[0].key for role, genomes in ranked.items()}, None
        by_key = {role: {e.key: e for e in role_entrants}
                  for role, role_entrants in entrants.items()}
        candidates = {role: [by_key[role][g.key] for g in genomes[:rule.candidates]]
                      for role, genomes in ranked.items()}
        opponents = {role: by_key[role][genomes[0].key] for role, genomes in ranked.items()}
        if self.experiment.conditions:
            jobs = plan_candidate_matches(self.experiment.conditions, candidates, opponents,
                                          rule.trials, self.config.seed, generation,
                                          CHAMPION_STREAM)
        else:
            jobs = plan_rejudging(generation, self.config.seed, rule.trials, candidates,
                                  opponents, goalie_modes)
        records: dict[str, dict[int, dict[str, float]]] = {r: {} for r in candidates}
        # Net goals per condition, for crowning by the worst one.
        nets: dict[str, dict[int, list[tuple[Any, float]]]] = {r: {} for r in candidates}
        worlds = 1 + len(self.config.more_worlds)
        timings: dict[str, float] = {}
        ticks = 0
        for job, result in zip(jobs, backend.evaluate(jobs), strict=True):
            ticks += result.ticks
            _add_timings(timings, result.timings)
            role = job.score[0]
            if role not in result.fitness:  # a world without this role's robot
                continue
            entrant = job.player if role == "player" else job.defender
            assert entrant is not None
            scored, conceded, _ = result.goals[role]
            record = records[role].setdefault(
                entrant.key, {"matches": 0, "goals_for": 0, "goals_against": 0, "fitness": 0.0})
            record["matches"] += 1
            record["goals_for"] += scored
            record["goals_against"] += conceded
            record["fitness"] += result.fitness[role][0]
            nets[role].setdefault(entrant.key, []).append(
                (condition_of(job, worlds), float(scored - conceded)))
        crowned, found = {}, {}
        combine_trials = self.config.combine_trials
        for role, role_records in records.items():
            order = [e.key for e in candidates[role]]
            # By the most net goals (for worst_condition: its matches' count times the mean
            # in its worst condition), then fitness, then rank.
            crowned[role] = max(order, key=lambda k: (
                combine(nets[role][k], len(nets[role][k]), combine_trials),
                role_records[k]["fitness"],
                -order.index(k)))
            found[role] = {"candidates": order, **role_records[crowned[role]]}
        return crowned, Rejudging(found, sum(r["matches"] for rs in records.values()
                                             for r in rs.values()), ticks, timings)

    def _select_final(self, backend: Backend) -> None:
        """The final selection (see :class:`~neatsoccer.evolution.experiment.
        FinalSelectionConfig`): defenders first, against the last player champion; then the
        players, against the defender chosen. Writes ``final.json`` (a
        :class:`~neatsoccer.evolution.final_record.FinalSelection`) and each chosen genome
        file as ``champions/ROLE.json``."""
        started = perf_counter()
        rule, state = self.config.final, self.state
        chosen: dict[str, Entrant] = dict(state.champions)
        roles: dict[str, FinalRole] = {}
        matches = ticks = 0
        labels = self.experiment.condition_labels
        for role in sorted(self.populations, key=lambda r: r != "defender"):
            seen: dict[int, Entrant] = {}
            for entrant in state.history.get(role, []):
                seen.pop(entrant.key, None)  # keep each genome's newest crowning
                seen[entrant.key] = entrant
            if not seen:
                continue
            other = "player" if role == "defender" else "defender"
            jobs = plan_candidate_matches(
                self.experiment.validation_conditions, {role: list(seen.values())},
                {other: chosen[other]} if other in chosen else {}, rule.trials,
                self.config.seed, 0, VALIDATION_STREAM, fixed_seeds=True)
            tallies = {k: FinalCandidate(k, e.generation) for k, e in seen.items()}
            nets: dict[int, list[tuple[Any, float]]] = {k: [] for k in seen}
            for job, result in zip(jobs, backend.evaluate(jobs), strict=True):
                ticks += result.ticks
                if role not in result.goals:
                    continue
                entrant = job.player if role == "player" else job.defender
                assert entrant is not None and job.condition is not None
                scored, conceded, _ = result.goals[role]
                tally = tallies[entrant.key]
                tally.matches += 1
                tally.goals_for += scored
                tally.goals_against += conceded
                per = tally.conditions.setdefault(labels[job.condition], ConditionTally())
                per.matches += 1
                per.scored_in += scored > 0
                per.conceded_in += conceded > 0
                nets[entrant.key].append((job.condition, float(scored - conceded)))
                matches += 1
            order = list(seen)
            best = max(order, key=lambda k: (
                combine(nets[k], len(nets[k]), self.config.combine_trials)
                if nets[k] else -math.inf, order.index(k)))
            chosen[role] = seen[best]
            roles[role] = FinalRole(
                best, seen[best].generation,
                {"role": other, "key": chosen[other].key,
                 "generation": chosen[other].generation} if other in chosen else None,
                tuple(tallies[k] for k in order))
            self._keep_chosen(role, seen[best], roles[role].chosen_candidate)
        record = FinalSelection(rule.trials, roles, matches,
                                round(perf_counter() - started, 4), ticks)
        state.selected = record.to_json()
        atomic_write_text(self.run_dir / FINAL_FILE, json.dumps(state.selected, indent=1)
                          + "\n")
        self._emit("on_final", record)

    def _keep_chosen(self, role: str, entrant: Entrant, found: FinalCandidate) -> None:
        """Make the generation file of the chosen champion ``champions/ROLE.json``, with what
        the final selection found in its fitness record."""
        folder = self.run_dir / "champions"
        record = load_genome_file(folder / f"{role}-gen{entrant.generation:04d}.json")
        mine = {k: v for k, v in found.to_json().items() if k != "key"}
        fitness = {**record.fitness, "final_selection": mine}
        save_genome_file(dataclasses.replace(record, fitness=fitness), folder / f"{role}.json")

    def _expected_matches(self, role: str) -> int:
        """Matches a genome of ``role`` plays a generation (its fitness is on this scale)."""
        if not self.experiment.conditions:
            return self.config.trials
        return sum(c.trials for c in self.experiment.conditions
                   if getattr(c, role) == "evolved")

    def _entrants(self, role: str) -> list[Entrant]:
        population = self.populations[role]
        recurrent = self.config.roles[role].recurrent
        return [Entrant(role, key, NetworkSpec.from_genome(genome, population.config.genome_config,
                                                           recurrent), population.generation)
                for key, genome in sorted(population.genomes.items())]

    def _advance_curriculum(self, line: dict[str, Any]) -> None:
        stages, state = self.config.curriculum, self.state
        if not stages or state.stage >= len(stages) - 1:
            return
        stage = stages[state.stage]
        champion = RoleStats.from_json(line["roles"]["player"]).champion
        goals, matches = (champion.rejudged.goals_for, champion.rejudged.matches) \
            if champion.rejudged is not None else (champion.goals, champion.matches)
        rate = goals / matches if matches else 0.0
        played = line["generation"] + 1
        if (stage.until_generation is not None and played >= stage.until_generation) or \
                (stage.until_scoring_rate is not None and rate >= stage.until_scoring_rate):
            state.stage += 1
            line["curriculum_advanced_to"] = "+".join(stages[state.stage].modes)

    def _check_early_stop(self, line: dict[str, Any]) -> None:
        rule, state = self.config.early_stop, self.state
        best = RoleStats.from_json(line["roles"]["player"]).fitness.best
        if state.best_fitness is None or \
                best > state.best_fitness + rule.min_improvement * abs(state.best_fitness):
            state.best_fitness = best
            state.stale_generations = 0
        else:
            state.stale_generations += 1
        if rule.enabled and state.stale_generations >= rule.patience:
            state.stopped_early = True
            line["stopped_early"] = True

    # -- output ---------------------------------------------------------------------------

    def _save_champion(self, role: str, genome: Any, entrant: Entrant,
                       stats: dict[str, Any]) -> None:
        record = self.champion_record(role, genome, entrant, stats)
        folder = self.run_dir / "champions"
        save_genome_file(record, folder / f"{role}-gen{entrant.generation:04d}.json")
        save_genome_file(record, folder / f"{role}.json")

    def champion_record(self, role: str, genome: Any, entrant: Entrant,
                        stats: dict[str, Any]) -> GenomeRecord:
        champion = stats["champion"]
        return self.genome_record(role, genome, entrant, {
            "primary": champion["fitness"], "goals": champion["goals"],
            "matches": champion["matches"],
            **({"rejudged": champion["rejudged"]} if "rejudged" in champion else {})})

    def genome_record(self, role: str, genome: Any, entrant: Entrant, fitness: dict[str, Any],
                      provenance: dict[str, Any] | None = None) -> GenomeRecord:
        """A genome file's contents for one of this run's genomes (``entrant``: its network)."""
        role_config = self.config.roles[role]
        return GenomeRecord(
            role=role, robot=self.robots[role], world=self.experiment.world.id,
            encoder=role_config.encoder, outputs=role_config.outputs, network=entrant.network,
            genes=genome_genes(genome),
            neat_config=self.experiment.neat_configs[role].read_text(),
            fitness=fitness, generation=entrant.generation, seed=self.config.seed,
            provenance={"experiment": self.config.name, "run_dir": str(self.run_dir),
                        **(provenance or {})},
            camera=None if self.config.camera == CameraSpec() else self.config.camera)

    def _write_stats(self) -> None:
        text = "".join(json.dumps(line) + "\n" for line in self.state.stats)
        atomic_write_text(self.run_dir / STATS_FILE, text)

    def _snapshot(self) -> bytes:
        state = dataclasses.replace(self.state, populations={
            role: population.state() for role, population in self.populations.items()})
        return pickle.dumps({"generation": state.generation, "run": _plain_state(state)},
                            pickle.HIGHEST_PROTOCOL)

    def _checkpoint(self, snapshot: bytes, generation: int) -> None:
        path = save_checkpoint(self.run_dir / "checkpoints", generation, pickle.loads(snapshot),
                               self.config.checkpoint.keep)
        self._emit("on_checkpoint", path)

    def _emit(self, hook: str, *args: Any) -> None:
        for subscriber in self.subscribers:
            method = getattr(subscriber, hook, None)
            if method is not None:
                method(self, *args)


def _plain_state(state: RunState) -> dict[str, Any]:
    return {f.name: getattr(state, f.name) for f in dataclasses.fields(state)}


def _add_timings(total: dict[str, float], more: dict[str, float]) -> None:
    for key, seconds in more.items():
        total[key] = total.get(key, 0.0) + seconds


def _generation_of(snapshot: bytes) -> int:
    return int(pickle.loads(snapshot)["generation"])


def _copy_world(experiment: Experiment, world: str, spec: WorldSpec, run_dir: Path) -> str:
    """Copy the world the experiment names ``world`` (an id, or a file relative to the
    experiment) and loaded as ``spec`` into the run directory, as ``ID.toml``; the copy's
    name."""
    from neatsoccer.world.loading import find_world

    source = relative_path(experiment.source, world) if world.endswith(".toml") \
        else find_world(world)
    copy = run_dir / f"{spec.id}.toml"
    shutil.copyfile(source, copy)
    return copy.name
