"""CameraSpec and NoiseSpec: what a robot's camera is, as frozen dataclasses.

Both load from TOML with :func:`neatsoccer.strict_toml.load_dataclass` (unknown keys and bad
values become errors naming the key), so an experiment file can carry a ``[camera]`` table.

Units: degrees for the field of view (the name says so), pixels, metres, control ticks, and
0-255 intensity units for colours and pixel noise.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from neatsoccer.strict_toml import FieldCheckError
from neatsoccer.vision.colours import max_tolerance
from neatsoccer.world.colours import PALETTE, valid_colours

CameraMode = Literal["image", "analytic"]

DEFAULT_COLOURS: tuple[str, ...] = ("red", "blue", "purple", "green", "grey", "yellow")
"""The study's colour classes: ball red, goals blue (left) and purple (right), robots green
(player), grey (defender) and yellow (goalie). Blob rows come in this order by default."""

TEAM_COLOURS: tuple[str, ...] = (*DEFAULT_COLOURS, "cyan", "orange", "black")
"""The study's classes and the shipped team worlds' other robot colours (docs/guide.md,
"Teams"). With black among them the tolerance boxes stay apart only up to
``colour_tolerance = 29``."""


@dataclass(frozen=True)
class NoiseSpec:
    """The camera's corruptor, drawn from the trial's generator. All zeros is noise-free."""

    pixel_sigma: float = 0.0
    """Standard deviation of Gaussian noise added to every pixel and channel, in 0-255
    intensity units (a discrete normal of 65,536 levels, see :mod:`neatsoccer.vision.noise`).
    Image mode only."""
    colour_jitter: float = 0.0
    """Half-width of a uniform per-frame, per-channel shift of the whole image (lighting), in
    0-255 intensity units. Image mode only."""
    drop_probability: float = 0.0
    """Probability, per frame and colour class, that a seen blob is reported unseen. Both
    modes."""
    blob_jitter_px: float = 0.0
    """Standard deviation, in pixels, of Gaussian jitter on each edge of a blob's bounding box.
    Analytic mode only: its stand-in for the ragged edges pixel noise gives the image mode."""

    def __post_init__(self) -> None:
        for key in ("pixel_sigma", "colour_jitter", "blob_jitter_px"):
            value = getattr(self, key)
            if not value >= 0:
                raise FieldCheckError(key, value, "must be >= 0")
        if self.colour_jitter > 255:
            raise FieldCheckError("colour_jitter", self.colour_jitter, "must be <= 255")
        if not 0.0 <= self.drop_probability <= 1.0:
            raise FieldCheckError("drop_probability", self.drop_probability,
                                  "must be between 0 and 1")

    @property
    def enabled(self) -> bool:
        """Whether any corruption is configured."""
        return (self.pixel_sigma > 0 or self.colour_jitter > 0 or self.drop_probability > 0
                or self.blob_jitter_px > 0)


NOISE_OFF = NoiseSpec()
"""No corruption: unit tests and agreement checks."""

DEFAULT_NOISE = NoiseSpec(pixel_sigma=6.0, colour_jitter=10.0, drop_probability=0.02,
                          blob_jitter_px=0.5)
"""The experiments' default: mild sensor noise and one lost sighting in fifty."""


@dataclass(frozen=True)
class CameraSpec:
    """A fixed, forward-looking pinhole camera on a robot's front bumper (the Pioneer's).

    The image is ``width_px`` x ``height_px`` with square pixels, so the vertical field of view
    follows from the horizontal one (46.8 degrees at the defaults). The camera sits at the
    middle of the robot's front face, ``mount_height_m`` above the floor, looking level.
    """

    mode: CameraMode = "analytic"
    """``analytic`` computes the blobs from geometry (fast, and equal to the image path's on
    noise-free scenes); ``image`` renders pixels and extracts blobs with OpenCV."""
    fov_deg: float = 60.0
    """Horizontal field of view, degrees (the Pioneer's fixed 60-degree camera)."""
    width_px: int = 64
    height_px: int = 48
    range_m: float = 8.0
    """Metres from the camera beyond which nothing is seen (a pixel column's object counts if
    its nearest surface is in range). 8 m spans the 6 x 5.5 m phase-2 field's diagonal."""
    mount_height_m: float = 0.25
    """Metres above the floor; must be below ``wall_height_m``."""
    wall_height_m: float = 0.5
    """Metres: how tall the camera sees walls and goals (the world has no heights yet)."""
    robot_height_m: float = 0.3
    """Metres: how tall the camera sees robots. The ball is seen as tall as it is wide."""
    colour_tolerance: int = 36
    """Per-channel tolerance (0-255) around a class colour within which a pixel belongs to it.
    Must keep the classes' tolerance boxes apart (at most 39 for the default classes)."""
    min_blob_px: int = 2
    """Pixels a colour's largest blob must cover to count as seen (both modes), so a lone
    pixel is never a sighting."""
    colours: tuple[str, ...] = DEFAULT_COLOURS
    """The colour classes, in blob-row order."""
    noise: NoiseSpec = DEFAULT_NOISE
    """The corruptor; the experiments' default is on. Use ``NOISE_OFF`` for exact blobs."""
    decay_ticks: int = 0
    """Perceptual decay: control ticks for which the last sighting of a ``decay_colours``
    blob persists, unchanged, after it is lost. 0 turns decay off."""
    decay_colours: tuple[str, ...] = ("red",)
    """Colour classes that decay (the study: only the ball)."""

    def __post_init__(self) -> None:
        if not 1.0 <= self.fov_deg <= 170.0:
            raise FieldCheckError("fov_deg", self.fov_deg, "must be between 1 and 170 degrees")
        for key in ("width_px", "height_px"):
            value = getattr(self, key)
            if not 2 <= value <= 4096:
                raise FieldCheckError(key, value, "must be between 2 and 4096 pixels")
        for key in ("range_m", "mount_height_m", "wall_height_m", "robot_height_m"):
            value = getattr(self, key)
            if not value > 0:
                raise FieldCheckError(key, value, "must be > 0 metres")
        if self.mount_height_m >= self.wall_height_m:
            raise FieldCheckError("mount_height_m", self.mount_height_m,
                                  f"must be below wall_height_m ({self.wall_height_m}): the "
                                  "camera does not model what lies behind the walls")
        if not self.colours:
            raise FieldCheckError("colours", list(self.colours), "must name at least one colour")
        for i, name in enumerate(self.colours):
            if name not in PALETTE:
                raise FieldCheckError(f"colours[{i}]", name,
                                      f"unknown colour; valid colours: {valid_colours()}")
            if self.colours.index(name) != i:
                raise FieldCheckError(f"colours[{i}]", name, "each colour may appear once")
        limit = max_tolerance(self.colours)
        if not 0 <= self.colour_tolerance <= limit:
            raise FieldCheckError("colour_tolerance", self.colour_tolerance,
                                  f"must be between 0 and {limit} so that the colours "
                                  f"{', '.join(self.colours)} stay apart")
        if self.min_blob_px < 1:
            raise FieldCheckError("min_blob_px", self.min_blob_px, "must be >= 1 pixel")
        if self.decay_ticks < 0:
            raise FieldCheckError("decay_ticks", self.decay_ticks, "must be >= 0 control ticks")
        for i, name in enumerate(self.decay_colours):
            if name not in self.colours:
                raise FieldCheckError(f"decay_colours[{i}]", name,
                                      f"must be one of colours ({', '.join(self.colours)})")

    @property
    def pixels(self) -> int:
        """Pixels per image."""
        return self.width_px * self.height_px
