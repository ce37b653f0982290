"""The kept corpus of bad inputs (cases.toml): each ends in one line on stderr and exit
status 2, with no traceback, no hang, and nothing written or changed."""

from collections import Counter

import pytest
from bad_input_corpus import load_cases, make_run, run_case

CASES = load_cases()


@pytest.fixture(scope="session")
def reference_run(tmp_path_factory):
    return make_run(tmp_path_factory.mktemp("bad_inputs_reference"))


def test_the_corpus_is_large_and_covers_every_kind_of_input():
    kinds = Counter(case.command[0] if case.command else "" for case in CASES)
    tables = Counter(case.id.split()[0] for case in CASES)
    assert len(CASES) >= 150
    for table in ("world", "experiment", "ini", "genome"):
        assert tables[table] >= 15, tables
    for command in ("check-world", "evolve", "resume", "trial", "replay", "evaluate"):
        assert kinds[command] >= 1, kinds


@pytest.mark.parametrize("case", CASES, ids=[case.id for case in CASES])
def test_bad_input_ends_in_one_clean_line(case, tmp_path, reference_run):
    outcome = run_case(case, tmp_path, reference_run)
    assert outcome.kind == "clean", f"{outcome.kind}: {outcome.detail}\n{outcome.stderr}"
