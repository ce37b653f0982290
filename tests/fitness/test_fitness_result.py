"""FitnessResult, aggregation over trials, the Trace fields fitness relies on, the hand-built
Trace helper, and the rule that fitness never imports physics, OpenCV or neat-python."""

import json
import math
import subprocess
import sys

import numpy as np
import pytest

from neatsoccer.fitness import FitnessResult, aggregate, weighted
from neatsoccer.fitness.signals import ball_holder, betweenness, last_holder, runs_reaching
from neatsoccer.fitness.testing import TraceBuilder, hand_field

# -- FitnessResult and aggregate -------------------------------------------------------------


def test_result_is_frozen_and_its_terms_read_only():
    result = FitnessResult(1.0, {"a": 1.0})
    with pytest.raises(AttributeError):
        result.primary = 2.0
    with pytest.raises(TypeError):
        result.terms["a"] = 2.0


def test_result_normalises_numbers_and_negative_zero():
    result = FitnessResult(np.float64(-0.0), {"a": np.int64(3), "b": -0.0})
    assert type(result.primary) is float and math.copysign(1, result.primary) == 1
    assert result.terms == {"a": 3.0, "b": 0.0}
    assert math.copysign(1, result.terms["b"]) == 1
    assert json.loads(json.dumps(result.to_dict())) == {"primary": 0.0,
                                                        "terms": {"a": 3.0, "b": 0.0}}


def test_weighted_primary_is_the_sum_of_terms():
    assert weighted({"a": 1.5, "b": -0.5}).primary == 1.0


def test_is_finite():
    assert FitnessResult(1.0, {"a": 2.0}).is_finite()
    assert not FitnessResult(math.inf).is_finite()
    assert not FitnessResult(1.0, {"a": math.nan}).is_finite()


def test_aggregate_sums_primary_and_terms_over_trials():
    total = aggregate([FitnessResult(3.0, {"a": 1.0, "b": 2.0}),
                       FitnessResult(5.0, {"a": 5.0}),
                       FitnessResult(-1.0, {"c": -1.0})])
    assert total.primary == 7.0
    assert dict(total.terms) == {"a": 6.0, "b": 2.0, "c": -1.0}


def test_aggregate_of_one_trial_is_that_trial():
    one = FitnessResult(2.0, {"a": 2.0})
    assert aggregate([one]) == one


def test_aggregate_needs_a_trial():
    with pytest.raises(ValueError, match="at least one"):
        aggregate([])


# -- Trace fields fitness relies on ----------------------------------------------------------


def test_allowed_ticks_defaults_to_the_ticks_played():
    assert TraceBuilder(ticks=12).build().allowed_ticks == 12
    assert TraceBuilder(ticks=12, max_ticks=250).build().allowed_ticks == 250


def test_max_ticks_below_the_ticks_played_is_rejected():
    with pytest.raises(ValueError, match="max_ticks = 5"):
        TraceBuilder(ticks=12, max_ticks=5).build()


def test_first_goal_tick_is_the_earliest_whatever_the_event_order():
    b = TraceBuilder(ticks=20)
    trace = b.goal("left", 15).goal("left", 3).build()
    assert trace.first_goal_tick("left") == 3
    assert trace.first_goal_tick("right") is None


# -- the builder -----------------------------------------------------------------------------


def test_builder_defaults_are_the_studys_phase_2():
    trace = TraceBuilder(ticks=4).build()
    assert trace.robots == ("player", "defender", "goalie")
    assert trace.attacks == {"player": "left", "defender": "right", "goalie": "right"}
    assert trace.geometry.goal("left").colour == "blue"
    assert trace.geometry.goal("right").colour == "purple"
    assert sorted(trace.blobs) == ["defender", "player"]
    assert trace.poses.shape == (5, 3, 3) and trace.blobs["player"].shape == (4, 6, 6)
    assert trace.ball_colour == "red"


def test_builder_build_is_independent_of_later_changes():
    b = TraceBuilder(ticks=3)
    first = b.build()
    b.place("player", 0.0, 0.0).see("player", "red")
    assert first.pose("player")[0, 0] == 1.0
    assert first.blob("player", "red")[:, 0].sum() == 0


def test_builder_see_and_unsee():
    b = TraceBuilder(ticks=5).see("player", "blue", x=-0.5, area=0.04, ticks=[1, 2])
    b.unsee("player", "blue", ticks=[2])
    rows = b.build().blob("player", "blue")
    assert rows[:, 0].tolist() == [0, 1, 0, 0, 0]
    assert rows[1].tolist() == pytest.approx([1, -0.5, 0, 0.2, 0.2, 0.04])


def test_builder_move_and_ball_path_are_straight_lines():
    b = TraceBuilder(ticks=4).move("player", (2.0, 0.0), (0.0, 0.0))
    b.ball_path((0.0, 0.0), (-0.4, 0.0))
    trace = b.build()
    assert trace.pose("player")[:, 0].tolist() == pytest.approx([2.0, 1.5, 1.0, 0.5, 0.0])
    assert trace.ball[:, 2].tolist() == pytest.approx([-1.0] * 5)  # m/s at 0.1 s per tick


def test_hand_field_with_one_goal():
    geometry = hand_field(length=4.0, width=3.0, sides=("left",))
    assert geometry.half_length == 2.0 and list(geometry.goals) == ["left"]


# -- signals ---------------------------------------------------------------------------------


def test_betweenness():
    a = np.array([[0.0, 0.0]] * 4)
    b = np.array([[2.0, 0.0]] * 4)
    middle = np.array([[1.0, 0.0], [3.0, 0.0], [1.0, 1.0], [0.0, 0.0]])
    assert betweenness(a, middle, b).tolist() == pytest.approx([1.0, -1.0, 0.0, 0.0])


def test_ball_holder_and_carry_over():
    b = TraceBuilder(ticks=4).place("player", 0.3, 0.0, states=[0, 1])
    b.place("player", 2.0, 0.0, states=[2, 3, 4])
    holder = ball_holder(b.build(), possession_radius=0.4)
    assert holder.tolist() == [0, 0, -1, -1, -1]
    assert last_holder(holder).tolist() == [0, 0, 0, 0, 0]


def test_runs_reaching():
    flags = np.array([1, 1, 1, 0, 1, 1, 1, 1, 0], dtype=bool)
    assert runs_reaching(flags, 3) == [2, 6]
    assert runs_reaching(flags, 5) == []


# -- layering --------------------------------------------------------------------------------


def test_fitness_imports_no_physics_no_opencv_no_neat():
    code = (
        "import sys\n"
        "import neatsoccer.fitness, neatsoccer.fitness.testing, neatsoccer.fitness.signals\n"
        "from neatsoccer.fitness import make_fitness\n"
        "from neatsoccer.fitness.testing import TraceBuilder\n"
        "for name in ('player_composite', 'defender_composite', 'goal_only', 'shaped'):\n"
        "    make_fitness(name).evaluate(TraceBuilder(ticks=3).build(), 'player')\n"
        "bad = sorted(m for m in sys.modules if m.split('.')[0] in ('pymunk', 'cv2', 'neat'))\n"
        "print(','.join(bad))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == ""
