"""neatsoccer: evolve robot-soccer controllers with NEAT.

The package is layered (see the design notes in the repository): ``world`` (pymunk physics) at
the bottom, then ``vision``, ``control``, ``fitness``, the trial runner, ``evolution`` and the
command line on top. Lower layers never import higher ones.
"""

__version__ = "0.1.0"
