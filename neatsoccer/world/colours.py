"""The colour names a world may use, with the RGB a camera and the renderer draw them in.

Colours are part of the world's contract with vision: each robot, the ball and each goal has a
colour that the camera's blob extraction looks for. Two things of one colour would merge into one
blob, so a world may not reuse a colour (walls excepted).
"""

from __future__ import annotations

# RGB, 0-255. Chosen far apart in hue so that blob extraction with a tolerance separates them.
PALETTE: dict[str, tuple[int, int, int]] = {
    "red": (220, 30, 30),
    "green": (30, 190, 60),
    "grey": (128, 128, 128),
    "yellow": (235, 220, 30),
    "blue": (30, 60, 220),
    "purple": (150, 40, 190),
    "orange": (245, 140, 20),
    "cyan": (20, 200, 210),
    "white": (235, 235, 235),
    "black": (20, 20, 20),
}

ROLE_COLOURS: dict[str, str] = {"player": "green", "defender": "grey", "goalie": "yellow"}
"""Default camera colour per role, as in the study (ball red, player's goal blue)."""

ROLES: tuple[str, ...] = ("player", "defender", "goalie")


def valid_colours() -> str:
    """The valid colour names, for error messages."""
    return ", ".join(PALETTE)
