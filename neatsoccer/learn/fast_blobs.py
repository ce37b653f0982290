"""A row-reading twin of the ``blobs`` and ``blobs_edges`` encoders, for the environment faces.

:meth:`BlobsEncoder.encode <neatsoccer.control.encoders.BlobsEncoder.encode>` reads one
:class:`~neatsoccer.vision.blobs.Blob` record per target, which costs more than the rest of an
environment step. This reads the camera's rows once and computes the same inputs from the same
floats, so the result is identical (tested on every tick of trials); the encoders with state
(``blobs_edges_motion``, ``blobs_edges_met``) and ``paper7`` keep their own ``encode``.

With numba, :func:`compiled_rows_encoder` computes the same inputs, float32 as a learner gets
them, in one compiled call (:func:`neatsoccer.learn.compiled.observe_blobs`; tested every tick
against this one).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from neatsoccer.control.encoders import BlobsEncoder, Encoder
from neatsoccer.control.protocol import Observation
from neatsoccer.kernels import Kernels, default_kernels

RowsEncoder = Callable[[Observation], list[float]]


def rows_encoder(encoder: Encoder, colours: tuple[str, ...]) -> RowsEncoder | None:
    """The twin of ``encoder`` for a camera of ``colours``, or None where there is none (then
    call ``encoder.encode``)."""
    if type(encoder) is not BlobsEncoder:
        return None
    index = {name: i for i, name in enumerate(colours)}
    plan = tuple((index.get(colour), prefix in encoder.edges) for prefix, colour in
                 encoder.targets)
    sqrt = math.sqrt

    def encode(observation: Observation) -> list[float]:
        blobs = observation.blobs
        if blobs is None:
            raise ValueError(f"the {encoder.name} encoder needs a camera on "
                             f"{observation.robot!r}")
        rows = blobs.rows.tolist()
        inputs: list[float] = []
        for row, edges in plan:
            if row is not None and rows[row][0]:
                seen, x, _, width, _, area = rows[row]
                inputs += (x, sqrt(area), 1.0)
                if edges:
                    inputs += (x - width, x + width)
            else:
                inputs += (0.0, 0.0, 0.0, 0.0, 0.0) if edges else (0.0, 0.0, 0.0)
        inputs.append(1.0 if observation.breakbeam else 0.0)
        inputs.append(1.0 if observation.stalled else 0.0)
        return inputs

    return encode


class CompiledRowsEncoder:
    """The twin of a ``blobs`` or ``blobs_edges`` encoder in one compiled call: called with a
    camera's (C, 6) rows, the breakbeam and the stall flag, it gives the inputs
    :func:`rows_encoder` gives, as a new float32 array."""

    def __init__(self, encoder: BlobsEncoder, colours: tuple[str, ...]) -> None:
        from neatsoccer.learn.compiled import observe_blobs

        index = {name: i for i, name in enumerate(colours)}
        self._observe = observe_blobs
        self.plan = np.array([[index.get(colour, -1) for _, colour in encoder.targets],
                              [prefix in encoder.edges for prefix, _ in encoder.targets]],
                             dtype=np.int64)
        """(2, T) per target its camera row (-1 where the camera lacks its colour), then 1
        where it has edge inputs."""
        self.size = len(encoder.input_names)
        """The observation's length."""
        self._values = np.empty(self.size)

    def __call__(self, rows: np.ndarray, breakbeam: bool, stalled: bool) -> np.ndarray:
        observation = np.empty(self.size, dtype=np.float32)
        self._observe(rows, self.plan, breakbeam, stalled, self._values, observation)
        return observation


def compiled_rows_encoder(encoder: Encoder, colours: tuple[str, ...],
                          kernels: Kernels | None = None) -> CompiledRowsEncoder | None:
    """The compiled twin of ``encoder`` for a camera of ``colours``, or None where there is
    none (an encoder :func:`rows_encoder` does not twin, or ``kernels`` (default
    :func:`~neatsoccer.kernels.default_kernels`) ``numpy``)."""
    if type(encoder) is not BlobsEncoder or (kernels or default_kernels()) != "numba":
        return None
    return CompiledRowsEncoder(encoder, colours)
