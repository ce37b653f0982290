"""The learn room stands on the others and nothing below stands on it; importing it loads
neither library."""

import subprocess
import sys
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[2] / "neatsoccer"


def test_no_lower_room_imports_learn():
    lower = ("world", "vision", "control", "fitness", "sim")
    offenders = [str(path.relative_to(PACKAGE)) for room in lower
                 for path in (PACKAGE / room).rglob("*.py")
                 if "neatsoccer.learn" in path.read_text(encoding="utf-8")]
    assert offenders == []


def test_importing_the_room_loads_no_library():
    code = ("import sys, neatsoccer.learn as learn\n"
            "from neatsoccer.learn.episode import Episode\n"
            "print(sorted(m for m in ('pettingzoo', 'gymnasium') if m in sys.modules))\n"
            "print(sorted(learn.__all__) == sorted(learn._EXPORTS))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.split()
    assert out == ["[]", "True"]
