"""Fitness: pure functions of a Trace. Never imports pymunk, cv2 or neat."""

from neatsoccer.fitness.trace import BLOB_FIELDS, Trace

__all__ = ["BLOB_FIELDS", "Trace"]
