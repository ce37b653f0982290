"""The CIAO tournament (Cliff and Miller's "current individual vs ancestral opponents"): each
generation's player champion against every earlier (and the same) generation's defender
champion, on held-out scenarios. Rising rows mean the player keeps beating old defenders."""

from __future__ import annotations

import re
from pathlib import Path

from neatsoccer.errors import NeatsoccerError
from neatsoccer.evaluation.benchmark import HELD_OUT
from neatsoccer.fitness.goals import goal_record
from neatsoccer.sim.trial import TrialOptions, run_trial

TOURNAMENT_STREAM = 3


def champion_files(run_dir: Path, role: str) -> dict[int, Path]:
    files = {}
    for path in (Path(run_dir) / "champions").glob(f"{role}-gen*.json"):
        match = re.fullmatch(rf"{role}-gen(\d+)\.json", path.name)
        if match:
            files[int(match.group(1))] = path
    return dict(sorted(files.items()))


def ciao_matrix(run_dir: Path, trials: int = 5, seed: int = 0,
                every: int = 1) -> tuple[list[list[float | None]], list[int]]:
    """Scoring rate of player champion i against defender champion j (None above the
    diagonal), over ``trials`` held-out scenarios per cell, every ``every``-th generation."""
    from neatsoccer.control.genome_file import load_genome_file
    from neatsoccer.control.resolve import resolve_controller
    from neatsoccer.evolution.experiment import load_experiment
    from neatsoccer.vision.camera import Camera

    players = champion_files(run_dir, "player")
    defenders = champion_files(run_dir, "defender")
    if not defenders:
        raise NeatsoccerError(f"{run_dir}: the tournament needs a co-evolved defender (this run "
                              "has none)")
    experiment = load_experiment(Path(run_dir) / "experiment.json")
    spec, config = experiment.world, experiment.config
    generations = [g for g in players if g in defenders][::every]
    robots = {r.role: r.name for r in spec.robots}
    cameras = {robots[role]: Camera(config.camera, robots[role]) for role in config.evolved}
    goalie = resolve_controller(config.goalie, spec, robots["goalie"], "goalie")
    act_every = {robots[r]: config.roles[r].act_every for r in config.evolved}
    loaded = {(role, g): load_genome_file(files[g]).controller(spec)
              for role, files in (("player", players), ("defender", defenders))
              for g in generations}
    matrix: list[list[float | None]] = []
    for i in generations:
        row: list[float | None] = []
        for j in generations:
            if j > i:
                row.append(None)
                continue
            scored = 0
            for trial in range(trials):
                controllers = {robots["player"]: loaded[("player", i)],
                               robots["defender"]: loaded[("defender", j)],
                               robots["goalie"]: goalie}
                trace = run_trial(spec, (HELD_OUT, seed, TOURNAMENT_STREAM, trial),
                                  controllers, cameras, TrialOptions(config.ticks,
                                                                     act_every=act_every))
                scored += goal_record(trace, robots["player"]).goals_for > 0
            row.append(scored / trials)
        matrix.append(row)
    return matrix, generations
