"""benchmarks/call_costs.py runs and reports every figure; a bad --calls is exit 2."""

import json
import subprocess
import sys
from pathlib import Path

SCRIPT = Path(__file__).resolve().parents[1] / "benchmarks" / "call_costs.py"


def call_costs(*args: str) -> subprocess.CompletedProcess:
    """The benchmark as a user runs it: a script, not an import."""
    return subprocess.run([sys.executable, str(SCRIPT), *args], capture_output=True, text=True,
                          timeout=300)


def test_every_cost_is_reported():
    done = call_costs("--calls", "20")
    assert done.returncode == 0, done.stderr
    result = json.loads(done.stdout)
    costs = {k: v for k, v in result.items() if k.endswith("_us")}
    assert len(costs) == 6
    assert all(v is None or v > 0 for v in costs.values())
    assert result["cffi_get_position_us"] > 0 and result["analytic_noise_draws_per_frame_us"] > 0


def test_a_bad_call_count_is_exit_2():
    done = call_costs("--calls", "0")
    assert done.returncode == 2
    assert "--calls 0: must be >= 1" in done.stderr
