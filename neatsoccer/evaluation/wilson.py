"""The Wilson score interval for a binomial proportion."""

from __future__ import annotations

import math

Z95 = 1.959963984540054
"""The standard normal quantile for a two-sided 95% interval."""


def wilson_interval(successes: int, trials: int, z: float = Z95) -> tuple[float, float]:
    """The Wilson score interval (default 95%) for ``successes`` out of ``trials``.

    Unlike the normal approximation it stays inside [0, 1] and behaves at 0 and n successes:
    with 3 trials and 2 goals it is (0.21, 0.94), which is why a scoring rate from the study's
    three trials says little.
    """
    if trials <= 0:
        raise ValueError(f"trials = {trials}: must be > 0")
    if not 0 <= successes <= trials:
        raise ValueError(f"successes = {successes}: must be between 0 and trials ({trials})")
    p = successes / trials
    z2 = z * z
    denominator = 1 + z2 / trials
    centre = (p + z2 / (2 * trials)) / denominator
    half = z * math.sqrt(p * (1 - p) / trials + z2 / (4 * trials * trials)) / denominator
    # at 0 or n successes the bound is exactly 0 or 1; rounding would leave it a hair inside
    low = 0.0 if successes == 0 else max(0.0, centre - half)
    high = 1.0 if successes == trials else min(1.0, centre + half)
    return low, high


class ScoringRate:
    """The rate and Wilson interval of a record with ``scored`` successes in ``trials`` (a
    mixin for the benchmark's and the ladder's frozen dataclasses)."""

    scored: int
    trials: int

    @property
    def rate(self) -> float:
        return self.scored / self.trials

    @property
    def interval(self) -> tuple[float, float]:
        return wilson_interval(self.scored, self.trials)
