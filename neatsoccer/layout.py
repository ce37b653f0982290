"""Record layouts shared across layers (plain names, no behaviour).

``BLOB_FIELDS`` is the column order of a camera blob row: vision produces such rows, the Trace
records them and fitness reads them. It lives here, below both, so that neither has to import
the other.
"""

BLOB_FIELDS: tuple[str, ...] = ("seen", "x", "y", "width", "height", "area")
"""Columns of a blob row. ``seen`` is 0 or 1; ``x`` and ``y`` are the blob centre in [-1, 1]
(x = -1 the image's left edge, +1 its right edge; y = -1 the top, +1 the bottom); ``width`` and
``height`` are the bounding box as fractions of the image's width and height; ``area`` is the
blob's pixel count as a fraction of the image. An unseen blob is all zeros."""
