"""Worlds of one shared space: robots put back at rest (EngineCylinders.place), speed loops
reset robot by robot (PIDSat.reset(rows)), tiles of one arena (tile_offsets, TiledArena)."""

from __future__ import annotations

import copy
import math

import numpy as np
import pytest

from robotarena.control import SCALAR_MAX, PIDSat
from robotarena.control._arrays import FloatArray
from robotarena.robots.spec import RobotSpec
from robotarena.world.arena import WALL, Arena
from robotarena.world.obstacles import WALL_THICKNESS, Box, Circle, Obstacle, Segment, border_walls
from robotarena.world.tiled import TiledArena, tile_offsets

DT = 0.02


def _spec(i: int) -> RobotSpec:
    """Robot i: a little heavier and grippier than robot i - 1 (beta dt / Iz < 1 at DT)."""
    return RobotSpec(1.0 + 0.1 * i, 0.15, 0.8, 0.2, grip=0.5 + 0.05 * i, name=f"r{i}")


def _state(arena: Arena) -> FloatArray:
    """(5, N): x, y, theta, v, w."""
    return np.array([arena.x, arena.y, arena.theta, arena.v, arena.w])


# -- EngineCylinders.place -------------------------------------------------------------
PLACE_SIZE = (14.0, 12.0)


def _pressing_layout(n: int) -> tuple[FloatArray, FloatArray, FloatArray, list[list[int]]]:
    """Starts (n, 3), force, torque and the groups of rows of n robots that press on
    something: a pair (a pusher driven slightly off-centre into a robot that stands
    sideways to it, so its grip is loaded) or a lone robot turning while it is driven into
    the south wall. Each group has a column of its own (groups never meet)."""
    starts: list[tuple[float, float, float]] = []
    force: list[float] = []
    torque: list[float] = []
    groups: list[list[int]] = []
    while len(starts) < n:
        x = 1.0 + 1.6 * len(groups)
        first = len(starts)
        if len(groups) % 2 == 0 and first + 2 <= n:
            starts += [(x - 0.5, 4.0, 0.15), (x, 4.06, math.pi / 2)]
            force += [4.0, 0.5]
            torque += [0.05, -0.03]
            groups.append([first, first + 1])
        else:
            starts.append((x, 0.6, -math.pi / 2 + 0.2))
            force.append(4.0)
            torque.append(0.08)
            groups.append([first])
    return np.array(starts), np.array(force), np.array(torque), groups


def _new_poses(count: int, where: str) -> FloatArray:
    """``count`` poses in the upper part of PLACE_SIZE, 1.2 m apart: in free space, or
    pressed 1 mm into the north wall (which nothing touched before), heading into it at an
    angle, so the first step's contact and grip solve together (where the grip joint's
    accumulated impulse, if it carried over, would change the motion)."""
    if where == "free":
        return np.array([(1.5 + 1.2 * j, 10.5 - 0.3 * (j % 2), 0.4 * j - 1.0)
                         for j in range(count)])
    top = PLACE_SIZE[1] - _spec(0).radius + 0.001
    return np.array([(1.0 + 1.2 * j, top, math.pi / 2 + 0.25 * (-1) ** j)
                     for j in range(count)])


@pytest.mark.parametrize("where", ["free", "north wall"])
@pytest.mark.parametrize("n", [1, 5, SCALAR_MAX, 12])
def test_placed_robots_move_on_as_if_just_built_there(n: int, where: str) -> None:
    starts, force, torque, groups = _pressing_layout(n)
    specs = [_spec(i) for i in range(n)]
    placed = [row for k, group in enumerate(groups) if k % 3 != 2 for row in group]
    others = [row for row in range(n) if row not in placed]
    poses = _new_poses(len(placed), where)
    arena = Arena(PLACE_SIZE, [], specs, starts)
    untouched = Arena(PLACE_SIZE, [], specs, starts)  # the same run, nothing placed
    for _ in range(40):
        arena.step(DT, force, torque)
        untouched.step(DT, force, torque)
    # every group is pressing on something: a robot or the wall
    assert set(arena.contacts.a.tolist()) == {group[-1] for group in groups}
    assert set(arena.contacts.b.tolist()) == {WALL if len(g) == 1 else g[0] for g in groups}
    assert np.array_equal(_state(arena), _state(untouched))

    arena.robots.place(placed, poses.tolist())
    got = _state(arena)
    assert np.array_equal(got[:3, placed], poses.T)  # the state is read anew, at rest
    assert not got[3:, placed].any()
    assert [arena.robots.rails[row].angle for row in placed] == poses[:, 2].tolist()
    joints = arena.robots.joints
    assert set(arena.space.constraints) == set(joints) and len(joints) == n
    assert not any(joints[row].impulse for row in placed)
    fresh_starts = starts.copy()
    fresh_starts[placed] = poses
    fresh = Arena(PLACE_SIZE, [], specs, fresh_starts)
    for _ in range(30):
        arena.step(DT, force, torque)
        untouched.step(DT, force, torque)
        fresh.step(DT, force, torque)
        got = _state(arena)
        assert np.array_equal(got[:, placed], _state(fresh)[:, placed])
        assert np.array_equal(got[:, others], _state(untouched)[:, others])
    if where == "free":
        assert (np.abs(got[3, placed]) > 0.1).all()  # they did move on
    else:
        assert set(placed) <= set(fresh.contacts.a.tolist())  # still pressed on the wall


def test_tiled_arena_place_takes_arrays_and_matches_a_fresh_tiled_arena() -> None:
    size = (3.0, 2.0)
    offsets = tile_offsets(3, size)
    specs = [_spec(0)] * 3
    # each tile's robot turns while it is driven into its tile's east wall
    local = np.array([(2.5, 1.0, 0.1)] * 3)
    starts = local.copy()
    starts[:, :2] += offsets
    force, torque = np.full(3, 4.0), np.full(3, 0.08)
    arena = TiledArena(size, [], specs, starts, offsets)
    for _ in range(40):
        arena.step(DT, force, torque)
    assert arena.contacts.a.tolist() == [0, 1, 2]
    rows = np.array([2, 0])
    poses = np.array([(offsets[2, 0] + 0.5, offsets[2, 1] + 1.0, 0.3),
                      (offsets[0, 0] + 1.0, offsets[0, 1] + 0.5, -2.0)])
    arena.place(rows, poses)
    fresh_starts = starts.copy()
    fresh_starts[rows] = poses
    fresh = TiledArena(size, [], specs, fresh_starts, offsets)
    for _ in range(30):
        arena.step(DT, force, torque)
        fresh.step(DT, force, torque)
        assert np.array_equal(_state(arena)[:, rows], _state(fresh)[:, rows])


# -- PIDSat.reset(rows) ----------------------------------------------------------------
def _pid(n: int, antiwindup: bool) -> PIDSat:
    return PIDSat(np.linspace(1.5, 3.0, n), 4.0, np.full(n, 0.02), 1.0, antiwindup=antiwindup)


def _evaluate(pid: PIDSat, errors: FloatArray, floats: bool) -> FloatArray:
    if floats:
        return np.array(pid.evaluate_floats(DT, errors.tolist()))
    return np.asarray(pid.evaluate_error(DT, errors))


@pytest.mark.parametrize("floats", [False, True], ids=["evaluate_error", "evaluate_floats"])
@pytest.mark.parametrize("antiwindup", [True, False])
@pytest.mark.parametrize("n", [4, 12])
def test_reset_rows_starts_those_robots_anew_and_keeps_the_others(
        n: int, antiwindup: bool, floats: bool) -> None:
    rows = [1, 3]
    others = [i for i in range(n) if i not in rows]
    rng = np.random.default_rng(7)
    pid = _pid(n, antiwindup)
    for _ in range(6):
        _evaluate(pid, rng.uniform(-0.8, 0.8, n), floats)
    last = rng.uniform(-0.3, 0.3, n)
    last[rows] = 2.0  # the reset robots are saturated, and so is robot 0
    last[0] = -2.0
    _evaluate(pid, last, floats)
    kept = copy.deepcopy(pid)
    # asked of a copy: asking derives and keeps the flags (without anti-windup), and reset
    # must clear the unclamped outputs they are derived from
    saturated = np.asarray(copy.deepcopy(pid).saturated)
    assert saturated[rows].all() and saturated[0] and not saturated[2]
    before = (np.asarray(pid.integral).copy(), np.asarray(pid.prev_error).copy())
    assert (before[0][rows] != 0.0).all() and (before[1][rows] != 0.0).all()

    pid.reset(rows)
    assert not np.asarray(pid.integral)[rows].any()
    assert not np.asarray(pid.prev_error)[rows].any()
    assert not np.asarray(pid.saturated)[rows].any()
    assert np.array_equal(np.asarray(pid.integral)[others], before[0][others])
    assert np.array_equal(np.asarray(pid.prev_error)[others], before[1][others])
    assert np.array_equal(np.asarray(pid.saturated)[others], saturated[others])

    fresh = _pid(n, antiwindup)
    # small errors first: unsaturated outputs show the integral (and its anti-windup flag)
    for scale in (0.05, 0.05, 0.2, 0.8, 0.8):
        errors = rng.uniform(-scale, scale, n)
        out = _evaluate(pid, errors, floats)
        assert np.array_equal(out[rows], _evaluate(fresh, errors, floats)[rows])
        assert np.array_equal(out[others], _evaluate(kept, errors, floats)[others])


@pytest.mark.parametrize("n", [4, 12])
def test_reset_without_rows_resets_every_robot(n: int) -> None:
    pid, fresh = _pid(n, True), _pid(n, True)
    rng = np.random.default_rng(3)
    for _ in range(5):
        pid.evaluate_error(DT, rng.uniform(-2.0, 2.0, n))
    pid.reset()
    for _ in range(3):
        errors = rng.uniform(-0.1, 0.1, n)
        assert np.array_equal(pid.evaluate_error(DT, errors), fresh.evaluate_error(DT, errors))


# -- tile_offsets ----------------------------------------------------------------------
def _wall_bounds(size: tuple[float, float], offset: FloatArray) -> tuple[float, ...]:
    """The axis-aligned box around a tile's border walls (their thickness included)."""
    xs = [c + s * w.radius for w in border_walls(size) for c in (w.a[0], w.b[0])
          for s in (-1, 1)]
    ys = [c + s * w.radius for w in border_walls(size) for c in (w.a[1], w.b[1])
          for s in (-1, 1)]
    return (min(xs) + offset[0], min(ys) + offset[1], max(xs) + offset[0], max(ys) + offset[1])


@pytest.mark.parametrize(("count", "cols"), [(1, 1), (2, 2), (4, 2), (5, 3), (9, 3), (10, 4)])
def test_tile_offsets_lay_a_near_square_grid_row_by_row(count: int, cols: int) -> None:
    size = (4.0, 1.0)  # unlike sides: a pitch taken from the wrong side would overlap
    offsets = tile_offsets(count, size)
    assert offsets.shape == (count, 2) and offsets.dtype == np.float64
    assert offsets[0].tolist() == [0.0, 0.0]
    columns = np.unique(offsets[:, 0])
    lines = np.unique(offsets[:, 1])
    assert columns.size == cols and lines.size == math.ceil(count / cols)
    pitch_x = columns[1] - columns[0] if cols > 1 else math.inf
    pitch_y = lines[1] - lines[0] if lines.size > 1 else math.inf
    assert pitch_x >= size[0] + 4 * WALL_THICKNESS and pitch_y >= size[1] + 4 * WALL_THICKNESS
    for m, (ox, oy) in enumerate(offsets.tolist()):  # row-major from the origin
        assert (ox, oy) == ((m % cols) * pitch_x if cols > 1 else 0.0,
                            (m // cols) * pitch_y if lines.size > 1 else 0.0)
    boxes = [_wall_bounds(size, offset) for offset in offsets]
    for i in range(count):
        for j in range(i + 1, count):
            a, b = boxes[i], boxes[j]
            assert a[2] < b[0] or b[2] < a[0] or a[3] < b[1] or b[3] < a[1], (i, j)


def test_tile_offsets_need_a_tile() -> None:
    with pytest.raises(ValueError, match="at least one tile"):
        tile_offsets(0, (2.0, 2.0))


# -- TiledArena ------------------------------------------------------------------------
TILE = (4.0, 3.0)
"""One tile's size, m; 6 tiles lie 3 by 2, so tile 1 has neighbours west, east, north."""
TILES = 6


def _tiled(local: list[tuple[float, float, float]], tiles: list[int],
           obstacles: list[Obstacle]) -> tuple[TiledArena, FloatArray, FloatArray]:
    """A TiledArena of TILES tiles with robots at ``local`` poses of tiles ``tiles``; the
    arena, the offsets and each robot's tile offset."""
    offsets = tile_offsets(TILES, TILE)
    row_offset = offsets[tiles]
    starts = np.array(local, dtype=np.float64)
    starts[:, :2] += row_offset
    arena = TiledArena(TILE, obstacles, [_spec(0)] * len(local), starts, offsets, tiles)
    return arena, offsets, row_offset


def test_robots_driven_into_every_border_of_a_middle_tile_stay_in_it() -> None:
    # tile 1's robots drive west (tile 0 there), east (tile 2), north (tile 4) and south
    local = [(1.5, 0.5, math.pi), (2.5, 1.5, 0.0), (1.0, 2.0, math.pi / 2),
             (3.5, 1.0, -math.pi / 2)]
    arena, offsets, row_offset = _tiled(local, [1] * 4, [])
    assert offsets[1, 1] == 0.0 and offsets[0, 0] < offsets[1, 0] < offsets[2, 0]
    assert offsets[4, 0] == offsets[1, 0] and offsets[4, 1] > 0.0
    r = _spec(0).radius
    force, torque = np.full(4, 6.0), np.zeros(4)
    for _ in range(120):
        arena.step(0.01, force, torque)
        x, y = arena.x - row_offset[:, 0], arena.y - row_offset[:, 1]
        assert ((x >= -r) & (x <= TILE[0] + r) & (y >= -r) & (y <= TILE[1] + r)).all()
        assert (arena.contacts.b == WALL).all()
    assert arena.contacts.a.tolist() == [0, 1, 2, 3]  # each one pressed against a wall
    x, y = arena.x - row_offset[:, 0], arena.y - row_offset[:, 1]
    assert np.allclose([x[0], x[1], y[2], y[3]], [r, TILE[0] - r, TILE[1] - r, r], atol=0.01)


def _into_obstacles(obstacles: list[Obstacle]) -> tuple[TiledArena, FloatArray]:
    """In every tile, robot 2m driven east into obstacle 0, robot 2m + 1 into obstacle 1;
    steps the arena and returns it with the local x of every robot."""
    local = [(0.3, 1.5, 0.0), (2.5, 0.6, 0.0)] * TILES
    tiles = [m for m in range(TILES) for _ in range(2)]
    arena, _, row_offset = _tiled(local, tiles, obstacles)
    force, torque = np.full(2 * TILES, 4.0), np.zeros(2 * TILES)
    for _ in range(80):
        arena.step(DT, force, torque)
    return arena, arena.x - row_offset[:, 0]


def test_every_tile_has_the_arenas_obstacles() -> None:
    box = Box((1.0, 1.5), (0.6, 0.6))
    segment = Segment((3.2, 0.2), (3.2, 1.0), 0.05)
    arena, x = _into_obstacles([box, segment])
    codes = np.full(2 * TILES, 0)
    codes[arena.contacts.a] = arena.contacts.b
    assert arena.contacts.a.tolist() == list(range(2 * TILES))  # one partner each
    assert codes.tolist() == [-2, -3] * TILES
    r = _spec(0).radius
    assert np.allclose(x[0::2], 0.7 - r, atol=0.01)  # stopped at the box's west face
    assert np.allclose(x[1::2], 3.15 - r, atol=0.01)  # and at the segment's


def test_every_tile_has_the_arenas_circle_obstacles() -> None:
    """A circle's engine shapes put their body at the circle's centre: the tile's offset
    must be added to that, not overwritten by it."""
    circle = Circle((1.0, 1.5), 0.3)
    segment = Segment((3.2, 0.2), (3.2, 1.0), 0.05)
    arena, x = _into_obstacles([circle, segment])
    codes = np.full(2 * TILES, 0)
    codes[arena.contacts.a] = arena.contacts.b
    assert codes.tolist() == [-2, -3] * TILES
    assert np.allclose(x[0::2], 0.7 - _spec(0).radius, atol=0.01)


def test_robots_of_different_tiles_at_the_same_local_pose_never_touch() -> None:
    # in every tile two robots drive head-on into each other at the same local poses
    local = [(1.0, 1.5, 0.0), (3.0, 1.5, math.pi)] * TILES
    tiles = [m for m in range(TILES) for _ in range(2)]
    arena, _, row_offset = _tiled(local, tiles, [])
    force, torque = np.full(2 * TILES, 3.0), np.full(2 * TILES, 0.02)
    tile = np.array(tiles)
    met = np.zeros(2 * TILES, dtype=bool)
    for _ in range(60):
        arena.step(DT, force, torque)
        a, b = arena.contacts.a, arena.contacts.b
        robots = b >= 0
        assert np.array_equal(tile[a[robots]], tile[b[robots]])
        met[a[robots]] = met[b[robots]] = True
    assert met.all()  # each met its own tile's partner
    local_x = arena.x - row_offset[:, 0]  # all tiles alike, to the offsets' rounding
    assert np.allclose(local_x, np.tile(local_x[:2], TILES), rtol=0.0, atol=1e-12)


def test_a_robot_that_breaks_into_another_tile_touches_nothing_there() -> None:
    """Tile 0's robot put where tile 1's robot and east wall are (as a diverging robot
    could fly): the tiles' collision filters keep them apart; in its own tile it does
    touch what is there."""
    local = [(1.0, 1.5, 0.0), (3.9, 1.5, 0.0)]
    arena, offsets, _ = _tiled(local, [0, 1], [])
    intruder = np.array([[offsets[1, 0] + 3.9, offsets[1, 1] + 1.5, 0.0]])
    arena.place(np.array([0]), intruder)
    for _ in range(5):
        arena.step(DT, np.zeros(2), np.zeros(2))
    assert 0 not in arena.contacts.a.tolist()  # neither the robot nor the wall of tile 1
    assert arena.contacts.a.tolist() == [1] and arena.contacts.b.tolist() == [WALL]
    home = np.array([[offsets[0, 0] + 3.9, offsets[0, 1] + 1.5, 0.0]])
    arena.place(np.array([0]), home)
    arena.step(DT, np.zeros(2), np.zeros(2))
    assert arena.contacts.a.tolist() == [0, 1]  # its own tile's wall: touched
