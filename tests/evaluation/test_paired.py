"""Paired comparisons on shared held-out scenarios."""

import math

import pytest

from neatsoccer.evaluation.benchmark import DEFAULT_CONDITIONS, evaluate, scored_by_trial
from neatsoccer.evaluation.paired import PairedResult, mcnemar_p


@pytest.mark.parametrize("only_first, only_second, p", [
    (0, 0, 1.0), (1, 0, 1.0), (3, 3, 1.0), (5, 0, 0.0625), (0, 5, 0.0625),
    (10, 20, 0.098737), (13, 4, 0.049042),
])
def test_mcnemar_exact_known_values(only_first, only_second, p):
    assert mcnemar_p(only_first, only_second) == pytest.approx(p, abs=1e-6)


def test_mcnemar_matches_a_direct_binomial_sum():
    n, k = 31, 9
    direct = 2 * sum(math.comb(n, i) for i in range(k + 1)) / 2**n
    assert mcnemar_p(k, n - k) == pytest.approx(direct)
    # Thousands of discordant pairs (a long pooled comparison) must not overflow: 600 of
    # 1,100 is about 2.4 standard deviations from an even split (normal approximation 0.0026,
    # within its error of the exact tail), and an even split is 1.
    assert mcnemar_p(500, 600) == pytest.approx(0.0028, abs=5e-4)
    assert mcnemar_p(1100, 0) == pytest.approx(0.0)
    assert mcnemar_p(2500, 2500) == 1.0
    with pytest.raises(ValueError, match="must be >= 0"):
        mcnemar_p(-1, 2)


def test_paired_result_counts_discordant_trials():
    a = [True, True, False, False, True]
    b = [True, False, True, False, False]
    result = PairedResult.of(a, b)
    assert (result.scored_a, result.scored_b, result.only_a, result.only_b) == (3, 2, 2, 1)
    assert result.difference == pytest.approx(0.2)
    assert result.p_value == mcnemar_p(2, 1)
    with pytest.raises(ValueError, match="equal, non-empty"):
        PairedResult.of([True], [True, False])
    with pytest.raises(ValueError, match="equal, non-empty"):
        PairedResult.of([], [])


def test_scored_by_trial_is_evaluates_trials_and_keeps_condition_numbers():
    conditions = DEFAULT_CONDITIONS[:2]
    everything = scored_by_trial("chase", conditions, trials=6, seed=4, ticks=120)
    summary = evaluate("chase", conditions, trials=6, seed=4, ticks=120)
    assert [sum(everything[i]) for i in range(2)] == [r.scored for r in summary]
    # Playing only condition 1 plays the very same trials as in the full run.
    assert scored_by_trial("chase", conditions, trials=6, seed=4, ticks=120,
                           played=[1]) == {1: everything[1]}
    for bad in ([2], [-1], [1, 1]):
        with pytest.raises(ValueError, match="condition numbers"):
            scored_by_trial("chase", conditions, trials=6, seed=4, played=bad)
