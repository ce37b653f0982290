"""Choosing modules and weights: built-in names, plug-ins, the per-role config tables and the
errors that list what is valid."""

import math
import sys
import textwrap

import pytest

from neatsoccer.errors import NeatsoccerError, SpecError
from neatsoccer.fitness import (
    BUILTIN_MODULES,
    Fitness,
    FitnessError,
    FitnessModule,
    FitnessResult,
    fitness_for_roles,
    fitness_from_config,
    get_module,
    make_fitness,
    module_names,
    player_composite,
)
from neatsoccer.fitness.testing import TraceBuilder


@pytest.fixture
def user_package(tmp_path, monkeypatch):
    """A user's package on sys.path with fitness functions of several kinds."""
    package = tmp_path / "userfit"
    package.mkdir()
    (package / "__init__.py").write_text("")
    (package / "mine.py").write_text(textwrap.dedent('''
        from neatsoccer.fitness import FitnessModule, FitnessResult

        def chaser(trace, robot, params):
            """Ticks on which the robot ends nearer the ball."""
            d = trace.ball_distance(robot)
            closer = params["closer"] * float((d[1:] < d[:-1]).sum())
            return FitnessResult(primary=closer, terms={"closer": closer})

        chaser.weights = {"closer": 1.0}

        class Constant:
            weights = {"bias": 2.0}
            settings = {"scale": 1.0}

            def __call__(self, trace, robot, params):
                value = params["bias"] * params["scale"]
                return FitnessResult(primary=value, terms={"bias": value})

        READY = FitnessModule(name="ready", function=chaser, weights={"closer": 5.0})

        def returns_float(trace, robot, params):
            return 1.0

        def returns_nan(trace, robot, params):
            return FitnessResult(primary=float("nan"), terms={"x": float("nan")})

        NOT_CALLABLE = 42
    '''))
    (package / "broken.py").write_text("raise RuntimeError('oops')\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    yield "userfit"
    for name in [m for m in sys.modules if m.startswith("userfit")]:
        del sys.modules[name]


def trace_moving_to_ball():
    return TraceBuilder(ticks=10).move("player", (1.5, 0.0), (0.5, 0.0)).build()


# -- built-ins -------------------------------------------------------------------------------


def test_builtin_names():
    assert module_names() == ["player_composite", "defender_composite", "goal_only", "shaped"]
    for name in module_names():
        assert get_module(name) is BUILTIN_MODULES[name]


def test_unknown_module_lists_the_valid_ones_and_a_close_match():
    with pytest.raises(SpecError) as info:
        get_module("player_composit", "exp.toml", "fitness.player.module")
    text = str(info.value)
    assert text.startswith("exp.toml: fitness.player.module = 'player_composit': unknown")
    assert "player_composite, defender_composite, goal_only, shaped" in text
    assert "package.module:function" in text
    assert "did you mean 'player_composite'" in text


def test_spec_errors_are_neatsoccer_errors():
    with pytest.raises(NeatsoccerError):
        get_module("nope")


@pytest.mark.parametrize("bad", ["", "   ", 3, None])
def test_module_name_must_be_a_string(bad):
    with pytest.raises(SpecError, match="valid modules"):
        get_module(bad)


# -- plug-ins --------------------------------------------------------------------------------


def test_plugin_function_with_its_weights(user_package):
    module = get_module(f"{user_package}.mine:chaser")
    assert module.name == "userfit.mine:chaser"
    assert dict(module.weights) == {"closer": 1.0}
    assert module.description == "Ticks on which the robot ends nearer the ball."
    fitness = make_fitness(f"{user_package}.mine:chaser", {"closer": 2})
    assert fitness.evaluate(trace_moving_to_ball(), "player").primary == 20


def test_plugin_class_is_instantiated(user_package):
    fitness = make_fitness(f"{user_package}.mine:Constant", settings={"scale": 3})
    assert fitness.evaluate(trace_moving_to_ball(), "player").primary == 6


def test_plugin_fitness_module_is_used_as_is(user_package):
    module = get_module(f"{user_package}.mine:READY")
    assert module.name == "ready" and module.weights["closer"] == 5


def test_plugin_unknown_weight_lists_the_plugins_terms(user_package):
    with pytest.raises(SpecError, match=r"unknown term .*valid terms: closer"):
        make_fitness(f"{user_package}.mine:chaser", {"further": 1})


def test_plugin_that_cannot_be_imported():
    with pytest.raises(SpecError, match=r"cannot import 'no_such_pkg.fit'.*valid modules"):
        get_module("no_such_pkg.fit:fn", "e.toml", "fitness.player.module")


def test_plugin_module_that_raises_on_import(user_package):
    with pytest.raises(SpecError, match="raised RuntimeError: oops"):
        get_module(f"{user_package}.broken:fn")


def test_plugin_missing_attribute_lists_the_modules_callables(user_package):
    with pytest.raises(SpecError, match=r"has no 'chaserr'.*Constant.*did you mean 'chaser'"):
        get_module(f"{user_package}.mine:chaserr")


def test_plugin_not_callable(user_package):
    with pytest.raises(SpecError, match="not a fitness module.*not callable"):
        get_module(f"{user_package}.mine:NOT_CALLABLE")


@pytest.mark.parametrize("bad", ["pkg:", ":fn", "a:b:c"])
def test_malformed_plugin_path(bad):
    with pytest.raises(SpecError, match="package.module:function"):
        get_module(bad)


def test_plugin_returning_a_float_is_a_clear_error(user_package):
    fitness = make_fitness(f"{user_package}.mine:returns_float")
    with pytest.raises(FitnessError, match=r"returned float, expected a FitnessResult"):
        fitness.evaluate(trace_moving_to_ball(), "player")


def test_plugin_returning_nan_is_a_clear_error(user_package):
    fitness = make_fitness(f"{user_package}.mine:returns_nan")
    with pytest.raises(FitnessError, match=r"non-finite.*terms \['x'\]"):
        fitness.evaluate(trace_moving_to_ball(), "player")


# -- weights and settings --------------------------------------------------------------------


def test_unknown_term_lists_the_valid_terms_and_a_close_match():
    with pytest.raises(SpecError) as info:
        make_fitness("player_composite", {"ball_in_griper": 3.0}, source="exp.toml",
                     key="fitness.player")
    text = str(info.value)
    assert text.startswith("exp.toml: fitness.player.weights.ball_in_griper = 3.0: unknown term")
    assert "valid terms: ball_middle, ball_left, ball_right, ball_in_gripper" in text
    assert "did you mean 'ball_in_gripper'" in text


def test_unknown_setting_lists_the_valid_settings():
    with pytest.raises(SpecError, match=r"settings.radius = .*valid settings: .*min_progress"):
        make_fitness("player_composite", settings={"radius": 1.0}, key="fitness.player")


def test_a_setting_given_as_a_weight_says_where_it_belongs():
    with pytest.raises(SpecError, match="is a setting .*put it under settings"):
        make_fitness("player_composite", {"min_progress": 0.01})
    with pytest.raises(SpecError, match="is a term weight .*put it under weights"):
        make_fitness("player_composite", settings={"ball_middle": 1})


@pytest.mark.parametrize("bad", ["2", True, None, [1], float("nan"), float("inf")])
def test_weights_must_be_finite_numbers(bad):
    with pytest.raises(SpecError, match="ball_middle = .*must be a (finite )?number"):
        make_fitness("player_composite", {"ball_middle": bad})


def test_weights_table_must_be_a_table():
    with pytest.raises(SpecError, match=r"fitness.player.weights = 3: must be a table"):
        make_fitness("player_composite", 3, key="fitness.player")


def test_integer_weights_become_floats():
    fitness = make_fitness("player_composite", {"ball_middle": 5})
    assert isinstance(fitness.params["ball_middle"], float)


def test_direct_call_rejects_unknown_names():
    with pytest.raises(SpecError, match="unknown term or setting"):
        player_composite(trace_moving_to_ball(), "player", {"nope": 1})


def test_resolved_params_are_read_only():
    fitness = make_fitness("goal_only")
    with pytest.raises(TypeError):
        fitness.params["goals_scored"] = 7


# -- config tables ---------------------------------------------------------------------------


def test_fitness_from_config_and_back():
    table = {"module": "shaped", "weights": {"events": 0.6, "goal_side": 0.1, "behind_ball": 0.1},
             "settings": {"out_ticks": 20}}
    fitness = fitness_from_config(table, "e.toml", "fitness.defender")
    assert fitness.name == "shaped"
    config = fitness.to_config()
    assert config["weights"] == {"events": 0.6, "goal_side": 0.1, "behind_ball": 0.1,
                                 "ball_handling": 0.2}
    assert config["settings"]["out_ticks"] == 20
    assert fitness_from_config(config) == fitness


def test_fitness_from_config_unknown_key():
    with pytest.raises(SpecError, match=r"fitness.player.weight = .*unknown key; valid keys: "
                                         r"module, weights, settings.*did you mean 'weights'"):
        fitness_from_config({"module": "goal_only", "weight": {}}, "e.toml", "fitness.player")


def test_fitness_from_config_needs_a_module():
    with pytest.raises(SpecError, match=r"e.toml: fitness.player.module: missing"):
        fitness_from_config({"weights": {}}, "e.toml", "fitness.player")


def test_fitness_for_roles_defaults_to_fig_3():
    chosen = fitness_for_roles(None)
    assert {role: f.name for role, f in chosen.items()} == {
        "player": "player_composite", "defender": "defender_composite"}
    assert all(isinstance(f, Fitness) for f in chosen.values())


def test_fitness_for_roles_per_role_choice():
    chosen = fitness_for_roles({"player": {"module": "goal_only"}}, source="e.toml")
    assert chosen["player"].name == "goal_only"
    assert chosen["defender"].name == "defender_composite"


def test_fitness_for_roles_phase_1_evolves_only_the_player():
    assert list(fitness_for_roles({}, roles=("player",))) == ["player"]
    with pytest.raises(SpecError, match="evolves only player"):
        fitness_for_roles({"defender": {"module": "shaped"}}, roles=("player",))


def test_fitness_for_roles_unknown_role():
    with pytest.raises(SpecError, match=r"fitness.striker = .*unknown role; valid roles: "
                                         r"player, defender, goalie"):
        fitness_for_roles({"striker": {"module": "goal_only"}}, source="e.toml")


def test_fitness_for_roles_goalie_has_no_default():
    with pytest.raises(SpecError, match="no default fitness for the goalie"):
        fitness_for_roles({}, roles=("goalie",))
    chosen = fitness_for_roles({"goalie": {"module": "goal_only"}}, roles=("goalie",))
    assert chosen["goalie"].name == "goal_only"


def test_errors_in_a_role_table_name_the_full_key():
    with pytest.raises(SpecError, match=r"^e.toml: fitness.defender.weights.ball_middle = "
                                         r"'x': must be a number"):
        fitness_for_roles({"defender": {"module": "defender_composite",
                                        "weights": {"ball_middle": "x"}}}, source="e.toml")


# -- evaluation over trials ------------------------------------------------------------------


def test_evaluate_trials_sums_the_trials():
    fitness = make_fitness("player_composite")
    traces = [TraceBuilder(ticks=n).see("player", "red").build() for n in (5, 10, 20)]
    total = fitness.evaluate_trials(traces, "player")
    assert total.primary == 2 * 35
    assert total.terms["ball_middle"] == 2 * 35


def test_module_construction_rejects_a_name_that_is_weight_and_setting():
    with pytest.raises(ValueError, match="both weights and settings"):
        FitnessModule(name="x", function=lambda t, r, p: FitnessResult(0.0),
                      weights={"a": 1.0}, settings={"a": 2.0})


def test_every_builtin_result_is_finite_on_a_plain_trace():
    trace = trace_moving_to_ball()
    for module in BUILTIN_MODULES.values():
        result = make_fitness(module).evaluate(trace, "player")
        assert math.isfinite(result.primary)
