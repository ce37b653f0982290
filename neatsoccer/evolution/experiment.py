"""The experiment config: one TOML file naming everything a run needs.

A file may extend another (``extends = "phase2"``) and list only what it changes; see
:mod:`neatsoccer.evolution.experiment_file`. Relative paths (the NEAT INIs) are relative to the
file that sets them. Unknown keys, wrong types and
impossible values are SpecErrors naming the file, the key and the value. What a run actually
used (every default written out, paths made absolute) is :meth:`ExperimentConfig.resolved`, which
is saved in the run directory and is what ``resume`` reads back.
"""

from __future__ import annotations

import configparser
import dataclasses
from dataclasses import dataclass
from dataclasses import field as dc_field
from pathlib import Path
from typing import Any, Literal

from neatsoccer.control.encoders import ENCODERS, make_encoder
from neatsoccer.control.goalie import GOALIE_MODES
from neatsoccer.control.neat_controller import DRIVES, OutputMap
from neatsoccer.control.resolve import resolve_controller
from neatsoccer.errors import NeatsoccerError, SpecError, missing
from neatsoccer.evolution.experiment_file import find_experiment, read_experiment
from neatsoccer.evolution.matches import COMBINE_TRIALS, PlannedCondition
from neatsoccer.evolution.neat_config import load_neat_config
from neatsoccer.evolution.start import StartError, load_start
from neatsoccer.fitness.registry import DEFAULT_MODULES, Fitness, fitness_from_config
from neatsoccer.strict_toml import FieldCheckError, load_dataclass, to_plain
from neatsoccer.vision.spec import CameraSpec
from neatsoccer.world.loading import load_world
from neatsoccer.world.spec import WorldSpec

EVOLVED_ROLES = ("player", "defender")
PairingScheme = Literal["champion", "hall_of_fame", "rotation"]
BackendKind = Literal["serial", "process", "ray"]


@dataclass(frozen=True)
class RoleConfig:
    """One evolved population: the robot it drives and how."""

    neat_config: str
    """Path of the NEAT INI for this population (relative to the experiment file)."""
    encoder: str = "paper7"
    """Input encoding: ``paper7`` (the study's seven inputs) or ``blobs``."""
    kick: bool = True
    """Whether the network has a third, kick output."""
    kick_threshold: float = 0.5
    """Kick when the kick output exceeds this (the study: 0.5)."""
    drive: str = "wheels"
    """How the first two outputs drive: ``wheels`` (left and right wheel commands, the
    study's) or ``steer`` (a turn and a speed; see
    :data:`~neatsoccer.control.neat_controller.DRIVES`)."""
    act_every: int = 1
    """The network acts every k-th control tick and stands still in between (the study's
    defender: 4)."""
    recurrent: bool = False
    """Build recurrent phenotypes (the INI's feed_forward must then be false)."""
    fitness: dict[str, Any] = dc_field(default_factory=dict)
    """``{module = ..., weights = {...}, settings = {...}}``; empty: the role's default."""
    start_from: str = ""
    """Start this population from another run's: a checkpoint manifest
    (``RUN/checkpoints/gen-NNNNN.json``) or a run directory (its newest checkpoint), or from a
    genome file (that genome and mutated copies of it), relative to the experiment file.
    Empty: a random population. See :mod:`neatsoccer.evolution.start`."""

    def __post_init__(self) -> None:
        if self.encoder not in ENCODERS:
            raise FieldCheckError("encoder", self.encoder,
                                  f"unknown encoder; valid: {', '.join(ENCODERS)}")
        if self.act_every < 1:
            raise FieldCheckError("act_every", self.act_every, "must be >= 1")
        if self.drive not in DRIVES:
            raise FieldCheckError("drive", self.drive, f"valid: {', '.join(DRIVES)}")

    @property
    def outputs(self) -> OutputMap:
        return OutputMap(kick=self.kick, kick_threshold=self.kick_threshold, drive=self.drive)


@dataclass(frozen=True)
class OpponentConfig:
    """A fixed controller for a robot role the experiment does not evolve (the defender, in a
    player-only experiment in a phase-2 world): a script or a saved genome."""

    controller: str
    """``chase``, ``striker``, ``stop``, a genome file (``.json``, relative to the experiment
    file) or ``package.module:Class``."""
    act_every: int = 1
    """It acts every k-th control tick (the shipped defender was evolved acting every 4th)."""

    def __post_init__(self) -> None:
        if self.act_every < 1:
            raise FieldCheckError("act_every", self.act_every, "must be >= 1")


@dataclass(frozen=True)
class PairingConfig:
    """Who plays whom. ``rotation``: player i meets defender (i + t) mod N in trial t, and one
    match scores both. ``champion``: each genome meets the other population's latest champion.
    ``hall_of_fame``: each match draws an opponent from the last ``hall_of_fame`` champions."""

    scheme: PairingScheme = "rotation"
    hall_of_fame: int = 5
    """How many past champions per role the hall of fame keeps."""

    def __post_init__(self) -> None:
        if self.hall_of_fame < 1:
            raise FieldCheckError("hall_of_fame", self.hall_of_fame, "must be >= 1")


@dataclass(frozen=True)
class BackendConfig:
    """Where matches are played. ``serial`` in this process; ``process`` a worker pool started
    once per run; ``ray`` a Ray cluster (``address`` empty: a local one). Every backend and
    worker count gives the same results, bit for bit."""

    kind: BackendKind = "serial"
    workers: int = 0
    """Worker processes or Ray actors; 0: one per CPU core."""
    address: str = ""
    """Ray only: the address of an existing cluster; empty starts a local one."""
    chunk_size: int = 0
    """Matches per task sent to a worker; 0: about four tasks per worker per generation."""

    def __post_init__(self) -> None:
        if self.workers < 0:
            raise FieldCheckError("workers", self.workers, "must be >= 0 (0: one per core)")
        if self.chunk_size < 0:
            raise FieldCheckError("chunk_size", self.chunk_size, "must be >= 0 (0: automatic)")


@dataclass(frozen=True)
class CheckpointConfig:
    every: int = 1
    """Write a checkpoint every this many generations (and on Ctrl-C, and at the end)."""
    keep: int = 3
    """Keep the newest this many checkpoints."""

    def __post_init__(self) -> None:
        if self.every < 1:
            raise FieldCheckError("every", self.every, "must be >= 1")
        if self.keep < 1:
            raise FieldCheckError("keep", self.keep, "must be >= 1")


@dataclass(frozen=True)
class EarlyStopConfig:
    """Stop when the fittest player's fitness has not improved on its best by at least
    ``min_improvement`` (a fraction of that best) for ``patience`` generations."""

    enabled: bool = False
    patience: int = 8
    min_improvement: float = 0.02

    def __post_init__(self) -> None:
        if self.patience < 1:
            raise FieldCheckError("patience", self.patience, "must be >= 1")
        if self.min_improvement < 0:
            raise FieldCheckError("min_improvement", self.min_improvement, "must be >= 0")


@dataclass(frozen=True)
class CurriculumStage:
    """One stage of a curriculum, played until a generation or a scoring rate: a goalie mode
    (``goalie``), or a mix of modes within each generation (``goalie_modes``, as the
    experiment's own ``goalie_modes``), one of the two."""

    goalie: str = ""
    goalie_modes: tuple[str, ...] = ()
    until_generation: int | None = None
    """Move on once this many generations have been played (counting from 0)."""
    until_scoring_rate: float | None = None
    """Move on once the player champion scored in at least this fraction of its matches."""

    def __post_init__(self) -> None:
        if self.goalie and self.goalie_modes:
            raise FieldCheckError("goalie_modes", list(self.goalie_modes),
                                  f"a stage takes goalie (here {self.goalie!r}) or "
                                  "goalie_modes, not both")
        if not self.goalie and not self.goalie_modes:
            raise FieldCheckError("goalie", missing(), "missing: a stage needs goalie (a mode) "
                                                       "or goalie_modes (a mix)")
        for key, modes in (("goalie", (self.goalie,) if self.goalie else ()),
                           ("goalie_modes", self.goalie_modes)):
            for mode in modes:
                if mode not in GOALIE_MODES:
                    raise FieldCheckError(key, mode, "unknown goalie mode; valid: "
                                                     f"{', '.join(GOALIE_MODES)}")
        if self.until_scoring_rate is not None and not 0 < self.until_scoring_rate <= 1:
            raise FieldCheckError("until_scoring_rate", self.until_scoring_rate,
                                  "must be in (0, 1]")

    @property
    def modes(self) -> tuple[str, ...]:
        """The goalie modes this stage's trials cycle through (trial t: ``modes[t % len]``)."""
        return (self.goalie,) if self.goalie else self.goalie_modes


@dataclass(frozen=True)
class ChampionConfig:
    """How each generation's champion is chosen.

    With ``trials = 0`` the champion is the fittest genome. Otherwise the ``candidates`` fittest
    genomes of each role play ``trials`` more matches each, on scenarios of their own (never the
    held-out ones), against the other role's fittest genome of the generation, and the champion
    is the candidate with the best goal difference over those matches (its fitness breaks
    ties). Selection still uses fitness alone; the champion is what is saved, exported, used as
    the opponent by the ``champion`` and ``hall_of_fame`` pairings, and read by a curriculum.
    Three trials per genome make the fittest genome largely the luckiest one; this re-judging
    is what keeps "champion" from meaning that.
    """

    candidates: int = 1
    trials: int = 0

    def __post_init__(self) -> None:
        if self.candidates < 1:
            raise FieldCheckError("candidates", self.candidates, "must be >= 1")
        if self.trials < 0:
            raise FieldCheckError("trials", self.trials, "must be >= 0")
        if self.candidates > 1 and self.trials == 0:
            raise FieldCheckError("candidates", self.candidates,
                                  "needs trials > 0 (with no re-judging matches the champion "
                                  "is simply the fittest genome)")


OPPONENT_KINDS = ("evolved", "champion", "hall_of_fame")
"""What a ``[[conditions]]`` entry may name for a role besides a controller: the role's own
population (``evolved``), or the other population's latest champion or one of its hall of
fame (for the other role's trials)."""


@dataclass(frozen=True)
class TrainingCondition:
    """One kind of trial in a generation (``[[conditions]]``): every genome of each evolved
    role that plays in it plays ``trials`` such matches a generation, on scenarios shared by
    the whole population (common random numbers).

    ``player`` and ``defender`` say who plays each role: ``evolved`` (the role's population;
    with both evolved, the rotation pairing, and one match scores both), ``champion`` or
    ``hall_of_fame`` (the other population's latest champion or a past one: an opponent for
    the evolved role's trials), or a controller name (``chase``, ``striker``, ``stop``, a
    genome file relative to the experiment, ``package.module:Class``): a fixed opponent. A
    world without a defender robot plays without one, whatever ``defender`` says."""

    world: str = ""
    """World id or file; empty: the experiment's ``world``."""
    goalie: str = ""
    """Goalie mode (static, track, active); empty: the world file's."""
    trials: int = 1
    """Matches per genome per generation in this condition."""
    player: str = "evolved"
    defender: str = "evolved"
    player_every: int = 1
    """A scripted player acts every k-th control tick."""
    defender_every: int = 1
    """A scripted defender acts every k-th control tick (the evolved defender's rate is its
    role's ``act_every``)."""
    label: str = ""
    """A name for statistics and progress lines; empty: made from world, goalie and
    opponents."""
    validate_world: str = ""
    """World id or file the final selection plays this condition in, with the same robots;
    empty: ``world``. Training can then vary what a world draws (its start regions) while
    the kept champions are chosen on the scenarios the benchmark judges."""

    def __post_init__(self) -> None:
        if self.trials < 1:
            raise FieldCheckError("trials", self.trials, "must be >= 1")
        for key in ("player_every", "defender_every"):
            if getattr(self, key) < 1:
                raise FieldCheckError(key, getattr(self, key), "must be >= 1")
        if self.goalie and self.goalie not in GOALIE_MODES:
            raise FieldCheckError("goalie", self.goalie,
                                  f"unknown goalie mode; valid: {', '.join(GOALIE_MODES)}")
        if self.player != "evolved" and self.defender != "evolved":
            raise FieldCheckError("player", self.player,
                                  f"with defender = {self.defender!r} no evolved role plays: "
                                  "one of player and defender must be 'evolved'")


@dataclass(frozen=True)
class FinalSelectionConfig:
    """The run's last stage: choose the champions to keep on validation scenarios.

    With ``trials`` > 0, once the last generation is played, the champions crowned in the last
    ``candidates`` generations (distinct genomes) of each role play ``trials`` matches per
    training condition on validation scenarios, the same for every candidate and never used by
    training, re-judging or the held-out benchmark. Defenders are judged first, against the
    last player champion where a condition has an evolved player; then the players, against
    the defender chosen. The candidate with the most net goals (``combine_trials`` rule) is
    kept as ``champions/ROLE.json`` (what ``--export`` copies), its validation record in
    ``final.json``. A generation's champion is the best of one generation on a few matches;
    this picks across generations on many."""

    candidates: int = 0
    trials: int = 0

    def __post_init__(self) -> None:
        if self.candidates < 0:
            raise FieldCheckError("candidates", self.candidates, "must be >= 0")
        if self.trials < 0:
            raise FieldCheckError("trials", self.trials, "must be >= 0")
        if (self.candidates > 0) != (self.trials > 0):
            raise FieldCheckError("candidates", self.candidates,
                                  f"candidates and trials (here {self.trials}) are both 0 "
                                  "(no final selection) or both > 0")


@dataclass(frozen=True)
class ExperimentConfig:
    """A whole experiment. The shipped default, ``phase2`` (``configs/phase2.toml``), co-evolves
    a player and a defender in the study's geometry over ``[[conditions]]``; ``study`` is the
    study's phase 2 as published."""

    name: str
    world: str
    """World id (``worlds/<id>.toml``) or path."""
    roles: dict[str, RoleConfig]
    """``player`` (required) and, for co-evolution, ``defender``."""
    seed: int = 1
    generations: int = 30
    trials: int = 3
    """Matches per genome per generation (each on its own scenario)."""
    ticks: int = 250
    """Control ticks per trial (0.1 s each: 25 s)."""
    stop_on_goal: bool = False
    """End a training trial at its first goal. Off by default: the study's trials lasted all
    their 250 steps, and the composite fitness is a per-tick sum with no goal term, so a trial
    cut short at a goal would cost the scorer the rest of its ticks."""
    goalie: str = "goalie"
    """Controller of the scripted goalie: ``goalie`` (the world file's mode) or
    ``goalie:static|track|active``. A curriculum or ``goalie_modes`` overrides the mode."""
    goalie_modes: tuple[str, ...] = ()
    """Goalie modes to mix within each generation: trial t of every genome (and of every
    champion re-judging) plays against ``goalie_modes[t % len]``. Empty: every trial uses the
    ``goalie`` setting. Not together with a curriculum."""
    more_worlds: tuple[str, ...] = ()
    """Worlds (ids or paths) mixed in with ``world`` within each generation: trial t of every
    genome (and of every champion re-judging) plays in the t mod n-th of ``[world,
    *more_worlds]``. A role whose robot a world lacks (the defender, in a phase-1 world) sits
    out that world's trials; the rest keep their robot, encoder and network. ``world`` must
    hold every evolved role's robot."""
    combine_trials: str = "sum"
    """How a genome's matches make its fitness, and how re-judging crowns a champion.
    ``sum``: the sum of the matches' fitness (the study's), and the most net goals.
    ``worst_condition``: the matches are grouped by condition, a (world, goalie mode) pair of
    the mix (``more_worlds``, ``goalie_modes`` or the curriculum stage's), and the fitness is
    ``trials`` times the lowest condition mean; re-judging crowns the most net goals per match
    in the candidate's worst condition. A player good against every goalie then outranks one
    that is better on average but fails one; with no mix there is one condition, and the two
    agree. ``condition_rank``: per condition (a ``[[conditions]]`` entry, or a pair as
    above), the genomes are ranked by their mean fitness there, and a genome's fitness is
    ``trials`` times its mean standing, weighted by its matches per condition
    (:func:`~neatsoccer.evolution.matches.rank_by_condition`); re-judging crowns as ``sum``."""
    opponents: dict[str, OpponentConfig] = dc_field(default_factory=dict)
    """Fixed controllers for robot roles not evolved here (``[opponents.defender]``). A robot
    with neither an evolved role nor an opponent stands still (the goalie has ``goalie``)."""
    camera: CameraSpec = dc_field(default_factory=CameraSpec)
    pairing: PairingConfig = dc_field(default_factory=PairingConfig)
    backend: BackendConfig = dc_field(default_factory=BackendConfig)
    checkpoint: CheckpointConfig = dc_field(default_factory=CheckpointConfig)
    early_stop: EarlyStopConfig = dc_field(default_factory=EarlyStopConfig)
    curriculum: tuple[CurriculumStage, ...] = ()
    champion: ChampionConfig = dc_field(default_factory=ChampionConfig)
    conditions: tuple[TrainingCondition, ...] = ()
    """The kinds of trial each generation plays (``[[conditions]]``), each with its world,
    goalie mode, opponents and trials per genome; see :class:`TrainingCondition`. Empty: every
    genome plays ``trials`` matches in ``world`` (mixed with ``more_worlds`` and
    ``goalie_modes``) against the other population or ``opponents``. With conditions,
    ``trials`` must be their total and ``more_worlds``, ``goalie_modes``, ``curriculum`` and
    ``opponents`` are not used."""
    final: FinalSelectionConfig = dc_field(default_factory=FinalSelectionConfig)
    description: str = ""

    def __post_init__(self) -> None:
        check_experiment_bounds(self)
        for key in ("generations", "trials", "ticks"):
            if getattr(self, key) < 1:
                raise FieldCheckError(key, getattr(self, key), "must be >= 1")
        if self.seed < 0:
            raise FieldCheckError("seed", self.seed, "must be >= 0")
        if "player" not in self.roles:
            raise FieldCheckError("roles", sorted(self.roles), "must have a [roles.player] table")
        for role in self.roles:
            if role not in EVOLVED_ROLES:
                raise FieldCheckError(f"roles.{role}", role,
                                      f"unknown role; evolved roles: {', '.join(EVOLVED_ROLES)}")
        for role in self.opponents:
            if role not in EVOLVED_ROLES or role in self.roles:
                raise FieldCheckError(f"opponents.{role}", role,
                                      "an opponent is for a role not evolved here: "
                                      + ", ".join(r for r in EVOLVED_ROLES
                                                  if r not in self.roles))
        if self.goalie != "goalie" and self.goalie.removeprefix("goalie:") not in GOALIE_MODES:
            raise FieldCheckError("goalie", self.goalie,
                                  "must be 'goalie' or goalie:" + "|".join(GOALIE_MODES))
        for mode in self.goalie_modes:
            if mode not in GOALIE_MODES:
                raise FieldCheckError("goalie_modes", mode,
                                      f"unknown goalie mode; valid: {', '.join(GOALIE_MODES)}")
        if len(self.goalie_modes) > self.trials:
            raise FieldCheckError("goalie_modes", list(self.goalie_modes),
                                  f"more modes than trials ({self.trials}): some would never "
                                  "be played")
        if self.goalie_modes and self.curriculum:
            raise FieldCheckError("goalie_modes", list(self.goalie_modes),
                                  "cannot be combined with a [[curriculum]]")
        for i, stage in enumerate(self.curriculum):
            if len(stage.goalie_modes) > self.trials:
                raise FieldCheckError(f"curriculum[{i}].goalie_modes", list(stage.goalie_modes),
                                      f"more modes than trials ({self.trials}): some would "
                                      "never be played")
        if self.combine_trials not in COMBINE_TRIALS:
            raise FieldCheckError("combine_trials", self.combine_trials,
                                  f"must be one of {', '.join(COMBINE_TRIALS)}")
        if len(self.more_worlds) + 1 > self.trials:
            raise FieldCheckError("more_worlds", list(self.more_worlds),
                                  f"more worlds than trials ({self.trials}): some would never "
                                  "be played")
        if self.conditions:
            for key in ("more_worlds", "goalie_modes", "curriculum", "opponents"):
                if getattr(self, key):
                    raise FieldCheckError(key, to_plain(getattr(self, key)),
                                          "cannot be combined with [[conditions]] (each "
                                          "condition names its world, goalie and opponents)")
            total = sum(c.trials for c in self.conditions)
            if self.trials != total:
                raise FieldCheckError("trials", self.trials,
                                      f"must be the conditions' total trials ({total})")
        if self.final.trials and not self.conditions:
            raise FieldCheckError("final", to_plain(self.final),
                                  "a final selection plays the [[conditions]]; list them")
        if self.pairing.scheme == "rotation" and "defender" not in self.roles:
            object.__setattr__(self, "pairing",
                               dataclasses.replace(self.pairing, scheme="champion"))

    @property
    def evolved(self) -> tuple[str, ...]:
        """The evolved roles, player first."""
        return tuple(r for r in EVOLVED_ROLES if r in self.roles)

    def resolved(self) -> dict[str, Any]:
        return to_plain(self)


EXPERIMENT_BOUNDS = {
    "generations": (100_000, "a run of more is taken for a typo (the study's: 30)"),
    "trials": (1000, "matches per genome per generation (the study's: 3)"),
    "ticks": (100_000, "control ticks per trial, 10,000 s at 0.1 s (the study's: 250)"),
}
"""Key -> (the largest value, why): counts past these would run for weeks, not fail."""


def check_experiment_bounds(config: ExperimentConfig) -> None:
    """The run's name makes its run directory (``runs/NAME-seedS``) and its exported files,
    so it must be a plain file name; counts have the upper bounds of EXPERIMENT_BOUNDS."""
    name = config.name
    if not name or name.startswith(".") or \
            not all(c.isascii() and (c.isalnum() or c in "_-.") for c in name):
        raise FieldCheckError("name", name, "must be a plain name of letters, digits, '_', '-' "
                              "and '.', not starting with '.' (it names the run directory, "
                              "runs/NAME-seedS, which must not leave runs/)")
    for key, (most, reason) in EXPERIMENT_BOUNDS.items():
        if getattr(config, key) > most:
            raise FieldCheckError(key, getattr(config, key), f"must be <= {most:,}: {reason}")


@dataclass(frozen=True)
class Experiment:
    """A loaded, cross-checked experiment: the config plus what it refers to."""

    config: ExperimentConfig
    source: Path
    world: WorldSpec
    neat_configs: dict[str, Path]
    """Role -> absolute path of its NEAT INI."""
    fitness: dict[str, Fitness]
    """Role -> its fitness module with weights resolved (the role's default module if the
    config names none)."""
    more_worlds: tuple[WorldSpec, ...] = ()
    """The config's ``more_worlds``, loaded."""
    opponents: dict[str, str] = dc_field(default_factory=dict)
    """Role -> its opponent's controller name, a genome file's path made absolute."""
    start_states: dict[str, dict[str, Any]] = dc_field(default_factory=dict)
    """Role -> the population state its ``start_from`` checkpoint holds (roles that start
    from a random population are absent)."""
    conditions: tuple[PlannedCondition, ...] = ()
    """The config's ``[[conditions]]``, resolved: world indices into ``(world,
    *more_worlds)`` (with conditions, ``more_worlds`` holds their worlds), goalie modes, and
    controller names with genome files made absolute."""
    condition_labels: tuple[str, ...] = ()
    validation_conditions: tuple[PlannedCondition, ...] = ()
    """The conditions as the final selection plays them: ``conditions`` with each
    ``validate_world`` in place of its world."""


NEAT_SECTIONS = ("NEAT", "DefaultGenome", "DefaultSpeciesSet", "DefaultStagnation",
                 "DefaultReproduction")


def load_experiment(path: str | Path) -> Experiment:
    """Read an experiment TOML (or a run directory's ``experiment.json``) and check it
    against its world and NEAT INIs. ``path`` may also be an experiment's name (``phase2``),
    looked up in the search path (see
    :func:`~neatsoccer.evolution.experiment_file.find_experiment`)."""
    path = find_experiment(path)
    data, origins = read_experiment(path)
    try:
        config = load_dataclass(ExperimentConfig, data, path)
    except SpecError as exc:  # name the file of the chain that set the key
        raise origins.blame(exc) from None
    world = _load_world(path, "world", config.world)
    more_worlds = tuple(_load_world(path, f"more_worlds[{i}]", name)
                        for i, name in enumerate(config.more_worlds))
    planned: tuple[PlannedCondition, ...] = ()
    labels: tuple[str, ...] = ()
    validation: tuple[PlannedCondition, ...] = ()
    if config.conditions:
        planned, more_worlds, labels, validation = _plan_conditions(path, config, world)
    neat_configs, fitness, start_states = {}, {}, {}
    for role in config.evolved:
        role_config = config.roles[role]
        key = f"roles.{role}"
        robots = [r for r in world.robots if r.role == role]
        if not robots:
            raise SpecError(path, key, role, f"world {world.id} has no {role} robot")
        ini = relative_path(path, role_config.neat_config)
        neat_configs[role] = ini
        num_inputs = _num_inputs(world, role, role_config)
        check_neat_ini(ini, num_inputs, role_config.outputs.num_outputs,
                       role_config.recurrent, f"{key}.neat_config", path)
        for i, other in enumerate(more_worlds):
            found = [r for r in other.robots if r.role == role]
            if role == "player" and not found:
                raise SpecError(path, f"more_worlds[{i}]", config.more_worlds[i],
                                f"world {other.id} has no player robot")
            other_inputs = _num_inputs(other, role, role_config) if found else num_inputs
            if other_inputs != num_inputs:
                raise SpecError(path, f"more_worlds[{i}]", config.more_worlds[i],
                                f"the {role}'s {role_config.encoder!r} encoder gives "
                                f"{other_inputs} inputs in world {other.id} and {num_inputs} "
                                f"in {world.id}")
        fitness[role] = fitness_from_config(
            role_config.fitness or {"module": DEFAULT_MODULES[role]}, path, f"{key}.fitness")
        if role_config.start_from:
            start = relative_path(path, role_config.start_from)
            start_states[role] = _load_start(start, world, role, role_config, ini, path,
                                             f"{key}.start_from", role_config.start_from)
    opponents = {role: _check_opponent(path, role, opponent.controller, (world, *more_worlds))
                 for role, opponent in config.opponents.items()}
    return Experiment(config=config, source=path, world=world, neat_configs=neat_configs,
                      fitness=fitness, more_worlds=more_worlds, opponents=opponents,
                      start_states=start_states, conditions=planned, condition_labels=labels,
                      validation_conditions=validation)


def _plan_conditions(path: Path, config: ExperimentConfig, world: WorldSpec
                     ) -> tuple[tuple[PlannedCondition, ...], tuple[WorldSpec, ...],
                                tuple[str, ...], tuple[PlannedCondition, ...]]:
    """The ``[[conditions]]`` resolved against their worlds: each condition's world index in
    ``(world, *more)``, the extra worlds ``more`` in order of first use, labels, and the
    conditions as the final selection plays them (``validate_world`` in place)."""
    names: list[str] = []
    specs: list[WorldSpec] = [world]
    planned, labels, validation = [], [], []

    def world_index(name: str, key: str) -> int:
        if name == config.world:
            return 0
        if name not in names:
            specs.append(_load_world(path, key, name))
            names.append(name)
        return names.index(name) + 1

    for i, condition in enumerate(config.conditions):
        key = f"conditions[{i}]"
        name = condition.world or config.world
        index = world_index(name, f"{key}.world")
        spec = specs[index]
        roles: dict[str, str] = {}
        for role in ("player", "defender"):
            value = getattr(condition, role)
            present = any(r.role == role for r in spec.robots)
            if not present:
                if role == "player":
                    raise SpecError(path, f"{key}.world", name,
                                    f"world {spec.id} has no player robot")
                roles[role] = "absent"
            elif value == "evolved" and role not in config.roles:
                raise SpecError(path, f"{key}.{role}", value,
                                f"the {role} is not evolved in this experiment; name its "
                                "controller (chase, striker, stop, a genome file, "
                                "package.module:Class)")
            elif value in OPPONENT_KINDS:
                if value != "evolved" and role not in config.roles:
                    raise SpecError(path, f"{key}.{role}", value,
                                    f"the {role} is not evolved here, so it has no champions")
                roles[role] = value
            else:
                roles[role] = _check_opponent(path, role, value, (spec,),
                                              f"{key}.{role}")
        if not any(roles[r] == "evolved" for r in config.roles):
            raise SpecError(path, key, to_plain(condition),
                            f"no evolved role plays in world {spec.id}")
        goalie = condition.goalie or None
        planned.append(PlannedCondition(index, goalie, condition.trials, roles["player"],
                                        roles["defender"], condition.player_every,
                                        condition.defender_every))
        labels.append(condition.label or _condition_label(spec, goalie, roles))
        validation.append(planned[-1])
        if condition.validate_world:
            there = world_index(condition.validate_world, f"{key}.validate_world")
            robots = {r.name: r.role for r in specs[there].robots}
            if robots != {r.name: r.role for r in spec.robots}:
                raise SpecError(path, f"{key}.validate_world", condition.validate_world,
                                f"its robots ({', '.join(robots)}) are not those of world "
                                f"{spec.id}")
            validation[-1] = dataclasses.replace(planned[-1], world=there)
    return tuple(planned), tuple(specs[1:]), tuple(labels), tuple(validation)


def _condition_label(spec: WorldSpec, goalie: str | None, roles: dict[str, str]) -> str:
    """``phase2_wall_v1 active player=evolved defender=chase``, short names for files."""
    parts = [spec.id, goalie or spec.goalie_mode or "-"]
    for role, value in roles.items():
        if value != "absent":
            shown = Path(value).stem if value.endswith(".json") else value
            parts.append(f"{role}={shown}")
    return " ".join(parts)


def _check_opponent(path: Path, role: str, name: str, worlds: tuple[WorldSpec, ...],
                    key: str = "") -> str:
    """The opponent's controller name (a genome file's path made absolute), built once in
    every world with a robot of its role to check it."""
    key = key or f"opponents.{role}.controller"
    resolved = str(relative_path(path, name)) if name.endswith(".json") else name
    found = [(spec, r.name) for spec in worlds for r in spec.robots if r.role == role]
    if not found:
        raise SpecError(path, f"opponents.{role}", role,
                        f"no world of the experiment has a {role} robot")
    for spec, robot in found:
        try:
            resolve_controller(resolved, spec, robot, key)
        except NeatsoccerError as exc:
            reason = exc.expected if isinstance(exc, SpecError) else str(exc)
            raise SpecError(path, key, name, f"not a controller for the {role} in world "
                            f"{spec.id}: {reason}") from None
    return resolved


def _load_world(path: Path, key: str, name: str) -> WorldSpec:
    """The world an experiment names at ``key`` (an id, or a file relative to it)."""
    try:
        return load_world(name if not name.endswith(".toml") else relative_path(path, name))
    except SpecError as exc:
        raise SpecError(path, key, name, f"cannot load the world ({exc})") from None


def _load_start(start: Path, world: WorldSpec, role: str, role_config: RoleConfig, ini: Path,
                source: str | Path, key: str, shown: str) -> dict[str, Any]:
    """A role's start population, or a SpecError naming ``source``, ``key`` and ``shown``.
    A population evolved with an encoder that the role's extends is accepted (see
    :func:`~neatsoccer.evolution.start.load_start`)."""
    robot = next(r for r in world.robots if r.role == role).name
    mine = make_encoder(role_config.encoder, world, robot).input_names

    def extends(other: str) -> bool:
        try:
            theirs = make_encoder(other, world, robot).input_names
        except NeatsoccerError:
            return False
        return len(mine) > len(theirs) and mine[:len(theirs)] == theirs

    try:
        return load_start(start, role, role_config.encoder, role_config.kick,
                          role_config.recurrent, len(mine), role_config.outputs.num_outputs,
                          extends, ini, role_config.drive)
    except StartError as exc:
        raise SpecError(source, key, shown, f"cannot start the {role}s from it: {exc}") from None


def relative_path(base: Path, target: str) -> Path:
    """``target`` as given if absolute, else relative to the folder of the file ``base``."""
    candidate = Path(target)
    return candidate if candidate.is_absolute() else (base.parent / candidate).resolve()


def _genome_keys() -> set[str]:
    """Every key neat-python 2.0.0's DefaultGenome reads (it accepts unknown ones silently)."""
    import neat

    keys = {"num_inputs", "num_outputs", "num_hidden", "feed_forward",
            "compatibility_disjoint_coefficient", "compatibility_weight_coefficient",
            "conn_add_prob", "conn_delete_prob", "node_add_prob", "node_delete_prob",
            "single_structural_mutation", "structural_mutation_surer", "initial_connection"}
    for gene in (neat.genes.DefaultNodeGene, neat.genes.DefaultConnectionGene):
        keys.update(p.name for p in gene.get_config_params())
    return keys


def check_neat_ini(path: Path, num_inputs: int, num_outputs: int, recurrent: bool, key: str,
                   source: Path) -> None:
    """Validate a NEAT INI ourselves: sections, unknown ``[DefaultGenome]`` keys (neat-python
    accepts them silently), and input/output counts that match the encoder and the role."""
    parser = configparser.ConfigParser()
    try:
        with path.open(encoding="utf-8") as handle:
            parser.read_file(handle)
    except FileNotFoundError:
        raise SpecError(source, key, str(path), "no such NEAT config file") from None
    except IsADirectoryError:
        raise SpecError(source, key, str(path), "is a directory, not a NEAT config file") \
            from None
    except OSError as exc:
        raise SpecError(source, key, str(path), f"cannot read the NEAT config file "
                        f"({exc.strerror or exc})") from None
    except UnicodeDecodeError:
        raise SpecError(path, "", missing(), "not a NEAT INI (not UTF-8 text)") from None
    except configparser.MissingSectionHeaderError as exc:
        raise SpecError(path, "", missing(), f"not a NEAT INI: line {exc.lineno} comes before "
                        "any [section] header") from None
    except configparser.Error as exc:
        reason = " ".join(str(exc).split())  # configparser's messages span lines
        raise SpecError(path, "", missing(), f"not a valid NEAT INI ({reason})") from None
    for section in NEAT_SECTIONS:
        if not parser.has_section(section):
            raise SpecError(path, f"[{section}]", missing(), "section is missing")
    check_neat_counts(parser, path)
    genome = parser["DefaultGenome"]
    valid = _genome_keys()
    for name in genome:
        if name not in valid:
            raise SpecError(path, f"DefaultGenome.{name}", genome[name],
                            "unknown key (neat-python would ignore it silently)")
    for name, want in (("num_inputs", num_inputs), ("num_outputs", num_outputs)):
        try:
            got = genome.getint(name)
        except (ValueError, TypeError):
            raise SpecError(path, f"DefaultGenome.{name}", genome.get(name),
                            "must be a whole number") from None
        if got != want:
            raise SpecError(path, f"DefaultGenome.{name}", got,
                            f"must be {want} for this role and encoder")
    try:
        feed_forward = genome.getboolean("feed_forward")
    except ValueError:
        raise SpecError(path, "DefaultGenome.feed_forward", genome.get("feed_forward"),
                        "must be true or false") from None
    if feed_forward == recurrent:
        raise SpecError(path, "DefaultGenome.feed_forward", feed_forward,
                        "must be false for a recurrent role and true otherwise")
    try:
        load_neat_config(path)
    except Exception as exc:  # neat's own checks: missing keys, bad values
        reason = " ".join(str(exc).split())
        raise SpecError(path, "", missing(), f"neat-python rejects it: {reason}") from None


MAX_POP_SIZE = 5000
"""Genomes per population. The study's is 30; 5,000 genomes x 3 trials x 250 ticks are
3.75 million control ticks (hours) a generation, and neat-python holds every genome in
memory, so a larger figure is taken for a typo rather than allocated."""
MAX_NUM_HIDDEN = 1000
"""Hidden nodes a genome starts with (the shipped INIs: 0); fully connected, more would
give millions of links per genome."""


def _ini_int(parser: configparser.ConfigParser, path: Path, section: str, name: str,
             default: int | None = None) -> int:
    text = parser.get(section, name, fallback=None)
    if text is None:
        if default is not None:
            return default
        raise SpecError(path, f"{section}.{name}", missing(), "required key is missing")
    try:
        return int(text)
    except ValueError:
        raise SpecError(path, f"{section}.{name}", text, "must be a whole number") from None


def check_neat_counts(parser: configparser.ConfigParser, path: Path) -> None:
    """Counts neat-python takes on trust: ``pop_size`` (0 or less leaves a population with
    no genome; 1e9 allocates until memory runs out; fewer than ``min_species_size`` or
    ``elitism`` cannot reproduce), ``num_hidden``, ``elitism`` and ``min_species_size``."""
    pop_size = _ini_int(parser, path, "NEAT", "pop_size")
    elitism = _ini_int(parser, path, "DefaultReproduction", "elitism", 0)
    min_species = _ini_int(parser, path, "DefaultReproduction", "min_species_size", 1)
    for name, value in (("elitism", elitism), ("min_species_size", min_species)):
        if value < (0 if name == "elitism" else 1):
            raise SpecError(path, f"DefaultReproduction.{name}", value,
                            f"must be >= {0 if name == 'elitism' else 1}")
    least = max(min_species, elitism, 1)
    if pop_size < least:
        raise SpecError(path, "NEAT.pop_size", pop_size,
                        f"must be >= {least}: a species needs max(min_species_size "
                        f"{min_species}, elitism {elitism}) members to reproduce")
    if pop_size > MAX_POP_SIZE:
        raise SpecError(path, "NEAT.pop_size", pop_size,
                        f"must be <= {MAX_POP_SIZE:,}: the study's is 30, and {MAX_POP_SIZE:,} "
                        "genomes already take hours a generation")
    hidden = _ini_int(parser, path, "DefaultGenome", "num_hidden", 0)
    if not 0 <= hidden <= MAX_NUM_HIDDEN:
        raise SpecError(path, "DefaultGenome.num_hidden", hidden,
                        f"must be from 0 to {MAX_NUM_HIDDEN:,} (the shipped INIs: 0)")


def with_overrides(experiment: Experiment, **overrides: Any) -> Experiment:
    """The experiment with command-line overrides applied (None means keep); re-validated.

    Keys: ``generations``, ``seed``, ``ticks``, ``trials``, ``backend``, ``workers``,
    ``address``, ``camera_mode``, and ``player_from`` / ``defender_from`` (a start path, see
    ``RoleConfig.start_from``, relative to the working directory).
    """
    config = experiment.config
    top = {k: overrides[k] for k in ("generations", "seed", "ticks", "trials")
           if overrides.get(k) is not None}
    backend = {key: overrides[name] for name, key in (("backend", "kind"), ("workers", "workers"),
                                                      ("address", "address"))
               if overrides.get(name) is not None}
    try:
        if backend:
            top["backend"] = dataclasses.replace(config.backend, **backend)
        if overrides.get("camera_mode") is not None:
            top["camera"] = dataclasses.replace(config.camera, mode=overrides["camera_mode"])
        config = dataclasses.replace(config, **top)
    except FieldCheckError as exc:
        raise SpecError("command line", exc.key, exc.value, exc.expected) from None
    roles, start_states = dict(config.roles), dict(experiment.start_states)
    for role in EVOLVED_ROLES:
        start = overrides.get(f"{role}_from")
        if start is None:
            continue
        if role not in roles:
            raise SpecError("command line", f"--{role}-from", start,
                            f"experiment {config.name!r} evolves no {role}")
        roles[role] = dataclasses.replace(roles[role], start_from=str(Path(start).resolve()))
        start_states[role] = _load_start(Path(start), experiment.world, role, roles[role],
                                         experiment.neat_configs[role], "command line",
                                         f"--{role}-from", start)
    config = dataclasses.replace(config, roles=roles)
    return dataclasses.replace(experiment, config=config, start_states=start_states)


def _num_inputs(world: WorldSpec, role: str, role_config: RoleConfig) -> int:
    """How many inputs the role's encoder gives its networks in ``world``."""
    robot = next(r for r in world.robots if r.role == role)
    return len(make_encoder(role_config.encoder, world, robot.name).input_names)
