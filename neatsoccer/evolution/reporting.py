"""Console output for a run: a progress bar on a terminal, one plain line per generation
otherwise. A subscriber of the loop (see :mod:`neatsoccer.evolution.loop`)."""

from __future__ import annotations

import sys
from typing import Any, TextIO

from neatsoccer.evolution.stats import GenerationStats


def _goals_in_matches(goals: int, matches: int) -> str:
    """``6 goals in 3 matches`` (a count and a count, not a fraction)."""
    return (f"{goals} goal{'' if goals == 1 else 's'} in {matches} "
            f"match{'' if matches == 1 else 'es'}")


def generation_summary(line: GenerationStats | dict[str, Any], generations: int) -> str:
    """``gen 3/30  player best 812.0 mean 401.2 sp 3, champion 1 goal in 3 matches
    defender ...  2.1 s``; with re-judged champions, ``..., champion 1 goal in 3 matches,
    rejudged 7 goals in 12 matches`` (the champion's goals in its extra matches). ``line``:
    a statistics line, as a record or as its JSON."""
    record = line if isinstance(line, GenerationStats) else GenerationStats.from_json(line)
    parts = [f"gen {record.generation + 1}/{generations}"]
    for role, stats in record.roles.items():
        fitness, champion = stats.fitness, stats.champion
        text = (f"{role} best {fitness.best:.1f} mean {fitness.mean:.1f} "
                f"sp {stats.species}, champion "
                f"{_goals_in_matches(champion.goals, champion.matches)}")
        if champion.rejudged is not None:
            judged = champion.rejudged
            text += f", rejudged {_goals_in_matches(judged.goals_for, judged.matches)}"
        parts.append(text)
    parts.append(f"goalie {record.goalie}")
    parts.append(f"{record.wall_time_s:.1f} s")
    if record.stopped_early:
        parts.append("(plateau: stopping)")
    return "  ".join(parts)


class ConsoleReporter:
    """Prints progress to ``stream`` (stderr by default, so stdout stays for results)."""

    def __init__(self, stream: TextIO | None = None, quiet: bool = False,
                 progress_bar: bool | None = None) -> None:
        self.stream = stream or sys.stderr
        self.quiet = quiet
        self.progress_bar = self.stream.isatty() if progress_bar is None else progress_bar
        self._bar: Any = None

    def on_start(self, run: Any) -> None:
        if self.quiet:
            return
        config = run.config
        done = run.state.generation
        worlds = "+".join(w.id for w in (run.experiment.world, *run.experiment.more_worlds))
        print(f"neatsoccer: {config.name} in {run.run_dir} (world {worlds}, "
              f"seed {config.seed}, {', '.join(config.evolved)}, backend "
              f"{run.backend_options['kind']}" + (f", resuming at generation {done}" if done
                                                  else "") + ")", file=self.stream)
        if self.progress_bar:
            from tqdm import tqdm

            self._bar = tqdm(total=config.generations, initial=done, unit="gen",
                             file=self.stream, dynamic_ncols=True)

    def on_generation(self, run: Any, line: dict[str, Any]) -> None:
        if self.quiet:
            return
        text = generation_summary(line, run.config.generations)
        if self._bar is not None:
            self._bar.set_postfix_str(text.split("  ", 1)[1], refresh=False)
            self._bar.update(1)
        else:
            print(text, file=self.stream, flush=True)

    def on_final(self, run: Any, record: Any) -> None:
        """The final selection's choice per role (``record``: a FinalSelection)."""
        if self.quiet:
            return
        for role, found in record.roles.items():
            mine = found.chosen_candidate
            what = "scored_in" if role == "player" else "conceded_in"
            rates = ", ".join(f"{label} {getattr(c, what)}/{c.matches}"
                              for label, c in mine.conditions.items())
            print(f"final selection: {role} of generation {found.generation + 1} (of "
                  f"{len(found.candidates)} candidates); {what.replace('_', ' ')} {rates}",
                  file=self.stream, flush=True)

    def on_end(self, run: Any) -> None:
        if self._bar is not None:
            self._bar.close()
            self._bar = None
        if not self.quiet:
            print(f"neatsoccer: done after {run.state.generation} generations; champions in "
                  f"{run.run_dir / 'champions'}", file=self.stream)
