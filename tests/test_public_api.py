"""The top-level names a script needs: ``import neatsoccer; neatsoccer.X``."""

from __future__ import annotations

import importlib
import subprocess
import sys

import pytest

import neatsoccer

NEEDED = ("load_world", "World", "Action", "WorldSpec", "CameraSpec", "CameraRig", "run_trial",
          "TrialOptions", "Coevolution", "load_experiment", "evaluate", "compare",
          "load_genome_file", "save_genome_file", "FitnessResult", "Trace", "make_fitness")


def test_all_lists_exactly_the_exports():
    assert sorted(neatsoccer.__all__) == sorted(neatsoccer._EXPORTS)
    assert set(NEEDED) <= set(neatsoccer.__all__)
    assert set(neatsoccer.__all__) <= set(dir(neatsoccer))


@pytest.mark.parametrize("name", sorted(neatsoccer._EXPORTS))
def test_each_export_is_its_module_object(name):
    module = importlib.import_module(neatsoccer._EXPORTS[name])
    assert getattr(neatsoccer, name) is getattr(module, neatsoccer._RENAMED.get(name, name))


def test_an_unknown_name_is_an_attribute_error():
    with pytest.raises(AttributeError, match="no attribute 'load_wrld'"):
        neatsoccer.load_wrld  # noqa: B018


def test_import_loads_no_layer():
    code = ("import sys, neatsoccer; print(sorted(m for m in sys.modules "
            "if m.startswith('neatsoccer.') or m in ('pymunk', 'numba', 'neat', 'cv2')))")
    loaded = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            check=True).stdout.strip()
    assert loaded == "[]"


def test_a_script_plays_a_trial_from_the_top_level_alone():
    spec = neatsoccer.load_world("phase2_v1")
    controllers = {name: neatsoccer.resolve_controller(kind, spec, name)
                   for name, kind in (("player", "chase"), ("goalie", "goalie"))}
    trace = neatsoccer.run_trial(spec, 3, controllers, options=neatsoccer.TrialOptions(ticks=20))
    assert isinstance(trace, neatsoccer.Trace)
    assert trace.poses.shape[0] == 21
