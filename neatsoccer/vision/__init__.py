"""The robot-eye camera: rendered image + OpenCV blobs, an analytic twin, noise, decay, and the
top-down renderer that replay and snapshots use.

Reads the world only through :class:`~neatsoccer.world.state.WorldView` (never the pymunk
Space); nothing below this layer imports it.

Entry points: ``Camera(CameraSpec(...), robot_name).observe(view, rng) -> Blobs``, and
``CameraRig(spec, robot_names).observe(view, rng) -> {name: Blobs}``, which gives the same blobs
for several robots in about half the time per camera. The analytic mode runs on numba-compiled
kernels when numba imports, several times faster and bit for bit the same
(``NEATSOCCER_NUMBA=0`` forces numpy; see :mod:`neatsoccer.kernels`). Top-down pictures:
``vision.render`` and ``vision.snapshot`` (imported on demand).
"""

from neatsoccer.vision.blobs import Blob, BlobExtractor, Blobs
from neatsoccer.vision.camera import Camera, CameraRig
from neatsoccer.vision.spec import (
    DEFAULT_COLOURS,
    DEFAULT_NOISE,
    NOISE_OFF,
    CameraMode,
    CameraSpec,
    NoiseSpec,
)

__all__ = [
    "DEFAULT_COLOURS", "DEFAULT_NOISE", "NOISE_OFF", "Blob", "BlobExtractor", "Blobs", "Camera",
    "CameraRig",
    "CameraMode", "CameraSpec", "NoiseSpec",
]
