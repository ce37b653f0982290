"""``replay``: play trials with evolved (or scripted) controllers and film them.

Trial t of a replay uses scenario seed ``seed + t``, the same scenario ``neatsoccer trial
--seed`` plays. Each frame is the top-down view with every camera's cone and the player's camera
image with its blobs (the study's Fig. 2); the first frame of a trial is its start, the last
its end. The output's extension picks the format: ``.mp4`` (OpenCV) or ``.gif`` (Pillow).
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import cv2
import numpy as np

from neatsoccer.control.protocol import Controller
from neatsoccer.errors import NeatsoccerError
from neatsoccer.fitness.trace import Trace
from neatsoccer.sim.trial import TrialOptions, run_trial
from neatsoccer.vision.camera import Camera
from neatsoccer.vision.render import render_scene
from neatsoccer.world.spec import WorldSpec
from neatsoccer.world.state import WorldView

FORMATS = (".mp4", ".gif")
MAX_SCALE = 4.0
"""Frame scale: at 4 a frame is about 2,400 pixels wide already."""


@dataclass(frozen=True)
class ReplayOptions:
    trials: int = 1
    seed: int = 0
    ticks: int = 250
    act_every: Mapping[str, int] | None = None
    inset: str | None = None
    """Robot whose camera image is shown beside the field (default: the player)."""
    frame_every: int = 1
    """Keep every k-th frame (GIFs get large)."""
    scale: float = 1.0
    """Scale of the frames (0.5 halves width and height)."""

    def __post_init__(self) -> None:
        if not 0 < self.scale <= MAX_SCALE:  # also false for NaN
            raise NeatsoccerError(f"scale = {self.scale!r}: must be > 0 and <= {MAX_SCALE:g} "
                                  "(1: full size, 0.5: half)")
        for key in ("trials", "ticks", "frame_every"):
            if getattr(self, key) < 1:
                raise NeatsoccerError(f"{key} = {getattr(self, key)!r}: must be >= 1")


def check_output(out: Path) -> None:
    """Fail early, before any trial is played, on a bad or unwritable output path."""
    if out.suffix.lower() not in FORMATS:
        raise NeatsoccerError(f"{out}: a replay is a video or an animation; give a .mp4 or "
                              ".gif file name")
    folder = out.parent if str(out.parent) else Path(".")
    if not folder.is_dir():
        raise NeatsoccerError(f"{out}: cannot write the replay (no folder {folder})")
    if not os.access(folder, os.W_OK) or (out.exists() and not os.access(out, os.W_OK)):
        raise NeatsoccerError(f"{out}: cannot write the replay (permission denied)")


class _Filmer:
    """A trial observer that renders frames."""

    def __init__(self, cameras: Mapping[str, Camera], inset: str | None, caption: str,
                 every: int, scale: float) -> None:
        self.cameras = cameras
        self.insets = [inset] if inset in cameras else []
        self.caption = caption
        self.every = every
        self.scale = scale
        self.frames: list[np.ndarray] = []
        self._count = 0

    def __call__(self, view: WorldView, blobs: Mapping[str, Any] | None) -> None:
        keep = self._count % self.every == 0 or blobs is None  # always keep the final frame
        self._count += 1
        if not keep:
            return
        frame = render_scene(view, self.cameras, self.insets)
        cv2.putText(frame, f"{self.caption}  t = {view.time:4.1f} s", (10, 22),
                    cv2.FONT_HERSHEY_SIMPLEX, 0.55, (20, 20, 20), 1, cv2.LINE_AA)
        if self.scale != 1.0:
            frame = cv2.resize(frame, None, fx=self.scale, fy=self.scale,
                               interpolation=cv2.INTER_AREA)
        self.frames.append(frame)


def play_and_film(spec: WorldSpec, controllers: Mapping[str, Controller],
                  cameras: Mapping[str, Camera], options: ReplayOptions,
                  film: bool = True) -> tuple[list[Trace], list[np.ndarray]]:
    """Play the replay's trials; returns their traces and (if ``film``) the frames."""
    traces, frames = [], []
    inset = options.inset or next((r.name for r in spec.robots if r.role == "player"), None)
    for trial in range(options.trials):
        seed = options.seed + trial
        filmer = _Filmer(cameras, inset, f"{spec.id}  seed {seed}", options.frame_every,
                         options.scale) if film else None
        trace = run_trial(spec, seed, controllers, cameras,
                          TrialOptions(ticks=options.ticks, act_every=options.act_every or {}),
                          observer=filmer)
        traces.append(trace)
        if filmer is not None:
            frames.extend(filmer.frames)
    return traces, frames


def write_video(frames: list[np.ndarray], out: Path, fps: float) -> Path:
    """Write BGR frames (all the same size) as MP4 or GIF, by ``out``'s extension.

    The file is written beside ``out`` under a temporary name and renamed over it at the end,
    so a write that fails (a full disk, a folder made read-only) leaves no half video and any
    older file of that name as it was; the error names ``out``."""
    if not frames:
        raise NeatsoccerError(f"{out}: no frames to write")
    out = Path(out)
    temporary = out.with_name(f".{out.stem}.{os.getpid()}.tmp{out.suffix}")
    try:
        _write_frames(frames, out, temporary, fps)
        if not temporary.is_file() or temporary.stat().st_size == 0:
            raise NeatsoccerError(f"{out}: writing the replay produced no file")
        os.replace(temporary, out)
    except OSError as exc:
        raise NeatsoccerError(f"{out}: cannot write the replay ({exc.strerror or exc})") \
            from None
    finally:
        temporary.unlink(missing_ok=True)
    return out


def _write_frames(frames: list[np.ndarray], out: Path, temporary: Path, fps: float) -> None:
    height, width = frames[0].shape[:2]
    if out.suffix.lower() == ".mp4":
        writer = cv2.VideoWriter(str(temporary), cv2.VideoWriter_fourcc(*"mp4v"), fps,
                                 (width, height))
        if not writer.isOpened():
            raise NeatsoccerError(f"{out}: OpenCV cannot open an MP4 writer here")
        for frame in frames:
            writer.write(frame)
        writer.release()
    else:
        from PIL import Image

        images = [Image.fromarray(cv2.cvtColor(f, cv2.COLOR_BGR2RGB)) for f in frames]
        palette = images[0].quantize(colors=128, method=Image.Quantize.MEDIANCUT)
        quantized = [im.quantize(palette=palette, dither=Image.Dither.NONE) for im in images]
        quantized[0].save(temporary, format="GIF", save_all=True, append_images=quantized[1:],
                          loop=0, duration=round(1000 / fps), optimize=False)
