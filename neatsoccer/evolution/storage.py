"""Checkpoints: the pickled state and a JSON manifest, each written atomically.

Every file a run writes goes through :func:`neatsoccer.atomic.atomic_write`, so a run killed at
any point leaves either the old file or the new one, never half of one.

A checkpoint is two files: ``gen-NNNNN.pkl`` (the pickled state; pickle is what resuming
neat-python objects needs) and, written after it, ``gen-NNNNN.json``, a manifest with the
format, version, generation and the pickle's SHA-256. A checkpoint counts only once its
manifest exists and the digest matches.
"""

from __future__ import annotations

import hashlib
import json
import pickle
from pathlib import Path
from typing import Any

from neatsoccer.atomic import atomic_write, atomic_write_text
from neatsoccer.errors import NeatsoccerError

CHECKPOINT_FORMAT = "neatsoccer-checkpoint"
CHECKPOINT_VERSION = 1


class CheckpointError(NeatsoccerError):
    """A checkpoint is missing, corrupt, foreign or of an unsupported version."""


def checkpoint_paths(folder: Path, generation: int) -> tuple[Path, Path]:
    stem = f"gen-{generation:05d}"
    return folder / f"{stem}.pkl", folder / f"{stem}.json"


def save_checkpoint(folder: Path, generation: int, state: dict[str, Any], keep: int) -> Path:
    """Write the checkpoint for the start of ``generation``; keep the newest ``keep``."""
    blob = pickle.dumps(state, protocol=pickle.HIGHEST_PROTOCOL)
    data_path, manifest_path = checkpoint_paths(folder, generation)
    atomic_write(data_path, blob)
    manifest = {"format": CHECKPOINT_FORMAT, "version": CHECKPOINT_VERSION,
                "generation": generation, "data": data_path.name,
                "sha256": hashlib.sha256(blob).hexdigest(), "bytes": len(blob)}
    try:
        atomic_write_text(manifest_path, json.dumps(manifest, indent=1) + "\n")
    except OSError:
        if not manifest_path.exists():  # data without a manifest never counts: leave none
            data_path.unlink(missing_ok=True)
        raise
    for old in list_checkpoints(folder)[:-keep]:
        for stale in checkpoint_paths(folder, old):
            stale.unlink(missing_ok=True)
    return manifest_path


def list_checkpoints(folder: Path) -> list[int]:
    """Generations with a manifest, oldest first."""
    generations = []
    for manifest in Path(folder).glob("gen-*.json"):
        try:
            generations.append(int(manifest.stem.removeprefix("gen-")))
        except ValueError:
            continue
    return sorted(generations)


def load_checkpoint(manifest_path: Path) -> dict[str, Any]:
    """Read and verify one checkpoint; any problem is a CheckpointError naming the file."""
    try:
        manifest = json.loads(Path(manifest_path).read_text())
    except FileNotFoundError:
        raise CheckpointError(f"{manifest_path}: no such checkpoint") from None
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise CheckpointError(f"{manifest_path}: not a checkpoint manifest ({exc})") from None
    found = manifest.get("format") if isinstance(manifest, dict) else None
    if found != CHECKPOINT_FORMAT:
        raise CheckpointError(f"{manifest_path}: format = {found!r}: not a neatsoccer "
                              "checkpoint")
    if manifest.get("version") != CHECKPOINT_VERSION:
        raise CheckpointError(f"{manifest_path}: version = {manifest.get('version')!r}: "
                              f"this neatsoccer reads checkpoint version {CHECKPOINT_VERSION}")
    data_path = Path(manifest_path).with_name(str(manifest.get("data")))
    try:
        blob = data_path.read_bytes()
    except OSError:
        raise CheckpointError(f"{data_path}: checkpoint data is missing") from None
    if hashlib.sha256(blob).hexdigest() != manifest.get("sha256"):
        raise CheckpointError(f"{data_path}: checkpoint data is corrupt (SHA-256 differs from "
                              f"its manifest); delete {Path(manifest_path).name} to resume from "
                              "the one before")
    try:
        state = pickle.loads(blob)
    except Exception as exc:
        raise CheckpointError(f"{data_path}: cannot unpickle checkpoint ({exc})") from None
    if not isinstance(state, dict) or state.get("generation") != manifest.get("generation"):
        raise CheckpointError(f"{data_path}: checkpoint does not match its manifest")
    return state


def latest_checkpoint(folder: Path) -> dict[str, Any] | None:
    """The newest checkpoint's state, or None if the run has none."""
    generations = list_checkpoints(folder)
    if not generations:
        return None
    return load_checkpoint(checkpoint_paths(folder, generations[-1])[1])
