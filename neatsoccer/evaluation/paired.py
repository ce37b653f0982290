"""Paired comparisons: two players (or one player against two defenders) on the same scenarios.

Held-out scenarios are the same for every player and defender, so two settings give paired
outcomes, and only the discordant pairs (scored in one setting and not the other) carry
evidence of a difference. McNemar's exact test asks whether those split evenly.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass


def mcnemar_p(only_first: int, only_second: int) -> float:
    """Two-sided exact McNemar p-value: the chance, were both settings alike, of discordant
    pairs splitting at least this unevenly (a binomial test at 1/2 on the ``only_first +
    only_second`` discordant pairs). 1.0 without discordant pairs."""
    if only_first < 0 or only_second < 0:
        raise ValueError(f"discordant counts {only_first}, {only_second}: must be >= 0")
    n = only_first + only_second
    if n == 0:
        return 1.0
    low = min(only_first, only_second)
    # Exact integers, divided once: floats would overflow from about 1,024 pairs.
    tail = 2 * sum(math.comb(n, k) for k in range(low + 1))
    return min(1.0, tail / (1 << n))


@dataclass(frozen=True)
class PairedResult:
    """Scoring in the same trials under two settings, A and B."""

    trials: int
    scored_a: int
    scored_b: int
    only_a: int
    """Trials scored under A and not under B."""
    only_b: int

    @classmethod
    def of(cls, a: Sequence[bool], b: Sequence[bool]) -> PairedResult:
        if len(a) != len(b) or not a:
            raise ValueError(f"paired outcomes need equal, non-empty lists, got {len(a)} and "
                             f"{len(b)}")
        return cls(len(a), sum(a), sum(b), sum(x and not y for x, y in zip(a, b, strict=True)),
                   sum(y and not x for x, y in zip(a, b, strict=True)))

    @property
    def difference(self) -> float:
        """Scoring rate under A minus under B."""
        return (self.scored_a - self.scored_b) / self.trials

    @property
    def p_value(self) -> float:
        return mcnemar_p(self.only_a, self.only_b)

    def to_json(self) -> dict:
        return {"trials": self.trials, "scored_a": self.scored_a, "scored_b": self.scored_b,
                "only_a": self.only_a, "only_b": self.only_b, "difference": self.difference,
                "mcnemar_p": self.p_value}
