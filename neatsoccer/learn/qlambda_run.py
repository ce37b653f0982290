"""A Q(lambda) training run on disk, and held-out games of a learned policy.

A run directory holds ``run.json`` (world, team, opponent, seed, the learner's settings: fixed
when the run starts), ``checkpoint.json`` (episodes done, the Q table, the learning curve:
one record an episode, with its control ticks; the wall seconds of training so far, over
every session; written atomically every ``checkpoint_every`` episodes and at the end) and
``policy.json`` (the policy file of the last checkpoint). Resuming reads the checkpoint
and plays on from the next episode: since an episode depends only on the table it starts with,
the seed and its index, N episodes straight and N/2 then a resume to N give the same table bit
for bit (Python writes floats as their shortest repr, which reads back exactly).
"""

from __future__ import annotations

import json
import math
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from neatsoccer.atomic import atomic_write_text
from neatsoccer.control.qpolicy import QPolicy, save_policy_file
from neatsoccer.control.resolve import resolve_controller
from neatsoccer.errors import NeatsoccerError, SpecError
from neatsoccer.evaluation.benchmark import HELD_OUT
from neatsoccer.evaluation.score_rate import score_rate
from neatsoccer.evaluation.wilson import wilson_interval
from neatsoccer.learn.qlambda import (
    EpisodeResult,
    QLambdaSettings,
    QLambdaTrainer,
    learning_team,
    opponents_playing,
)
from neatsoccer.sim.trial import TrialOptions, run_trial
from neatsoccer.world.loading import load_world

RUN_FORMAT = "neatsoccer-qlambda-run"
EVALUATION = 0x5145_5641  # tags held-out games of a policy: (HELD_OUT, EVALUATION, seed, i)


@dataclass(frozen=True)
class RunSettings:
    """What a run is fixed to when it starts."""

    world: str
    opponent: str = "stop"
    team: str = "left"
    seed: int = 0
    learner: QLambdaSettings = QLambdaSettings()

    def to_json(self) -> dict[str, Any]:
        return {"format": RUN_FORMAT, "version": 1, "world": self.world,
                "opponent": self.opponent, "team": self.team, "seed": self.seed,
                "learner": asdict(self.learner)}

    @classmethod
    def from_json(cls, data: dict[str, Any], source: str) -> RunSettings:
        if data.get("format") != RUN_FORMAT:
            raise SpecError(source, "format", data.get("format"),
                            f"not a Q(lambda) run (expected {RUN_FORMAT!r})")
        return cls(world=data["world"], opponent=data["opponent"], team=data["team"],
                   seed=int(data["seed"]),
                   learner=QLambdaSettings.from_json(data["learner"]))


def _flat(settings: RunSettings) -> dict[str, Any]:
    """A run's settings by name, the learner's among them (``learner.ticks``)."""
    plain = settings.to_json()
    learner = plain.pop("learner")
    return {**plain, **{f"learner.{name}": value for name, value in learner.items()}}


def _read_json(path: Path) -> dict[str, Any]:
    try:
        return json.loads(path.read_text())
    except (OSError, ValueError) as exc:
        raise SpecError(str(path), "", "unreadable", f"damaged run file ({exc})") from None


def train(run_dir: str | Path, episodes: int, settings: RunSettings | None = None,
          resume: bool = False, checkpoint_every: int = 10,
          progress: Callable[[str], None] | None = None) -> QPolicy:
    """Train to ``episodes`` episodes in all in ``run_dir`` and return the policy.

    A new run needs ``settings``; ``resume`` continues the run in ``run_dir`` with its own
    settings (``settings``, if given, must match them). A run directory that holds a run is
    an error without ``resume``, as is ``resume`` without one."""
    run_dir = Path(run_dir)
    run_file, checkpoint_file = run_dir / "run.json", run_dir / "checkpoint.json"
    if resume:
        if not run_file.is_file():
            raise SpecError(str(run_dir), "--resume", str(run_dir), "holds no Q(lambda) run")
        stored = RunSettings.from_json(_read_json(run_file), str(run_file))
        if settings is not None and settings != stored:
            given, kept = _flat(settings), _flat(stored)
            name = next(name for name in kept if given[name] != kept[name])
            raise SpecError(str(run_file), name, given[name],
                            f"the run was started with {kept[name]!r}")
        settings = stored
    else:
        if run_file.exists():
            raise SpecError(str(run_dir), "--run-dir", str(run_dir),
                            "already holds a run; give --resume to continue it")
        if settings is None:
            raise ValueError("a new run needs settings")
    spec = load_world(settings.world)
    table, curve, done, spent = None, [], 0, 0.0
    if resume and checkpoint_file.is_file():
        checkpoint = _read_json(checkpoint_file)
        table = np.array(checkpoint["table"], dtype=float)
        curve, done = checkpoint["curve"], int(checkpoint["episodes"])
        spent = float(checkpoint.get("wall_time_s", 0.0))  # older runs did not record it
    trainer = QLambdaTrainer(spec, settings.opponent, settings.team, settings.seed,
                             settings.learner, table)
    if not resume:
        try:
            run_dir.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise NeatsoccerError(f"--run-dir {run_dir}: cannot create it "
                                  f"({exc.strerror})") from None
        atomic_write_text(run_file, json.dumps(settings.to_json(), indent=1) + "\n")
    say = progress or (lambda line: None)
    started = time.perf_counter()
    for episode in range(done, episodes):
        result = trainer.play_episode(episode)
        curve.append(asdict(result))
        finished = episode + 1
        if finished % checkpoint_every == 0 or finished == episodes:
            _checkpoint(run_dir, trainer, finished, curve,
                        spent + time.perf_counter() - started)
            recent = [EpisodeResult(**r).score_rate for r in curve[-checkpoint_every:]]
            say(f"episode {finished}/{episodes}: score-rate {math.fsum(recent) / len(recent):+.2f}"
                f" over the last {len(recent)}, epsilon {result.epsilon:.3f}, "
                f"{time.perf_counter() - started:.1f} s")
    if done >= episodes:
        say(f"the run has {done} episodes already; nothing to train")
        if not (run_dir / "policy.json").is_file():
            _checkpoint(run_dir, trainer, done, curve, spent)
    return trainer.policy(max(done, episodes))


def _checkpoint(run_dir: Path, trainer: QLambdaTrainer, episodes: int,
                curve: list[dict[str, Any]], wall_time_s: float) -> None:
    # the policy first: a checkpoint never names more episodes than the policy beside it
    save_policy_file(trainer.policy(episodes), run_dir / "policy.json")
    atomic_write_text(run_dir / "checkpoint.json", json.dumps(
        {"episodes": episodes, "table": trainer.learner.table.tolist(), "curve": curve,
         "wall_time_s": round(wall_time_s, 4)}) + "\n")


@dataclass(frozen=True)
class TrainingCost:
    """What a run's training took, as its checkpoint records it."""

    episodes: int
    ticks: int
    """Control ticks played in training, over all episodes."""
    wall_time_s: float | None
    """Wall seconds of training over every session (None: the run predates the record)."""


def training_cost(run_dir: str | Path) -> TrainingCost:
    """The episodes, simulated control ticks and wall seconds a run's training took."""
    checkpoint = _read_json(Path(run_dir) / "checkpoint.json")
    ticks = sum(EpisodeResult(**r).ticks for r in checkpoint["curve"])
    return TrainingCost(int(checkpoint["episodes"]), ticks, checkpoint.get("wall_time_s"))


def learning_curve(run_dir: str | Path, block: int = 10) -> list[tuple[int, float]]:
    """(episodes, mean score-rate of the block ending there) for each ``block`` training
    episodes of a run (exploration on, as trained)."""
    curve = _read_json(Path(run_dir) / "checkpoint.json")["curve"]
    rates = [EpisodeResult(**r).score_rate for r in curve]
    return [(end, math.fsum(rates[end - block:end]) / block)
            for end in range(block, len(rates) + 1, block)]


@dataclass(frozen=True)
class GamesResult:
    """Held-out games of one team against an opponent."""

    games: int
    won: int
    lost: int
    score_rate: float

    @property
    def win_interval(self) -> tuple[float, float]:
        """Wilson 95% interval of the share of games won."""
        return wilson_interval(self.won, self.games)


def play_games(player: str, world: str, opponent: str, games: int = 200, seed: int = 0,
               team: str = "left", ticks: int = 250) -> GamesResult:
    """``games`` held-out games (scenarios ``(HELD_OUT, EVALUATION, seed, i)``, never a
    training one) of ``player`` (a policy file or any controller name) for every field player
    of ``team`` against ``opponent`` for the other team's, goalies scripted. A game ends at
    the first goal or after ``ticks`` control ticks."""
    spec = load_world(world)
    learners = learning_team(spec, team)
    names = {**opponents_playing(spec, team, opponent), **dict.fromkeys(learners, player)}
    options = TrialOptions(ticks=ticks)
    won = lost = 0
    rates = []
    # made once (a policy file is read once); run_trial resets each at every game's start
    controllers = {n: resolve_controller(c, spec, n, "--player" if n in learners
                                         else "--opponent") for n, c in names.items()}
    for i in range(games):
        trace = run_trial(spec, (HELD_OUT, EVALUATION, seed, i), controllers, None, options)
        goals = [e for e in trace.events if e.kind == "goal"]
        own = sum(1 for g in goals if g.scoring_team == team)
        other = len(goals) - own
        won += own > other
        lost += other > own
        rates.append(score_rate(own, other))
    return GamesResult(games, won, lost, math.fsum(rates) / games)
