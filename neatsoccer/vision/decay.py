"""Perceptual decay: the last sighting of a colour persists for a while after it is lost.

Werger's soccer robots (seed 003) keep an "afterimage" of the ball for a fixed time after they
lose sight of it, and no part of the system can tell the afterimage from a real sighting. That
one slow-fading percept is their only state, and it carries them through hidden state (the ball
out of the fixed camera's view while orbiting it) and perceptual noise (a dropped frame).
"""

from __future__ import annotations

import numpy as np

from neatsoccer.vision.blobs import SEEN


class Afterimage:
    """Holds each decaying colour's last sighting for ``ticks`` control ticks.

    A colour seen at tick ``t`` and lost afterwards is reported, unchanged, at ticks ``t + 1``
    to ``t + ticks``, and unseen from ``t + ticks + 1``. Call :meth:`reset` at the start of a
    trial; a tick earlier than the last one seen also starts afresh.
    """

    def __init__(self, ticks: int, decaying: np.ndarray) -> None:
        """``ticks``: control ticks of persistence (0: off). ``decaying``: (C,) bool, which
        colour rows decay."""
        if ticks < 0:
            raise ValueError(f"afterimage ticks = {ticks}: must be >= 0")
        self.ticks = ticks
        self.rows = np.flatnonzero(np.asarray(decaying, dtype=bool)).tolist()
        self._memory: dict[int, tuple[int, np.ndarray]] = {}
        self._last_tick: int | None = None

    def reset(self) -> None:
        self._memory.clear()
        self._last_tick = None

    def apply(self, rows: np.ndarray, tick: int) -> np.ndarray:
        """Blob rows (C, 6) at control tick ``tick``, with lost sightings filled in from
        memory. Returns ``rows`` itself when nothing changes, else a new array."""
        if self.ticks == 0 or not self.rows:
            return rows
        if self._last_tick is not None and tick < self._last_tick:
            self.reset()
        self._last_tick = tick
        filled = rows
        for row in self.rows:
            if rows[row, SEEN] > 0:
                self._memory[row] = (tick, rows[row].copy())
                continue
            remembered = self._memory.get(row)
            if remembered is None:
                continue
            seen_at, blob = remembered
            if tick - seen_at <= self.ticks:
                if filled is rows:
                    filled = rows.copy()
                filled[row] = blob
            else:
                del self._memory[row]
        return filled
