"""Each compiled path says whether it is used and why not (neatsoccer.kernels.status)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from neatsoccer import kernels
from neatsoccer.cli import main
from neatsoccer.control.resolve import resolve_controller
from neatsoccer.sim.trial import TrialOptions, run_trial
from neatsoccer.vision.camera import Camera
from neatsoccer.vision.spec import CameraSpec
from neatsoccer.world.scenario import draw_scenario
from neatsoccer.world.world import World

SHIPPED = Path(__file__).resolve().parents[1] / "genomes"
COMPILED = pytest.mark.skipif(kernels.default_kernels() != "numba",
                              reason="numba is not installed or NEATSOCCER_NUMBA=0")
GENOMES = {role: str(SHIPPED / f"phase2-seed1-{role}.json") for role in ("player", "defender")}


def test_every_path_is_reported_with_a_reason():
    found = kernels.status()
    assert tuple(found) == kernels.PATHS
    for path, entry in found.items():
        assert entry.path == path and entry.reason
        assert entry.line().startswith(f"{path:<12} {'used' if entry.used else 'not used'}: ")


def test_numpy_asked_for_turns_every_path_off_and_says_so(monkeypatch):
    monkeypatch.setenv(kernels.ENVIRONMENT_VARIABLE, "0")
    for entry in kernels.status().values():
        assert not entry.used and "NEATSOCCER_NUMBA=0" in entry.reason


@COMPILED
def test_a_trial_that_falls_back_is_counted_with_its_reason(phase2):
    before = dict(kernels.status()["trial"].fallbacks)
    controllers = {r.name: resolve_controller("chase" if r.role != "goalie" else "goalie",
                                              phase2, r.name) for r in phase2.robots}
    cameras = {r.name: Camera(CameraSpec(), r.name) for r in phase2.robots if r.role != "goalie"}
    run_trial(phase2, 0, controllers, cameras, TrialOptions(ticks=3))
    after = dict(kernels.status()["trial"].fallbacks)
    reason = "robot player's controller (Chaser) has no compiled twin"
    assert after.get(reason, 0) == before.get(reason, 0) + 1


@COMPILED
def test_plan_says_why_a_trial_is_not_compiled(phase2):
    from neatsoccer.sim import compiled

    world = World(phase2, draw_scenario(phase2, np.random.default_rng(0)))
    goalie = {"goalie": resolve_controller("goalie", phase2, "goalie")}
    assert compiled.plan_or_reason(world, {}, goalie, {}, False) == "no robot has a camera"
    camera = {"player": Camera(CameraSpec(decay_ticks=2), "player")}
    assert "perceptual decay" in compiled.plan_or_reason(world, camera, goalie, {}, False)


@COMPILED
def test_a_compiled_trial_is_counted(phase2):
    before = kernels.status()["trial"].compiled
    controllers = {r.name: resolve_controller(GENOMES.get(r.role, "goalie"), phase2, r.name)
                   for r in phase2.robots}
    cameras = {r.name: Camera(CameraSpec(), r.name) for r in phase2.robots if r.role != "goalie"}
    run_trial(phase2, 0, controllers, cameras, TrialOptions(ticks=3))
    assert kernels.status()["trial"].compiled == before + 1


def test_the_kernels_verb_prints_every_path(capsys):
    assert main(["kernels"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert [line.split()[0] for line in lines if not line.startswith(" ")] == \
        ["world", "camera", "network", "noise", "trial", "rewards"]

