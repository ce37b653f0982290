"""A trial's ticks in three compiled calls each, bit for bit :func:`run_trial
<neatsoccer.sim.trial.run_trial>`'s loop.

Where every part of a trial has a compiled twin (the world's tick, a rig's camera with
numpy's BLAS, network controllers with compiled policies, the scripted goalie), a tick needs
no world view, observation or blobs in Python. :func:`plan` says whether a trial qualifies
and gathers what the calls take; :func:`play` runs it. Each tick makes three calls:
:func:`sense_tick` (the camera noise, drawn from the trial generator's own C functions as
the camera's Python calls would draw it, see :mod:`neatsoccer.draws`; the bodies' poses into
the camera's frame, its blob rows into the record), :func:`decide_tick` (every controller that
acts this tick, then the world's commands, :func:`neatsoccer.world.compiled.command`) and
:func:`finish` (the physics, :func:`neatsoccer.world.compiled.advance`, and the tick's
record). Kicks and events stay in Python between them, as in :meth:`CompiledTick.step
<neatsoccer.world.compiled.CompiledTick.step>`. What the calls take but the tick is held
in one compiled object a trial (:class:`_Trial`), which each call unboxes at once: passed
one by one, its hundred-odd arguments, most of them arrays, cost some microseconds a tick.

Each part computes what its twin computes from the same numbers: the poses and headings the
world's view would give (the heading wrapped as ``World.view`` wraps it, the same float
operations), the controllers' and the goalie's kernels (:mod:`neatsoccer.control.compiled`),
the camera's frame (:func:`neatsoccer.vision.compiled.project_rows`, or
:func:`neatsoccer.vision.compiled_image.project_image_rows` for image cameras). A test plays
trials both ways and compares the traces; ``benchmarks/trace_digest.py`` hashes them.

What is timed as ``camera`` is :func:`sense_tick` (and the noise draws, where Python makes them);
``controllers`` is :func:`decide_tick`, which also sets up the world's commands (part of
``simulation`` in the Python loop); ``simulation`` the rest.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numba
import numpy as np
from numba.core import types
from numba.experimental import structref

from neatsoccer.ccall import call_python, numpy_blas, of_double, python_api
from neatsoccer.control import compiled as policies
from neatsoccer.control.compiled import COS, HYPOT, PAPER7, SIN, STATIC, goalie, policy
from neatsoccer.control.goalie import Goalie
from neatsoccer.control.neat_controller import NetworkController
from neatsoccer.control.protocol import Controller
from neatsoccer.draws import addresses, fill_standard_normal, fill_uniform01
from neatsoccer.kernels import compiling_shared, fresh_caches, note_fallback
from neatsoccer.vision.camera import Camera
from neatsoccer.vision.compiled import blob_rows, cast_layers, project_products
from neatsoccer.vision.compiled_image import check_painted, project_image_rows
from neatsoccer.vision.raycast import NEAR_M
from neatsoccer.world.compiled import STALLED, advance, command, read
from neatsoccer.world.world import World

fresh_caches()  # before any kernel here loads its cache (see neatsoccer.kernels)

# Columns of the goalies' float parameters.
(LINE_OFFSET, HUNT_CLEARANCE, LENGTH, WIDTH, LINE_X, INWARD, MOUTH, BOX_DEPTH, BOX_HALF,
 BALL_RADIUS) = range(10)


@dataclass
class Plan:
    """What the compiled calls of one trial take (see :func:`plan`)."""

    world: World
    robots: tuple[str, ...]
    """The robots with cameras, in the cameras' order."""
    colours: int
    image: bool
    """Whether the cameras are image cameras (:func:`sense_image`), else analytic
    (:func:`sense_tick`)."""
    camera: tuple
    """:func:`sense_tick`'s or :func:`sense_image`'s camera arguments: the frame's prepared
    arrays."""
    frame: Any
    """The camera frame's prepared workspace (its noise draws)."""
    policies: tuple
    """:func:`decide_tick`'s arrays for the network controllers, packed (see :func:`_pack`)."""
    goalies: tuple
    networks: dict[str, tuple[NetworkController, int, int]]
    """name -> (controller, first output column, output count) in the outputs record."""
    goalie_objects: list[Goalie]


def plan(world: World, cameras: Mapping[str, Camera], controllers: Mapping[str, Controller],
         act_every: Mapping[str, int], noisy: bool) -> Plan | None:
    """The compiled calls' arguments for this trial, or None where a part has no compiled
    twin (then :func:`run_trial <neatsoccer.sim.trial.run_trial>` plays it in Python; see
    :func:`plan_or_reason` for why). ``cameras`` (a rig's, or cameras of one spec) are
    computed together, as a :class:`~neatsoccer.vision.camera.CameraRig` computes them: the
    same rows and draws."""
    found = plan_or_reason(world, cameras, controllers, act_every, noisy)
    return found if isinstance(found, Plan) else None


def plan_or_reason(world: World, cameras: Mapping[str, Camera],
                   controllers: Mapping[str, Controller], act_every: Mapping[str, int],
                   noisy: bool) -> Plan | str:
    """:func:`plan`, or where a part has no compiled twin, why not (a phrase)."""
    tick = world.compiled_tick
    if tick is None:
        return "the world ticks in Python"
    if not cameras:
        return "no robot has a camera"
    robots = tuple(cameras)
    lead = cameras[robots[0]]
    if lead.compiled is None:
        return "the cameras compute with the numpy kernels"
    for name, camera in cameras.items():
        if type(camera) is not Camera or camera.robot != name:
            return f"robot {name}'s camera is not a neatsoccer Camera on that robot"
        if camera.spec != lead.spec:
            return "the cameras have different specs"
        if camera.decay_ticks:
            return "the camera has perceptual decay (decay_ticks > 0)"
    if any(r.spec.gripper.enabled for r in world.robots.values()):
        # the breakbeam uses math.hypot on Chipmunk's rotation: not compiled
        return "a robot has a gripper (its breakbeam is not compiled)"
    if len({id(c) for c in controllers.values()}) < len(controllers):
        # Python's order of acts decides the shared object's state
        return "one controller object drives two robots"
    names = list(world.robots)
    slots = {name: i for i, name in enumerate(robots)}
    for name, controller in controllers.items():
        if type(controller) is Goalie:
            if controller.mode not in policies.GOALIE_MODES:
                return f"goalie mode {controller.mode!r} is not compiled"
            if controller.mode != "static" and not _defends(world, name):
                return f"robot {name}'s goalie defends no goal"
            continue
        if type(controller) is not NetworkController:
            return f"robot {name}'s controller ({type(controller).__name__}) has no compiled twin"
        if controller.policy is None:
            return f"robot {name}'s network has no compiled policy"
        if name not in slots:
            return f"robot {name}'s network has no camera"
    view = world.view()
    missing = [name for name in robots if name not in view.robots]
    if missing:
        return f"no robot {missing[0]} in the view"  # Python raises the error
    camera = lead.compiled
    image = lead.spec.mode == "image"
    if not image:  # what Camera.observe checks: the analytic mode's one object per colour
        for each in cameras.values():
            each.check_colours(view)
    prepared = camera.poses(view, robots)
    if not prepared.blas_agrees:
        return "numpy's BLAS gives other bits than the compiled call for this camera's shapes"
    index = lead.colour_index
    networks: dict[str, tuple[NetworkController, int, int]] = {}
    packed: list[tuple] = []
    column = 0
    for name, controller in controllers.items():
        if isinstance(controller, NetworkController):
            compiled = controller.policy
            rows = compiled.colour_rows(index)
            if rows is None:
                return f"the camera lacks a colour robot {name}'s encoder reads"
            count = len(compiled.net.outputs)
            networks[name] = (controller, column, count)
            packed.append((compiled, names.index(name), slots[name], act_every[name],
                           controller.outputs.kick, controller.outputs.kick_threshold,
                           controller.outputs.steer, rows))
            column += count
    goalie_objects = [c for c in controllers.values() if type(c) is Goalie]
    goalie_names = [n for n, c in controllers.items() if type(c) is Goalie]
    goalie_rows, goalie_modes = [], []
    for name, scripted in zip(goalie_names, goalie_objects, strict=True):
        robot = world.robots[name]
        goal = _defends(world, name)  # None only for a static goalie, which never looks
        sides = (0.0,) * 5 if goal is None else (goal.line_x, goal.inward,
                                                 goal.mouth_half_width, goal.box_depth,
                                                 goal.box_half_width)
        goalie_rows.append([scripted.line_offset, scripted.hunt_clearance, robot.spec.length,
                            robot.spec.width, *sides, view.ball.radius])
        goalie_modes.append([names.index(name), policies.GOALIE_MODES[scripted.mode],
                             act_every[name]])
    ball = view.ball
    spec = camera.spec
    tail = prepared.noisy if noisy else prepared.clean
    camera_args = (*numpy_blas(), *prepared.projection, prepared.local, *prepared.head,
                   float(ball.radius), 2 * ball.radius <= spec.mount_height_m, *tail)
    # sense_tick() fills the poses (the projection's first array) and puts the ball's x and y
    # at BALL_AT, where project_rows takes them (and, for analytic cameras, splits the rest
    # at CAST_AT and BLOBS_AT as project_rows does).
    assert camera_args[2] is prepared.state and camera_args[BALL_AT - 1] is prepared.head[-1]
    assert image or (camera_args[CAST_AT] is prepared.local
                     and camera_args[HEIGHT_AT] == spec.height_px
                     and camera_args[BLOBS_AT - 1] == NEAR_M)
    goalies = (np.array(goalie_rows, dtype=float).reshape(-1, 10),
               np.array(goalie_modes, dtype=np.int64).reshape(-1, 3),
               np.zeros(len(goalie_rows), dtype=np.int64))
    return Plan(world, robots, len(lead.colours), image, camera_args, prepared, _pack(packed),
                goalies, networks, goalie_objects)


def _pack(entries: list[tuple]) -> tuple:
    """The network controllers' arrays, concatenated with offsets, so that one call takes
    any number of them: per controller (P,) its kind, robot, camera, act_every, kick,
    threshold and steer (its drive); its colour rows and edge flags; its encoder's
    constants; its network's input count, nodes (bias, response, activation), link
    offsets, links (source, weight) and output slots; the offsets of each (the outputs' are
    also their columns in the outputs record); its scratch values; and its latest outputs."""
    kinds, robot, camera, every, kick, threshold, steer, inputs = ([] for _ in range(8))
    colour_rows, edges, constants = [], [], []
    bias, response, activation, starts, source, weight, outputs = ([] for _ in range(7))
    offsets = {key: [0] for key in ("colours", "nodes", "starts", "links", "outputs",
                                    "values")}
    for compiled, r, c, k, kicks, limit, steers, rows in entries:
        net = compiled.net
        kinds.append(compiled.kind)
        robot.append(r)
        camera.append(c)
        every.append(k)
        kick.append(kicks)
        threshold.append(limit)
        steer.append(steers)
        inputs.append(net.inputs)
        colour_rows += rows
        edges += compiled.edges.tolist()
        constants.append(compiled.constants.tolist())
        bias += net.bias.tolist()
        response += net.response.tolist()
        activation += net.activation.tolist()
        starts += net.start.tolist()
        source += net.source.tolist()
        weight += net.weight.tolist()
        outputs += net.outputs.tolist()
        for key, size in (("colours", len(rows)), ("nodes", len(net.bias)),
                          ("starts", len(net.start)), ("links", len(net.source)),
                          ("outputs", len(net.outputs)), ("values", net.size)):
            offsets[key].append(offsets[key][-1] + size)
    ints = {"dtype": np.int64}
    return (np.array(kinds, **ints), np.array(robot, **ints), np.array(camera, **ints),
            np.array(every, **ints), np.array(kick, dtype=np.bool_), np.array(threshold),
            np.array(steer, dtype=np.bool_),
            np.array(colour_rows, **ints), np.array(edges, dtype=np.bool_),
            np.array(constants).reshape(-1, 4), np.array(inputs, **ints), np.array(bias),
            np.array(response), np.array(activation, **ints), np.array(starts, **ints),
            np.array(source, **ints), np.array(weight), np.array(outputs, **ints),
            *(np.array(offsets[key], **ints) for key in (
                "colours", "nodes", "starts", "links", "outputs", "values")),
            np.zeros(offsets["values"][-1]),
            np.zeros(offsets["outputs"][-1]))  # tick 0 always acts: never read


def _defends(world: World, name: str):
    """The geometry of the goal robot ``name`` defends, or None where the world has none (a
    static goalie never looks)."""
    attacks = world.robots[name].spec.attacks
    return world.geometry.goals.get("left" if attacks == "right" else "right")


@numba.njit(cache=True)
def _heading(angle: float) -> float:
    """World.view's heading: the angle wrapped into [-pi, pi), the same float operations."""
    return (angle + math.pi) % math.tau - math.pi


BALL_AT = 20
"""Where the ball's x and y go among :func:`project_rows`' arguments (after the BLAS pair,
the nine of the projection, ``local`` and the eight of the cast)."""
CAST_AT = 11
"""Where :func:`~neatsoccer.vision.compiled.cast_layers`' arguments start among them
(``local``; :func:`~neatsoccer.vision.compiled.project_products` takes those before and
the two after)."""
PRODUCTS_END = CAST_AT + 3
"""Where project_products' arguments end (``local`` and the two after it are its last)."""
BLOBS_AT = BALL_AT + 11
"""Where :func:`~neatsoccer.vision.compiled.blob_rows`' own arguments start among them (after
the ball's five and the cast's last six, whose last but one is the image height)."""
HEIGHT_AT = BLOBS_AT - 2
"""The image height among them (numba slices and indexes a tuple by constants alone: these
are module constants, not sums in the kernel)."""


_NO_GENERATOR = np.zeros(0, dtype=np.int64)
""":func:`sense_tick`'s generator when it draws nothing."""


@numba.njit(cache=True)
def sense_tick(trial, tick):
    """The analytic cameras' frame of ``tick`` from the bodies' state (World.view's
    numbers): the noise draws from the trial's generator (:func:`neatsoccer.draws.addresses`;
    none if it is empty) into ``edges`` and ``chance``, camera by camera, as
    :meth:`Prepared.draw <neatsoccer.vision.compiled.Prepared.draw>` makes them in Python;
    the poses (:func:`_poses`); then what :func:`project_rows` does (its two parts called
    here, one call level fewer to compile), whose rows go into ``blobs[tick]`` (N, C, 6)."""
    generator, bodies, camera = trial.generator, trial.bodies, trial.camera
    jitter, drop, edges, chance = trial.draws
    if generator.shape[0]:
        for n in range(edges.shape[0]):
            if jitter:
                fill_standard_normal(generator, edges[n])
            if drop:
                fill_uniform01(generator, chance[n])
    _poses(trial.trig, bodies, camera[2])
    project_products(*camera[:PRODUCTS_END])
    near, start, end, wall_colour = cast_layers(*camera[CAST_AT:BALL_AT], bodies[0], bodies[1],
                                                *camera[BALL_AT:BLOBS_AT])
    _put(trial.blobs, tick, blob_rows(near, start, end, wall_colour, camera[HEIGHT_AT],
                                      *camera[BLOBS_AT:]))


@numba.njit(cache=True)
def sense_image(trig, bodies, tick, blobs, generator, jitters, grainy, drops, shifts, grains,
                chance, *camera):
    """:func:`sense_tick` for image cameras: the draws of :meth:`ImagePrepared.draw
    <neatsoccer.vision.compiled_image.ImagePrepared.draw>`, then :func:`project_image_rows
    <neatsoccer.vision.compiled_image.project_image_rows>`. Returns its painting flag."""
    if generator.shape[0]:
        for n in range(shifts.shape[0]):
            if jitters:
                fill_uniform01(generator, shifts[n])
            if grainy:
                fill_uniform01(generator, grains[n])
            if drops:
                fill_uniform01(generator, chance[n])
    _poses(trig, bodies, camera[2])
    rows, painted = project_image_rows(*camera[:BALL_AT], bodies[0], bodies[1],
                                       *camera[BALL_AT:])
    _put(blobs, tick, rows)
    return painted


@numba.njit(cache=True)
def _put(blobs, tick, rows) -> None:
    """``blobs[tick] = rows`` (N, C, 6), element by element: numba's array assignment would
    compile its shape-mismatch error message (some seconds of a first run's compiling) for a
    mismatch that cannot happen here."""
    record = blobs[tick]
    for n in range(rows.shape[0]):
        for c in range(rows.shape[1]):
            for j in range(rows.shape[2]):
                record[n, c, j] = rows[n, c, j]


@numba.njit(cache=True)
def _poses(trig, bodies, state) -> None:
    """Each robot's x, y and its heading's cosine and sine (the C library's at ``trig``'s
    COS and SIN slots) into the frame's pose array ``state``."""
    for i in range(state.shape[0]):
        k = 4 + 6 * i
        heading = _heading(bodies[k + 2])
        state[i, 0] = bodies[k]
        state[i, 1] = bodies[k + 1]
        state[i, 2] = of_double(trig[COS], heading)
        state[i, 3] = of_double(trig[SIN], heading)


@numba.njit(cache=True)
def decide_tick(trial, tick):
    """Every controller that acts this tick, from the bodies' state and this tick's blob rows
    (N, C, 6), with the trial's arguments (its ``decide`` tuple unpacked here rather than
    passed on: one call level fewer to compile): the network controllers
    (:func:`neatsoccer.control.compiled.policy`, packed as :func:`_pack` packs them; their
    latest outputs in ``last``) and the goalies (:func:`neatsoccer.control.compiled.goalie`);
    their actions (a robot that does not act stands still) into ``actions`` and the record,
    the outputs into theirs; then the world's :func:`neatsoccer.world.compiled.command`.
    Returns how many kicks fire."""
    bodies, counters, rows = trial.bodies, trial.counters, trial.blobs[tick]
    (net_functions, goalie_functions, api, scratch, kinds, robot, camera, every, kick,
     threshold, steer, colour_rows, edges, constants, inputs, bias, response, activation, starts,
     source, weight, out_slots, at_colours, at_nodes, at_starts, at_links, at_outputs,
     at_values, values, last, goalie_floats, goalie_ints, hunting, actions, outputs_log,
     actions_log, world_functions, handles, parameters, settings, wheels, kicks) = trial.decide
    for r in range(actions.shape[0]):
        actions[r, 0], actions[r, 1], actions[r, 2] = 0.0, 0.0, 0.0
    for p in range(kinds.shape[0]):
        out = last[at_outputs[p]:at_outputs[p + 1]]
        if tick % every[p] == 0:
            r = robot[p]
            k = 4 + 6 * r
            distance = 0.0
            if kinds[p] == PAPER7:  # Paper7Encoder's math.hypot: Python's own
                distance = call_python(api, goalie_functions[HYPOT], bodies[0] - bodies[k],
                                       bodies[1] - bodies[k + 1], scratch)
            policy(kinds[p], rows[camera[p]], colour_rows[at_colours[p]:at_colours[p + 1]],
                   edges[at_colours[p]:at_colours[p + 1]], constants[p], distance, False,
                   counters[r, STALLED] != 0, net_functions, inputs[p],
                   bias[at_nodes[p]:at_nodes[p + 1]], response[at_nodes[p]:at_nodes[p + 1]],
                   activation[at_nodes[p]:at_nodes[p + 1]],
                   starts[at_starts[p]:at_starts[p + 1]], source[at_links[p]:at_links[p + 1]],
                   weight[at_links[p]:at_links[p + 1]],
                   out_slots[at_outputs[p]:at_outputs[p + 1]],
                   values[at_values[p]:at_values[p + 1]], out)
            if steer[p]:  # OutputMap.wheels for the steer drive: the same float operations
                actions[r, 0] = max(-1.0, min(1.0, out[1] - out[0]))
                actions[r, 1] = max(-1.0, min(1.0, out[1] + out[0]))
            else:
                actions[r, 0], actions[r, 1] = out[0], out[1]
            actions[r, 2] = 1.0 if kick[p] and out[2] > threshold[p] else 0.0
    for j in range(last.shape[0]):  # every network's latest outputs, acted this tick or not
        outputs_log[tick, j] = last[j]
    for g in range(goalie_ints.shape[0]):
        r, mode = goalie_ints[g, 0], goalie_ints[g, 1]
        if tick % goalie_ints[g, 2] == 0:
            k, floats = 4 + 6 * r, goalie_floats[g]
            left, right, hunts = goalie(
                goalie_functions, api, scratch, mode, floats[LINE_OFFSET],
                floats[HUNT_CLEARANCE], bodies[k], bodies[k + 1], _heading(bodies[k + 2]),
                floats[LENGTH], floats[WIDTH], bodies[0], bodies[1], floats[BALL_RADIUS],
                floats[LINE_X], floats[INWARD], floats[MOUTH], floats[BOX_DEPTH],
                floats[BOX_HALF])
            actions[r, 0], actions[r, 1] = left, right
            if mode != STATIC:
                hunting[g] = hunts
    for r in range(actions.shape[0]):
        for j in range(3):
            actions_log[tick, r, j] = actions[r, j]
    return command(world_functions, handles, parameters, settings, counters, wheels, actions,
                   kicks)


@numba.njit(cache=True)
def finish(tick, world_functions, space, ball, decay, substeps, dt, handles, parameters,
           counters, wheels, bodies, poses, balls, stalled):
    """The physics of the tick (:func:`neatsoccer.world.compiled.advance`), then the bodies'
    state into ``bodies`` and the record's next row. Returns how many robots stalled."""
    stalls = advance(world_functions, space, ball, decay, substeps, dt, handles, parameters,
                     counters, wheels)
    read(world_functions, ball, handles, bodies)
    record(tick + 1, bodies, counters, poses, balls, stalled)
    return stalls


@numba.njit(cache=True)
def record(t, bodies, counters, poses, balls, stalled):
    """Row ``t`` of the record: what run_trial's record_state takes from the view."""
    for j in range(4):
        balls[t, j] = bodies[j]
    for i in range(poses.shape[1]):
        k = 4 + 6 * i
        poses[t, i, 0], poses[t, i, 1] = bodies[k], bodies[k + 1]
        poses[t, i, 2] = _heading(bodies[k + 2])
        stalled[t, i] = counters[i, STALLED] != 0


@structref.register
class _TrialType(types.StructRef):
    def preprocess_fields(self, fields):
        return tuple((name, types.unliteral(kind)) for name, kind in fields)


class _Trial(structref.StructRefProxy):
    """Everything a trial's compiled calls take but the tick, in one object: a call unboxes
    each array argument anew (about 0.07 us each, some 80 arrays a tick over the three
    calls), and this object at once. ``draws`` and ``camera`` are :func:`sense_tick`'s (or
    :func:`sense_image`'s) arguments after the generator; ``decide`` and ``finish`` those of
    :func:`decide_tick` after the tick's rows and of :func:`finish` after the tick. It holds the
    addresses of the trial's Chipmunk bodies and of its generator's state, so it lives only
    as long as :func:`play`'s trial."""


structref.define_proxy(_Trial, _TrialType, ["trig", "bodies", "counters", "blobs", "generator",
                                            "draws", "camera", "decide", "finish"])


@numba.njit(cache=True)
def _new_trial(trig, bodies, counters, blobs, generator, draws, camera, decide_args,
               finish_args):
    return _Trial(trig, bodies, counters, blobs, generator, draws, camera, decide_args,
                  finish_args)


@numba.njit(cache=True)
def sense_image_tick(trial, tick):
    """:func:`sense_image` of ``tick`` with the trial's arguments; its painting flag."""
    return sense_image(trial.trig, trial.bodies, tick, trial.blobs, trial.generator,
                       *trial.draws, *trial.camera)


@numba.njit(cache=True)
def finish_tick(trial, tick):
    """:func:`finish` of ``tick`` with the trial's arguments; how many robots stalled."""
    return finish(tick, *trial.finish)


def compile_kernels(trial: _Trial, image: bool) -> None:
    """Compile (or load from numba's cache) the tick's kernels for this trial's types before
    its first tick, where this process shares a pool's first compile
    (:func:`neatsoccer.kernels.share_compiling`): the camera's kernel is one group, the
    controllers' and the physics' the other, each under its group's lock, this worker's turn
    deciding which it starts with. Without that, or once compiled, nothing to do: the first
    calls compile. Compiling changes no result; it only decides who pays for it."""
    shared = compiling_shared()
    sensing = sense_image_tick if image else sense_tick
    if shared is None or sensing.signatures:
        return
    locks, turn = shared
    signature = (numba.typeof(trial), numba.int64)
    groups = [(sensing,), (decide_tick, finish_tick)]  # COMPILE_GROUPS of them
    assert len(groups) == len(locks)
    start = turn % len(groups)
    for k in (*range(start, len(groups)), *range(start)):
        with locks[k]:
            for kernel in groups[k]:
                kernel.compile(signature)


def play(plan: Plan, ticks: int, stop_on_goal: bool, noise_rng: np.random.Generator | None,
         clock: Callable[[], float], spent: dict[str, float]) -> dict:
    """Play the planned trial; returns its record as run_trial's Trace takes it: ``poses``,
    ``ball``, ``actions``, ``breakbeam``, ``stalled`` (arrays), ``blobs`` and ``outputs``
    (name -> array), ``events``. Adds the seconds spent to ``spent``."""
    world = plan.world
    tick = world.compiled_tick
    robots, cameras, colours = len(world.robots), len(plan.robots), plan.colours
    functions, handles = tick.functions, tick.handles
    bodies = tick.state
    poses, balls = np.zeros((ticks + 1, robots, 3)), np.zeros((ticks + 1, 4))
    stalled = np.zeros((ticks + 1, robots), dtype=np.bool_)
    blobs = np.zeros((ticks, cameras, colours, 6))
    actions_log = np.zeros((ticks, robots, 3))
    width = sum(count for _, _, count in plan.networks.values())
    outputs_log = np.zeros((ticks, width))
    read(functions, tick.ball, handles, bodies)
    record(0, bodies, tick.counters, poses, balls, stalled)
    net_functions, goalie_functions = policies.network_functions(), policies.goalie_functions()
    api, scratch = python_api(), np.zeros(2, dtype=np.int64)
    # The noise is drawn in the kernels, from the generator's own C functions (as its methods
    # would draw it); where they cannot be called (no C library), in Python before each tick.
    generator, draw = _NO_GENERATOR, None
    if noise_rng is not None:
        generator = addresses(noise_rng)
        if generator is None:
            generator, draw = _NO_GENERATOR, plan.frame.draw
            note_fallback("noise draws", "the generator's C functions cannot be called: "
                          "drawn in Python before each tick")
    draws = plan.frame.kernel_draws()
    goalie_floats, goalie_ints, hunting = plan.goalies
    trial = _new_trial(
        goalie_functions, bodies, tick.counters, blobs, generator, draws, plan.camera,
        (net_functions, goalie_functions, api, scratch, *plan.policies, goalie_floats,
         goalie_ints, hunting, tick.actions, outputs_log, actions_log, functions, handles,
         tick.parameters, tick.settings, tick.wheels, tick.kicks),
        (functions, tick.space, tick.ball, world.ball_half_decay, tick.substeps, tick.dt,
         handles, tick.parameters, tick.counters, tick.wheels, bodies, poses, balls, stalled))
    compile_kernels(trial, plan.image)
    events: list = []
    played = 0
    for t in range(ticks):
        started = clock()
        if draw is not None:
            draw(noise_rng)  # as the compiled camera's rows() draws them
        if not plan.image:
            sense_tick(trial, t)
        else:
            check_painted(sense_image_tick(trial, t))
        looked = clock()
        tick_events = tick.begin()
        fired = decide_tick(trial, t)
        decided = clock()
        if fired:
            tick.kick(tick_events)
        tick.end(tick_events, finish_tick(trial, t))
        events.extend(tick_events)
        stepped = clock()
        spent["camera"] += looked - started
        spent["controllers"] += decided - looked
        spent["simulation"] += stepped - decided
        played = t + 1
        if stop_on_goal and any(e.kind == "goal" for e in tick_events):
            break
    # _pack's act_every, value offsets, values and latest outputs
    every, at_values, values, last = (plan.policies[k] for k in (3, -3, -2, -1))
    for p, (controller, column, count) in enumerate(plan.networks.values()):
        controller.last_outputs = last[column:column + count].tolist()  # in column order
        latch = controller.policy.latch
        if latch is not None and played:  # the latch, as the encoder would hold it
            controller.encoder.met = bool(values[at_values[p] + latch])
            controller.encoder.last_tick = int((played - 1) // every[p] * every[p])
    for scripted, flag in zip(plan.goalie_objects, hunting.tolist(), strict=True):
        if scripted.mode != "static":
            scripted.hunting = bool(flag)
    return {"poses": poses[:played + 1], "ball": balls[:played + 1],
            "actions": actions_log[:played], "stalled": stalled[:played + 1],
            "breakbeam": np.zeros((played + 1, robots), dtype=np.bool_),
            "blobs": {name: blobs[:played, i].copy() for i, name in enumerate(plan.robots)},
            "outputs": {name: outputs_log[:played, column:column + count].copy()
                        for name, (_, column, count) in plan.networks.items()},
            "events": events}
