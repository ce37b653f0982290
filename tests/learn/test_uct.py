"""Seed 002's UCT planner: the search on a toy problem, the model's exactness, determinism,
its controller names, and short trials in a one-player and a 2 vs 1 world."""

import numpy as np
import pymunk
import pytest

from neatsoccer.control.resolve import controller_plugins, resolve_controller
from neatsoccer.control.scripted import Chaser, Striker
from neatsoccer.errors import SpecError
from neatsoccer.learn.uct import MACROS, Node, UCTPlanner, UCTSearch, model_world, ucb1
from neatsoccer.sim.trial import TrialOptions, observation, run_trial, trial_streams
from neatsoccer.world.loading import load_world
from neatsoccer.world.scenario import draw_scenario
from neatsoccer.world.world import World

# -- the search on a toy problem ----------------------------------------------------------

ARMS = {"a": -0.5, "b": 0.8, "c": 0.2}


def _bandit(rng_seed=0, depth=1):
    rewards = []

    def simulate(path):
        rewards.append(path)
        return ARMS[path[0]] + (0.1 if path[1:] == ("b",) else 0.0)

    search = UCTSearch(lambda path: tuple(ARMS) if len(path) < depth else (), simulate,
                       np.random.default_rng(rng_seed), depth=depth)
    return search, rewards


def test_uct_tree_statistics_on_a_bandit():
    search, played = _bandit()
    assert search.run(rollouts=60) == "b"
    children = search.root.children
    assert search.root.visits == 60 == sum(c.visits for c in children.values()) == len(played)
    assert children["b"].visits > children["c"].visits > children["a"].visits >= 1
    for arm, node in children.items():  # deterministic rewards: each mean is the arm's reward
        assert node.mean == pytest.approx(ARMS[arm])
    assert search.root.value == pytest.approx(sum(c.value for c in children.values()))


def _visited(node):
    return sum(1 + _visited(c) for c in node.children.values() if c.visits)


def test_uct_grows_one_node_per_rollout_to_its_depth():
    search, played = _bandit(depth=2)
    search.run(rollouts=6)
    # 3 root children, then 3 grandchildren: each rollout expands exactly one new node.
    assert _visited(search.root) == 6 == len(set(played))
    assert [len(p) for p in played] == [1, 1, 1, 2, 2, 2]
    search.run(rollouts=30)
    assert _visited(search.root) <= 3 + 9 and max(len(p) for p in played) == 2
    for child in search.root.children.values():  # the rollout that expanded it stopped there
        assert child.visits == 1 + sum(g.visits for g in child.children.values())
    assert search.best() == "b"
    below_b = search.root.children["b"].children
    assert max(below_b, key=lambda a: below_b[a].mean) == "b"


def test_ucb1_prefers_unvisited_then_trades_mean_for_doubt():
    assert ucb1(10, Node()) == float("inf")
    sure, doubtful = Node(visits=9, value=4.5), Node(visits=1, value=0.3)
    assert ucb1(10, doubtful) > ucb1(10, sure)
    assert ucb1(10, doubtful, exploration=0.0) < ucb1(10, sure, exploration=0.0)


def test_search_needs_exactly_one_budget():
    search, _ = _bandit()
    with pytest.raises(ValueError, match="exactly one"):
        search.run()
    # a time budget plays as many rollouts as fit (few on a busy machine): which arm is best
    # after them is not fixed, only that it is one of the tree's and that one was played
    assert search.run(milliseconds=5.0) in ARMS and search.root.visits >= 1


# -- the model ----------------------------------------------------------------------------


def _bodies(world):
    view = world.view()
    ball = view.ball
    return [ball.x, ball.y, ball.vx, ball.vy] + [
        v for r in view.robots.values()
        for v in (r.x, r.y, r.heading, r.vx, r.vy, r.angular_velocity)]


def _chasers(spec):
    return {r.name: Chaser() for r in spec.robots}


def _tick(world, controllers):
    view = world.view()
    return world.step({n: c.act(observation(view, n)) for n, c in controllers.items()})


def _pile_of_boxes() -> pymunk.Space:
    """A bare Space (no callbacks): four boxes sliding into each other and onto a wall."""
    space = pymunk.Space()
    space.iterations, space.collision_slop, space.gravity = 10, 0.002, (0.0, -2.0)
    wall = pymunk.Segment(space.static_body, (-3, -1), (3, -1), 0.05)
    wall.elasticity, wall.friction = 0.6, 0.4
    space.add(wall)
    for i in range(4):
        body = pymunk.Body(1.0, pymunk.moment_for_box(1.0, (0.3, 0.2)))
        body.position, body.velocity = (i * 0.29, -0.85 + 0.05 * i), (1.0 - 0.5 * i, -0.5)
        box = pymunk.Poly.create_box(body, (0.3, 0.2))
        box.friction, box.elasticity = 0.5, 0.3
        space.add(body, box)
    return space


def _trajectory(space: pymunk.Space, steps: int) -> list:
    states = []
    for _ in range(steps):
        space.step(0.02)
        states.append([(*b.position, b.angle, *b.velocity) for b in space.bodies])
    return states


def test_space_copy_does_not_reproduce_contacts_but_a_rebuild_does():
    # Two Spaces built alike play the same trajectory, bit for bit, contacts and all...
    assert _trajectory(_pile_of_boxes(), 60) == _trajectory(_pile_of_boxes(), 60)
    # ...but pymunk's Space.copy() (a pickle round trip) of the same fresh Space does not,
    # once the boxes touch: why the planner rebuilds its model instead of copying.
    original = _pile_of_boxes()
    copy = original.copy()
    first, second = _trajectory(original, 60), _trajectory(copy, 60)
    assert first[0] == second[0]  # the copy starts in the same state
    assert first != second
    # A World's Space does not even copy: its callbacks are bound to the World, whose
    # Chipmunk handles cannot be pickled.
    spec = load_world("phase2_wall_v1")
    world = World(spec, draw_scenario(spec, np.random.default_rng(4)), kernels="numpy")
    with pytest.raises(TypeError, match="pickle"):
        world.space.copy()


def _position_error(world, model):
    real, guess = world.view(), model.view()
    return max([abs(real.ball.x - guess.ball.x), abs(real.ball.y - guess.ball.y)]
               + [abs(r.x - guess.robots[n].x) + abs(r.y - guess.robots[n].y)
                  for n, r in real.robots.items()])


def _scenario_world(spec, seed):
    return World(spec, draw_scenario(spec, trial_streams(seed, spec.robot_names)["scenario"]),
                 kernels="numpy")


def test_the_rebuilt_model_is_exact_at_the_start():
    spec = load_world("phase2_wall_v1")
    world = _scenario_world(spec, 3)
    model = model_world(spec, world.view())
    for _ in range(30):
        _tick(world, _chasers(spec))
        _tick(model, _chasers(spec))
        assert _bodies(model) == _bodies(world)


def test_the_rebuilt_model_mid_trial_is_close_without_contacts_and_drifts_with_them():
    spec = load_world("phase2_wall_v1")
    drift = {}
    for seed in (3, 9):
        world = _scenario_world(spec, seed)
        for _ in range(10):
            _tick(world, _chasers(spec))
        model = model_world(spec, world.view())
        bits = True
        for _ in range(20):
            _tick(world, _chasers(spec))
            _tick(model, _chasers(spec))
            bits = bits and _bodies(model) == _bodies(world)
        assert not bits  # the drive joints' warm-started impulses are not in the view
        drift[seed] = (_position_error(world, model),
                       any(r.touching_ball for r in world.view().robots.values()))
    # Seed 3: no contact in these 2 s, the model within rounding. Seed 9: a robot reaches the
    # ball, and contact makes the model drift by centimetres (still a useful model).
    assert drift[3][0] < 1e-12 and not drift[3][1]
    assert 1e-4 < drift[9][0] < 0.1 and drift[9][1]


# -- the planner --------------------------------------------------------------------------


def _decisions(world_id, seed, name, ticks):
    spec = load_world(world_id)
    planner = resolve_controller(name, spec, "player")
    run_trial(spec, seed, {"player": planner}, options=TrialOptions(ticks=ticks, noise=False))
    return [(tick, macro) for tick, macro, _, _ in planner.decisions]


def test_same_seed_and_rollout_budget_give_the_same_decisions():
    first = _decisions("phase2_wall_v1", 5, "uct:6", 15)
    assert first == _decisions("phase2_wall_v1", 5, "uct:6", 15)
    assert [t for t, _ in first] == [0, 5, 10]
    assert {m for _, m in first} <= set(MACROS)


def test_names_resolve_to_budgets():
    spec = load_world("team_2v1_wall_v1")
    assert "uct" in controller_plugins()
    default, rollouts, timed = (resolve_controller(n, spec, "player")
                                for n in ("uct", "uct:200", "uct:40ms"))
    assert isinstance(default, UCTPlanner) and repr(default) == "uct:6"
    assert rollouts.rollouts == 200 and repr(rollouts) == "uct:200"
    assert timed.milliseconds == 40.0 and timed.rollouts is None and repr(timed) == "uct:40ms"
    assert "pass" in default.macros  # a teammate to pass to
    assert "pass" not in resolve_controller("uct", load_world("phase2_wall_v1"),
                                            "player").macros
    for bad in ("uct:0", "uct:lots", "uct:-3ms"):
        with pytest.raises(SpecError, match="uct's budget"):
            resolve_controller(bad, spec, "player")


def test_a_short_trial_in_phase2_wall():
    spec = load_world("phase2_wall_v1")
    planner = UCTPlanner(spec, "player", rollouts=8)
    trace = run_trial(spec, 1, {"player": planner, "defender": Chaser()},
                      options=TrialOptions(ticks=20, noise=False))
    assert trace.controllers["player"] == "uct:8"
    assert len(planner.decisions) == 4
    assert all(wall > 0 and cpu >= 0 for _, _, wall, cpu in planner.decisions)
    assert np.abs(trace.actions[:, spec.robot_names.index("player"), :2]).sum() > 0


def test_a_short_trial_in_team_2v1_with_two_planners():
    spec = load_world("team_2v1_wall_v1")
    planners = {n: UCTPlanner(spec, n, rollouts=6) for n in ("player", "player2")}
    trace = run_trial(spec, 2, {**planners, "defender": Striker()},
                      options=TrialOptions(ticks=15, noise=False))
    assert trace.actions.shape[0] == 15
    for planner in planners.values():
        assert [t for t, *_ in planner.decisions] == [0, 5, 10]
