"""benchmarks/call_costs.py runs and reports every figure; a bad --calls is exit 2."""

import json
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
import call_costs  # noqa: E402


def test_every_cost_is_reported(capsys):
    assert call_costs.main(["--calls", "20"]) == 0
    result = json.loads(capsys.readouterr().out)
    costs = {k: v for k, v in result.items() if k.endswith("_us")}
    assert len(costs) == 6
    assert all(v is None or v > 0 for v in costs.values())
    assert result["cffi_get_position_us"] > 0 and result["analytic_noise_draws_per_frame_us"] > 0


def test_a_bad_call_count_is_exit_2(capsys):
    with pytest.raises(SystemExit) as exit_:
        call_costs.main(["--calls", "0"])
    assert exit_.value.code == 2
    assert "--calls 0: must be >= 1" in capsys.readouterr().err
