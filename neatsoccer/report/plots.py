"""``plot``: PNG plots of a run from its statistics file (and, for the tournament, its
per-generation champion files)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from neatsoccer.errors import NeatsoccerError
from neatsoccer.evolution.stats import GenerationStats, read_statistics

ROLE_COLOURS = {"player": "tab:green", "defender": "tab:grey"}


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def plot_run(run_dir: str | Path, out_dir: str | Path | None = None) -> list[Path]:
    """fitness.png (best and mean with the spread, per role), species.png, and one
    terms-<role>.png per role (the mean of every fitness term). Returns the files written."""
    stats = read_statistics(run_dir)
    if not stats:
        raise NeatsoccerError(f"{run_dir}: the statistics file is empty")
    out = Path(out_dir) if out_dir else Path(run_dir) / "plots"
    out.mkdir(parents=True, exist_ok=True)
    plt = _pyplot()
    generations = [line.generation for line in stats]
    roles = list(stats[0].roles)
    written = []

    figure, axes = plt.subplots(len(roles), 1, figsize=(8, 3.2 * len(roles)), squeeze=False)
    for axis, role in zip(axes[:, 0], roles, strict=True):
        fitness = [line.roles[role].fitness for line in stats]
        mean = [f.mean for f in fitness]
        std = [f.std for f in fitness]
        colour = ROLE_COLOURS.get(role, "tab:blue")
        axis.plot(generations, [f.best for f in fitness], color=colour, label="best")
        axis.plot(generations, mean, color=colour, linestyle="--", label="mean")
        axis.fill_between(generations, [m - s for m, s in zip(mean, std, strict=True)],
                          [m + s for m, s in zip(mean, std, strict=True)], color=colour,
                          alpha=0.2, label="mean ± std")
        axis.set_title(f"{role} fitness")
        axis.set_xlabel("generation")
        axis.legend(loc="upper left", fontsize=8)
    written.append(_save(figure, out / "fitness.png", plt))

    figure, axis = plt.subplots(figsize=(8, 3))
    for role in roles:
        axis.plot(generations, [line.roles[role].species for line in stats],
                  color=ROLE_COLOURS.get(role, "tab:blue"), label=role)
    axis.set_title("species")
    axis.set_xlabel("generation")
    axis.legend(fontsize=8)
    written.append(_save(figure, out / "species.png", plt))

    for role in roles:
        names = list(stats[-1].roles[role].terms)
        figure, axis = plt.subplots(figsize=(8, 3.5))
        for name in names:
            axis.plot(generations, [_term_mean(line, role, name) for line in stats],
                      label=name)
        axis.set_title(f"{role} fitness terms (population mean)")
        axis.set_xlabel("generation")
        if names:
            axis.legend(fontsize=7, ncol=2)
        written.append(_save(figure, out / f"terms-{role}.png", plt))
    return written


def _term_mean(line: GenerationStats, role: str, name: str) -> float:
    """The population mean of a fitness term in a line (0 where the line lacks the term)."""
    term = line.roles[role].terms.get(name)
    return 0.0 if term is None else term.mean


def _save(figure: Any, path: Path, plt: Any) -> Path:
    from matplotlib.ticker import MaxNLocator

    for axis in figure.axes:
        if axis.get_xlabel() == "generation":
            axis.xaxis.set_major_locator(MaxNLocator(integer=True))
    figure.tight_layout()
    try:
        figure.savefig(path, dpi=100)
    except OSError as exc:
        raise NeatsoccerError(f"{path}: cannot write the plot ({exc.strerror})") from None
    finally:
        plt.close(figure)
    return path


def plot_tournament(matrix: Sequence[Sequence[float | None]], generations: Sequence[int],
                    path: Path, title: str) -> Path:
    """A CIAO heat map: row i is generation i's player champion, column j generation j's
    defender champion (j <= i), the cell the player's scoring rate."""
    plt = _pyplot()
    import numpy as np

    data = np.array([[np.nan if v is None else v for v in row] for row in matrix], dtype=float)
    figure, axis = plt.subplots(figsize=(6.5, 5.5))
    image = axis.imshow(data, origin="lower", vmin=0.0, vmax=1.0, cmap="viridis")
    ticks = list(range(len(generations)))
    step = max(1, len(ticks) // 10)
    axis.set_xticks(ticks[::step], [str(generations[t]) for t in ticks[::step]])
    axis.set_yticks(ticks[::step], [str(generations[t]) for t in ticks[::step]])
    axis.set_xlabel("defender champion of generation")
    axis.set_ylabel("player champion of generation")
    axis.set_title(title, fontsize=10)
    figure.colorbar(image, ax=axis, label="player scoring rate")
    return _save(figure, path, plt)
