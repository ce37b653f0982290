"""Seed 000's learner: Watkins's Q(lambda) selection among the potential-field behaviours.

Each field player of the learning team chooses, every ``decision_ticks`` control ticks, one of
the behaviours of :mod:`neatsoccer.control.field_play` (attack, defend, support, and in a team
of two or more the two passes) from seed 000's state (:func:`~neatsoccer.control.qpolicy.
encode_state`: the ball's cell, who is closest to the ball, who dominates the ball's cell) and
plays it until its next choice. The team's players share one Q table, as the paper's robots
share their "experience table"; each keeps its own eligibility traces and its own history.

Our reading of the paper (section III; where it is silent, our choice, marked *chosen*):

- **Algorithm**: Q(lambda) [Watkins]. At each decision of robot i, with ``s, a`` its previous
  state and behaviour, ``s'`` its state now and ``a'`` its next behaviour (chosen
  epsilon-greedily from the table as it stands): ``delta = r + gamma max_b Q(s', b) - Q(s, a)``,
  ``e_i(s, a) = 1`` (replacing traces, *chosen*: one table is visited by several robots and
  states repeat for many decisions, where accumulating traces grow without bound),
  ``Q += alpha delta e_i``; then ``e_i *= gamma lambda`` if ``a'`` is greedy, else ``e_i = 0``
  (Watkins's cut after an exploratory step). A goal ends the episode: the last update has no
  bootstrap (``delta = r - Q(s, a)``); running out of ticks bootstraps from the last state. The
  traces are cleared at each episode's start. Robots update in name order.
- **Immediate reward** ``I`` (the paper: "based on whether the last action ... resulted in
  pushing the ball closer to the opponent goal, or one of the teammates or the robot itself
  touching the ball again in the next step"): over the decision's ticks, ``+I`` if the ball
  came at least ``progress`` metres nearer the middle of the goal the team attacks, or a robot
  of the team touched the ball; ``-I`` if the ball went at least ``progress`` metres away from
  it with no touch of the team; 0 otherwise (*chosen*: the threshold, and 0 for a still ball).
- **Delayed reward** ``D`` (the paper: "given after a goal is scored and the last S actions are
  affected ... inversely proportional to their temporal distances from the last action"):
  after a goal, each robot's last ``history`` (state, behaviour) pairs, the most recent first,
  move by ``Q += alpha (+-D) / (j + 1)``, ``j = 0, 1, ...`` (+ for a goal for the team, - for
  one against; own goals count for the team attacking that goal).
- **Exploration**: epsilon-greedy, epsilon falling from ``epsilon`` by the factor
  ``epsilon_decay`` an episode to ``epsilon_min`` (the paper lowers its rate "throughout the
  game" with a constant K, 0.5 < K < 1, that it does not define further; *chosen*: a decay per
  episode). Greedy ties go to the first behaviour. Episode e draws from a Generator seeded by
  ``SeedSequence([LEARN, seed, e])``, and plays trial ``(LEARN, seed, e)`` hashed to an int
  (training scenarios: never a held-out one, which are tuples under ``HELD_OUT``).
- **Settings the paper gives**: the 3 x 3 grid and history ``S = 10`` (its best), Q initialised
  equal (0). *Chosen*: alpha 0.1, gamma 0.9, lambda 0.8, I = 1, D = 10, a decision every 5
  control ticks (0.5 s in the shipped worlds).

So the same seed gives the same Q table bit for bit, and ``N`` episodes straight equal ``N/2``
then ``N/2`` more from the saved table (the episode's draws depend on the seed and its index
only; the traces start empty each episode).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass, fields
from typing import Any

import numpy as np

from neatsoccer.control.field_play import behaviour_action, goal_point
from neatsoccer.control.fields import FieldGains
from neatsoccer.control.qpolicy import Grid, QPolicy, encode_state, greedy, team_actions
from neatsoccer.errors import SpecError
from neatsoccer.evaluation.score_rate import score_rate
from neatsoccer.learn.episode import Episode
from neatsoccer.world.spec import WorldSpec

LEARN = 0x51_4C_41_4D  # "QLAM": the tag of training draws and scenarios
SOURCE = "qlambda"


@dataclass(frozen=True)
class QLambdaSettings:
    """The learner's settings (see the module docstring for which the paper gives)."""

    alpha: float = 0.1
    """Step size of each update."""
    gamma: float = 0.9
    """Discount a decision (``decision_ticks`` control ticks)."""
    lam: float = 0.8
    """Trace decay (lambda)."""
    epsilon: float = 0.3
    """Exploration rate of the first episode."""
    epsilon_decay: float = 0.98
    """Factor an episode on the exploration rate."""
    epsilon_min: float = 0.05
    """Floor of the exploration rate."""
    immediate: float = 1.0
    """I: the immediate reward or punishment of a decision."""
    delayed: float = 10.0
    """D: the delayed reward or punishment of a goal."""
    history: int = 10
    """S: decisions a goal's delayed reward reaches back over, per robot."""
    progress: float = 0.05
    """Metres the ball must come nearer (or go further from) the goal attacked to count."""
    decision_ticks: int = 5
    """Control ticks a chosen behaviour is played before the next choice."""
    grid_columns: int = 3
    grid_rows: int = 3
    ticks: int = 250
    """Control ticks an episode (a goal ends it sooner)."""

    def __post_init__(self) -> None:
        for name in ("alpha", "gamma", "lam", "epsilon", "epsilon_decay", "epsilon_min"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and 0.0 <= value <= 1.0):
                raise SpecError(SOURCE, name, value, "must be a number in [0, 1]")
        for name in ("immediate", "delayed", "progress"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0):
                raise SpecError(SOURCE, name, value, "must be a finite number >= 0")
        for name in ("history", "decision_ticks", "grid_columns", "grid_rows", "ticks"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < 1:
                raise SpecError(SOURCE, name, value, "must be a whole number >= 1")

    @property
    def grid(self) -> Grid:
        return Grid(self.grid_columns, self.grid_rows)

    def epsilon_at(self, episode: int) -> float:
        """The exploration rate of episode ``episode`` (0 the first)."""
        return max(self.epsilon_min, self.epsilon * self.epsilon_decay ** episode)

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> QLambdaSettings:
        known = {f.name for f in fields(cls)}
        unknown = [k for k in data if k not in known]
        if unknown:
            raise SpecError(SOURCE, unknown[0], data[unknown[0]], "unknown setting")
        return cls(**data)


class QLambda:
    """The table, the traces and the update rule, apart from any world (so a hand-made
    sequence of states and rewards can check the numbers)."""

    def __init__(self, states: int, actions: int, settings: QLambdaSettings,
                 table: np.ndarray | None = None) -> None:
        self.settings = settings
        self.table = np.zeros((states, actions)) if table is None else \
            np.array(table, dtype=float)
        self.traces: dict[str, np.ndarray] = {}

    def start_episode(self, robots: Sequence[str]) -> None:
        """Clear every robot's traces."""
        self.traces = {r: np.zeros_like(self.table) for r in robots}

    def choose(self, state: int, rng: np.random.Generator, epsilon: float) -> tuple[int, bool]:
        """An epsilon-greedy behaviour for ``state`` and whether it is a greedy one. Draws one
        uniform number, and one integer when it explores."""
        best = greedy(self.table[state])
        if rng.random() < epsilon:
            action = int(rng.integers(self.table.shape[1]))
            return action, action == best
        return best, True

    def update(self, robot: str, state: int, action: int, reward: float,
               next_state: int | None, next_greedy: bool) -> float:
        """Watkins's Q(lambda) step for ``robot``; ``next_state`` None for a terminal step.
        Returns the TD error."""
        s = self.settings
        q = self.table
        target = reward if next_state is None else reward + s.gamma * float(
            np.max(q[next_state]))
        delta = target - q[state, action]
        trace = self.traces[robot]
        trace[state, action] = 1.0
        q += s.alpha * delta * trace
        if next_state is None or not next_greedy:
            trace[:] = 0.0
        else:
            trace *= s.gamma * s.lam
        return delta

    def reward_history(self, history: Sequence[tuple[int, int]], sign: float) -> None:
        """The delayed reward of a goal over one robot's last ``history`` decisions."""
        s = self.settings
        recent = list(history)[-s.history:]
        for j, (state, action) in enumerate(reversed(recent)):
            self.table[state, action] += s.alpha * sign * s.delayed / (j + 1)


def learning_team(spec: WorldSpec, team: str) -> tuple[str, ...]:
    """The field players (not goalies) of ``team``, in the world's order."""
    if team not in spec.teams:
        raise SpecError(SOURCE, "team", team, f"no such team in world {spec.id}; teams: "
                                              f"{', '.join(spec.teams)}")
    players = tuple(r.name for r in spec.robots if r.attacks == team and r.role != "goalie")
    if not players:
        raise SpecError(SOURCE, "team", team, f"has no field player in world {spec.id}")
    return players


def opponents_playing(spec: WorldSpec, team: str, opponent: str) -> dict[str, str]:
    """The scripts of the robots that do not learn: ``opponent`` for every field player of
    the other team(s), ``goalie`` for every goalie."""
    return {r.name: "goalie" if r.role == "goalie" else opponent
            for r in spec.robots if r.attacks != team or r.role == "goalie"}


def training_seed(seed: int, episode: int) -> int:
    """The trial seed of training episode ``episode``."""
    return int(np.random.SeedSequence([LEARN, seed, episode]).generate_state(2, np.uint64)[0]
               % (2 ** 63))


@dataclass(frozen=True)
class EpisodeResult:
    """One training episode: goals for and against the learning team, ticks, exploration."""

    episode: int
    goals_for: int
    goals_against: int
    ticks: int
    epsilon: float

    @property
    def score_rate(self) -> float:
        return score_rate(self.goals_for, self.goals_against)


def training_opponents(opponent: str) -> tuple[str, ...]:
    """The opponents of a training run: ``opponent`` names one controller, or several separated
    by commas (``stop,chase``), which take turns by episode: episode e plays the (e mod n)-th."""
    names = tuple(name.strip() for name in opponent.split(","))
    if not opponent.strip() or any(not name for name in names):
        raise SpecError(SOURCE, "opponent", opponent,
                        "name a controller, or several separated by commas (stop,chase)")
    return names


class QLambdaTrainer:
    """Trains seed 000's learner in ``world`` for ``team`` against ``opponent`` (a controller
    name, or several separated by commas that take turns by episode: see
    :func:`training_opponents`), through the environment face
    (:class:`~neatsoccer.learn.episode.Episode`, rewards off and no camera: the learner
    computes its state and rewards from the global view)."""

    def __init__(self, spec: WorldSpec, opponent: str = "stop", team: str = "left",
                 seed: int = 0, settings: QLambdaSettings | None = None,
                 table: np.ndarray | None = None) -> None:
        self.spec = spec
        self.team = team
        self.opponent = opponent
        self.seed = seed
        self.settings = settings or QLambdaSettings()
        self.agents = learning_team(spec, team)
        self.actions = team_actions(spec, team)
        self.grid = self.settings.grid
        self.learner = QLambda(self.grid.states, len(self.actions), self.settings, table)
        self.opponents = training_opponents(opponent)
        self.envs = [Episode(spec, agents=self.agents,
                             scripted=opponents_playing(spec, team, name),
                             encoder=None, rewards=False, ticks=self.settings.ticks,
                             stop_on_goal=True) for name in self.opponents]
        """One environment an opponent, in turn by episode."""
        self.gains = FieldGains()

    def play_episode(self, episode: int) -> EpisodeResult:
        """Train on episode ``episode`` (its scenario and draws depend on the seed and this
        index only)."""
        s, learner = self.settings, self.learner
        env = self.envs[episode % len(self.envs)]
        epsilon = s.epsilon_at(episode)
        rng = np.random.default_rng(np.random.SeedSequence([LEARN, self.seed, episode]))
        env.reset(seed=training_seed(self.seed, episode))
        trial = env.trial
        agents = self.agents
        team = set(r.name for r in self.spec.robots if r.attacks == self.team)
        learner.start_episode(agents)
        pending: dict[str, tuple[int, int]] = {}
        history: dict[str, list[tuple[int, int]]] = {a: [] for a in agents}
        playing: dict[str, str] = {}
        start_distance = 0.0
        touched = False
        aim = goal_point(trial.view, self.team)
        ended_by_goal = False
        while True:
            view = trial.view
            if trial.tick % s.decision_ticks == 0:
                distance = math.hypot(view.ball.x - aim[0], view.ball.y - aim[1])
                reward = self._immediate(start_distance - distance, touched)
                for agent in agents:
                    state = encode_state(view, view.robots[agent], self.grid)
                    action, is_greedy = learner.choose(state, rng, epsilon)
                    if agent in pending:
                        learner.update(agent, *pending[agent], reward, state, is_greedy)
                    pending[agent] = (state, action)
                    history[agent].append((state, action))
                    playing[agent] = self.actions[action]
                start_distance, touched = distance, False
            actions = {a: behaviour_action(playing[a], trial.observation(a), self.gains)
                       for a in agents}
            _, _, ended_by_goal, truncated = env.step(actions)
            view = trial.view
            touched = touched or any(view.robots[n].touching_ball for n in team)
            if ended_by_goal or truncated:
                break
        goals = [e for e in trial.events if e.kind == "goal"]
        view = trial.view
        distance = math.hypot(view.ball.x - aim[0], view.ball.y - aim[1])
        reward = self._immediate(start_distance - distance, touched)
        for agent in agents:
            last = None if ended_by_goal else encode_state(view, view.robots[agent], self.grid)
            learner.update(agent, *pending[agent], reward, last, False)
        for goal in goals:
            sign = 1.0 if goal.scoring_team == self.team else -1.0
            for agent in agents:
                learner.reward_history(history[agent], sign)
        own = sum(1 for g in goals if g.scoring_team == self.team)
        return EpisodeResult(episode, own, len(goals) - own, trial.tick, epsilon)

    def _immediate(self, progress: float, touched: bool) -> float:
        s = self.settings
        if touched or progress >= s.progress:
            return s.immediate
        if progress <= -s.progress:
            return -s.immediate
        return 0.0

    def policy(self, episodes: int) -> QPolicy:
        """The table as it stands, as a policy (for a policy file)."""
        return QPolicy(table=self.learner.table.copy(), actions=self.actions, grid=self.grid,
                       decision_ticks=self.settings.decision_ticks, world=self.spec.id,
                       team=self.team, robots=self.agents, seed=self.seed, episodes=episodes,
                       settings={**asdict(self.settings), "opponent": self.opponent,
                                 "algorithm": "Watkins Q(lambda), replacing traces"})
