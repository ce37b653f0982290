"""The README's examples run as written, from a directory that is not the checkout."""

import re
import subprocess
import sys
from pathlib import Path

from neatsoccer.data import PATH_ENV
from neatsoccer.evolution.experiment import load_experiment

README = Path(__file__).resolve().parents[1] / "README.md"
BLOCK = re.compile(r"```(\w+)\n(.*?)```", re.DOTALL)


def block(language: str, first_line_start: str) -> str:
    found = [code for lang, code in BLOCK.findall(README.read_text(encoding="utf-8"))
             if lang == language and code.startswith(first_line_start)]
    assert len(found) == 1, f"the README has no (or more than one) {first_line_start} block"
    return found[0]


def test_the_python_example_runs_and_prints_a_trial_and_the_benchmark(tmp_path):
    (tmp_path / "example.py").write_text(block("python", "# example.py"), encoding="utf-8")
    done = subprocess.run([sys.executable, "example.py"], cwd=tmp_path, capture_output=True,
                          text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    assert re.match(r"(goal in the (left|right) goal at|no goal in) ", lines[0]), lines[0]
    assert lines[1].startswith("condition") and len(lines) == 2 + 6
    assert [line.split()[0] for line in lines[2:5]] == ["static", "track", "active"]


def test_the_extends_example_loads_from_any_directory(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv(PATH_ENV, raising=False)
    (tmp_path / "longer.toml").write_text(block("toml", "# longer.toml"), encoding="utf-8")
    config = load_experiment("longer.toml").config
    assert (config.name, config.generations, config.champion.trials) == ("longer", 60, 12)
    assert "player" in config.roles and "defender" in config.roles


def test_the_readme_is_a_front_door():
    assert len(README.read_text(encoding="utf-8")) <= 12_000


def test_the_docs_stay_short_and_name_every_shipped_experiment():
    docs = README.parent / "docs"
    assert len((docs / "results.md").read_text(encoding="utf-8")) <= 10_000
    assert len((docs / "experiments.md").read_text(encoding="utf-8")) <= 20_000
    from neatsoccer.data import shipped_folder

    shipped = {p.stem for p in shipped_folder("configs").glob("*.toml")}
    for page in (README, docs / "guide.md"):
        rows = [line for line in page.read_text(encoding="utf-8").splitlines()
                if re.match(r"\| `(phase\d\w*|study|team\d\w*)`( \||,)", line)]
        named = {name for row in rows
                 for name in re.findall(r"`(phase\w+|study|team\d\w*)`", row.split("|")[1])
                 if not name.endswith("_v1")}  # world ids
        assert named == shipped, page.name
