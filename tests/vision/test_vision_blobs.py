"""Blob extraction with OpenCV on hand-made images, and the Blobs record."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from neatsoccer.fitness.trace import BLOB_FIELDS
from neatsoccer.vision import Blob, BlobExtractor, Blobs
from neatsoccer.vision.blobs import rows_from_boxes
from neatsoccer.vision.colours import bgr

W, H = 64, 48


def blank() -> np.ndarray:
    image = np.empty((H, W, 3), np.uint8)
    image[:] = bgr("floor")
    return image


def extractor(tolerance: int = 36, min_px: int = 2) -> BlobExtractor:
    return BlobExtractor(("red", "blue", "grey"), tolerance, min_px)


def test_a_rectangle_gives_its_exact_box_centre_and_area():
    image = blank()
    image[10:20, 8:24] = bgr("red")  # rows 10-19, columns 8-23
    blob = extractor().extract(image)["red"]
    assert blob == Blob(True, x=(8 + 24) / W - 1, y=(10 + 20) / H - 1, width=16 / W,
                        height=10 / H, area=160 / (W * H))


def test_the_whole_image_and_the_corners_map_to_plus_minus_one():
    image = blank()
    image[:] = bgr("blue")
    blob = extractor().extract(image)["blue"]
    assert (blob.x, blob.y, blob.width, blob.height, blob.area) == (0.0, 0.0, 1.0, 1.0, 1.0)
    corner = blank()
    corner[:2, :2] = bgr("blue")
    blob = extractor().extract(corner)["blue"]
    assert blob.x == pytest.approx(-1 + 2 / W) and blob.y == pytest.approx(-1 + 2 / H)


def test_the_largest_of_several_blobs_wins():
    image = blank()
    image[5:8, 5:8] = bgr("red")  # 9 pixels, first in raster order
    image[30:40, 40:50] = bgr("red")  # 100 pixels
    blob = extractor().extract(image)["red"]
    assert blob.area == 100 / (W * H)
    assert blob.x == pytest.approx((40 + 50) / W - 1)


def test_equal_blobs_go_to_the_higher_then_the_left_one():
    image = blank()
    image[20:24, 40:44] = bgr("red")
    image[10:14, 50:54] = bgr("red")  # higher
    image[10:14, 2:6] = bgr("red")  # as high, further left
    blob = extractor().extract(image)["red"]
    assert blob.x == pytest.approx((2 + 6) / W - 1) and blob.y == pytest.approx(24 / H - 1)


def test_diagonal_neighbours_are_one_blob():
    image = blank()
    for i in range(6):
        image[10 + i, 10 + i] = bgr("grey")
    blob = extractor().extract(image)["grey"]
    assert blob.area == 6 / (W * H) and blob.width == 6 / W and blob.height == 6 / H


def test_colour_tolerance_is_per_channel_and_inclusive():
    red = np.array(bgr("red"), dtype=int)
    for shift, found in ((36, True), (37, False)):
        image = blank()
        image[10:20, 10:20] = np.clip(red + (shift, 0, 0), 0, 255)
        assert extractor(tolerance=36).extract(image)["red"].seen is found


def test_a_blob_below_the_minimum_size_is_unseen():
    image = blank()
    image[3, 3] = bgr("red")
    assert not extractor(min_px=2).extract(image)["red"].seen
    assert extractor(min_px=1).extract(image)["red"].seen
    image[3, 4] = bgr("red")
    assert extractor(min_px=2).extract(image)["red"].seen


def test_other_colours_and_the_background_are_never_a_class():
    image = blank()
    image[: H // 2] = bgr("backdrop")
    for i, colour in enumerate(("white", "purple", "green", "yellow", "orange", "black")):
        image[5 + 6 * i:9 + 6 * i, 5:60] = bgr(colour)
    blobs = extractor().extract(image)
    assert not any(b.seen for b in blobs.values())


def test_extraction_rejects_a_wrong_image():
    with pytest.raises(ValueError, match="uint8 BGR image"):
        extractor().extract(np.zeros((H, W), np.uint8))
    with pytest.raises(ValueError, match="tolerance = 300"):
        BlobExtractor(("red",), 300, 2)


def test_blobs_record():
    rows = np.zeros((3, 6))
    rows[1] = (1, 0.5, -0.25, 0.1, 0.2, 0.01)
    blobs = Blobs(("red", "blue", "grey"), rows)
    assert list(blobs) == ["red", "blue", "grey"] and len(blobs) == 3 and "blue" in blobs
    assert blobs["blue"] == Blob(True, 0.5, -0.25, 0.1, 0.2, 0.01)
    assert blobs["red"] == Blob(False)
    assert blobs.as_array().shape == (3, len(BLOB_FIELDS))
    assert np.array_equal(blobs.as_array(("blue", "red"))[0], rows[1])
    with pytest.raises(ValueError):
        blobs.as_array()[0, 0] = 1.0  # read-only
    with pytest.raises(KeyError, match="'orange'.*red, blue, grey"):
        blobs["orange"]
    with pytest.raises(ValueError, match="shape"):
        Blobs(("red",), np.zeros((2, 6)))
    assert blobs == Blobs(("red", "blue", "grey"), rows.copy())
    assert blobs != Blobs.unseen(("red", "blue", "grey"))
    assert "blue@(+0.50,-0.25)" in repr(blobs)


def test_rows_from_boxes_follow_blob_fields():
    boxes = np.array([[0, 0, W, H, W * H], [10, 4, 3, 2, 1], [10, 4, 3, 2, 5]])
    rows = rows_from_boxes(boxes, W, H, min_blob_px=2)
    assert np.array_equal(rows[0], [1, 0, 0, 1, 1, 1])
    assert np.array_equal(rows[1], np.zeros(6))  # below the minimum: all zeros
    assert rows[2, BLOB_FIELDS.index("x")] == (20 + 3) / W - 1
    assert rows[2, BLOB_FIELDS.index("area")] == 5 / (W * H)


def test_a_blob_read_from_the_rows_is_the_dataclass_own():
    rows = np.array([[1.0, -0.25, 0.5, 0.125, 0.0625, 0.01], [0.0] * 6])
    blobs = Blobs(("red", "blue"), rows)
    red = blobs["red"]
    assert red == Blob(True, -0.25, 0.5, 0.125, 0.0625, 0.01)
    assert type(red.x) is float and red.seen is True
    assert blobs["blue"] == Blob(False)
    assert set(vars(red)) == {f.name for f in dataclasses.fields(Blob)}
    with pytest.raises(dataclasses.FrozenInstanceError):
        red.x = 0.0
