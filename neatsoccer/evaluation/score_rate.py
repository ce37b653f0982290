"""Seed 000's score-rate: a game's result from both teams' scores, in [-1, 1].

Section IV, Equation 1 (the scanned text is damaged; its cases read as follows):

    score-rate = (own - opp) / own    if own > opp
               = -(opp - own) / opp   if own < opp
               = 0                    otherwise

that is ``(own - opp) / max(own, opp)``: 1 for a game won to nil, -1 for one lost to nil, 0 for
a draw, and in between the winning margin as a share of the winner's goals. neatsoccer's trials
end at the first goal, so one trial's score-rate is 1, -1 or 0, and the mean over trials is the
share of trials won less the share lost.
"""

from __future__ import annotations

import math
from collections.abc import Iterable


def score_rate(own: int, opp: int) -> float:
    """Seed 000's Equation 1 for one game: ``own`` goals for, ``opp`` against."""
    if own < 0 or opp < 0:
        raise ValueError(f"scores {own}, {opp}: must be >= 0")
    if own == opp:
        return 0.0
    return (own - opp) / max(own, opp)


def mean_score_rate(games: Iterable[tuple[int, int]]) -> float:
    """The mean score-rate of ``(own, opp)`` games (the paper's curves plot this mean)."""
    rates = [score_rate(own, opp) for own, opp in games]
    if not rates:
        raise ValueError("mean_score_rate() needs at least one game")
    return math.fsum(rates) / len(rates)
