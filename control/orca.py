"""Optimal reciprocal collision avoidance (ORCA) for many robots at once.

Van den Berg, Guy, Lin and Manocha, "Reciprocal n-body collision avoidance" (2011), as
the RVO2 library computes one agent's new velocity, here for N robots in numpy arrays:

1. **the ORCA half-planes**: each neighbour j (relative position ``p``, relative velocity
   ``v_rel = v_i - v_j``, combined radius ``R``) forbids the velocities that collide within
   the time horizon ``tau``: the truncated cone (the velocity obstacle) with apex 0, legs
   tangent to the disc of radius R at ``p``, cut off by the disc of radius ``R / tau`` at
   ``p / tau``. ``u`` is the smallest change of ``v_rel`` that leaves it (to the nearest
   leg or the cut-off arc); robot i takes half the change: the half-plane of velocities
   ``(v - (v_i + u / 2)) . n >= 0``, n the outward normal at the exit point. Robots already
   overlapping use the cut-off disc of one control period instead (they separate within
   it);
2. **the linear program** (RVO2's ``linearProgram2``): the velocity nearest the preferred
   one inside every half-plane and the max-speed disc, by incremental 2D linear
   programming: the half-planes are taken in order (the neighbours nearest first); when the
   current optimum violates one, the new optimum lies on its line (a 1D program on the
   line, clipped by the speed disc and every earlier half-plane);
3. when the half-planes have no common point inside the disc (a dense crowd), the velocity
   that violates them least (the largest distance to a line, minimised; RVO2's
   ``linearProgram3``) on the remaining lines.

Vectorised over the robots: every loop runs over the neighbour columns (k) and, inside, an
array over the earlier columns, never over robots; step 3 runs only for the robots whose
program was infeasible. Units: m, m/s, s; world frame.
"""

from __future__ import annotations

import numpy as np

from robotarena.control._arrays import BoolArray, FloatArray, IntArray

EPSILON = 1e-5
"""Lines whose directions' cross product is at most this are parallel (RVO2's epsilon)."""


def _det(a: FloatArray, b: FloatArray) -> FloatArray:
    return np.asarray(a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0])


def _dot(a: FloatArray, b: FloatArray) -> FloatArray:
    return np.asarray(a[..., 0] * b[..., 0] + a[..., 1] * b[..., 1])


def orca_lines(velocity: FloatArray, rel_position: FloatArray, other_velocity: FloatArray,
               combined_radius: FloatArray, time_horizon: float, dt: float
               ) -> tuple[FloatArray, FloatArray]:
    """The ORCA half-planes of N robots against k neighbours each.

    Args:
        velocity: (N, 2) each robot's current velocity, m/s.
        rel_position: (N, k, 2) each neighbour's position minus the robot's, m.
        other_velocity: (N, k, 2) each neighbour's velocity, m/s.
        combined_radius: (N, k) the robot's radius plus the neighbour's, m.
        time_horizon: tau, s (> 0). dt: the control period, s (> 0): the horizon for
            robots that already overlap.

    Returns:
        ``(point, direction)``, each (N, k, 2), m/s: the allowed velocities ``u`` lie on
        the left of the line through ``point`` along the unit ``direction``,
        ``det(direction, point - u) <= 0`` (RVO2's convention).
    """
    qx, qy, dx, dy = _lines_xy(velocity[:, 0:1], velocity[:, 1:2], rel_position[..., 0],
                               rel_position[..., 1], other_velocity[..., 0],
                               other_velocity[..., 1], combined_radius, time_horizon, dt)
    return np.stack((qx, qy), axis=-1), np.stack((dx, dy), axis=-1)


def _lines_xy(vx: FloatArray, vy: FloatArray, px: FloatArray, py: FloatArray,
              ox: FloatArray, oy: FloatArray, r: FloatArray, time_horizon: float, dt: float
              ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """:func:`orca_lines` on components: own velocity (N, 1), the neighbours' relative
    positions and velocities (N, k); returns the points' and directions' x and y."""
    rx, ry = vx - ox, vy - oy  # relative velocity
    dist2 = px * px + py * py
    r2 = r * r
    inv_tau = 1.0 / time_horizon
    with np.errstate(divide="ignore", invalid="ignore"):
        wx, wy = rx - inv_tau * px, ry - inv_tau * py
        w_len2 = wx * wx + wy * wy
        dot1 = wx * px + wy * py
        cutoff = (dot1 < 0.0) & (dot1 * dot1 > r2 * w_len2)
        w_len = np.sqrt(w_len2)
        inv_w = 1.0 / np.where(w_len > 0.0, w_len, 1.0)
        uwx, uwy = wx * inv_w, wy * inv_w
        cut = r * inv_tau - w_len
        leg = np.sqrt(np.maximum(dist2 - r2, 0.0))
        side = np.where(px * wy - py * wx > 0.0, 1.0, -1.0)  # the left leg, or the right
        inv_d2 = 1.0 / np.where(dist2 > 0.0, dist2, 1.0)
        lx, ly = (side * px * leg - py * r) * inv_d2, (px * r + side * py * leg) * inv_d2
        along = rx * lx + ry * ly
        # already overlapping: the cut-off disc of one control period
        inv_dt = 1.0 / dt
        cx, cy = rx - inv_dt * px, ry - inv_dt * py
        c_len = np.sqrt(cx * cx + cy * cy)
        inv_c = 1.0 / np.where(c_len > 0.0, c_len, 1.0)
        ucx, ucy = cx * inv_c, cy * inv_c
        col = r * inv_dt - c_len
    apart = dist2 > r2
    on_cut = apart & cutoff
    on_leg = apart & ~cutoff
    dx = np.where(on_leg, lx, np.where(on_cut, uwy, ucy))
    dy = np.where(on_leg, ly, np.where(on_cut, -uwx, -ucx))
    ux = np.where(on_leg, along * lx - rx, np.where(on_cut, cut * uwx, col * ucx))
    uy = np.where(on_leg, along * ly - ry, np.where(on_cut, cut * uwy, col * ucy))
    return vx + 0.5 * ux, vy + 0.5 * uy, dx, dy


def _line_optima(px: FloatArray, py: FloatArray, dx: FloatArray, dy: FloatArray,
                 valid: BoolArray, radius: FloatArray, ox: FloatArray, oy: FloatArray,
                 along: bool) -> tuple[BoolArray, FloatArray, FloatArray]:
    """RVO2's ``linearProgram1`` for every line of every row at once, (n, L) each: the best
    point on line i inside the speed disc and every earlier valid half-plane (nearest the
    optimum ``(ox, oy)`` (n,), or with ``along`` the farthest in its direction); it does not
    depend on the program's current result, so one table serves the whole program.
    Returns (feasible, x, y)."""
    lines = valid.shape[1]
    dot = px * dx + py * dy
    disc = dot * dot + (radius * radius)[:, None] - (px * px + py * py)
    ok = disc >= 0.0
    root = np.sqrt(np.maximum(disc, 0.0))
    t_left, t_right = -dot - root, -dot + root
    if lines > 1:  # line j bounds line i, j < i: the pairs in order of i, then j
        i, j = np.tril_indices(lines, -1)
        starts = (np.arange(1, lines) * np.arange(lines - 1)) // 2  # line i's first pair
        den = dx[:, i] * dy[:, j] - dy[:, i] * dx[:, j]
        num = dx[:, j] * (py[:, i] - py[:, j]) - dy[:, j] * (px[:, i] - px[:, j])
        earlier = valid[:, j]
        parallel = np.abs(den) <= EPSILON
        blocked = np.logical_or.reduceat(earlier & parallel & (num < 0.0), starts, axis=1)
        t = num / np.where(parallel, 1.0, den)
        use = earlier & ~parallel
        right = np.minimum.reduceat(np.where(use & (den >= 0.0), t, np.inf), starts, axis=1)
        left = np.maximum.reduceat(np.where(use & (den < 0.0), t, -np.inf), starts, axis=1)
        ok[:, 1:] &= ~blocked
        t_right[:, 1:] = np.minimum(t_right[:, 1:], right)
        t_left[:, 1:] = np.maximum(t_left[:, 1:], left)
        ok &= t_left <= t_right
    if along:
        t = np.where(ox[:, None] * dx + oy[:, None] * dy > 0.0, t_right, t_left)
    else:
        t = dx * (ox[:, None] - px) + dy * (oy[:, None] - py)
        t = np.minimum(np.maximum(t, t_left), t_right)
    return ok, px + t * dx, py + t * dy


def _program(px: FloatArray, py: FloatArray, dx: FloatArray, dy: FloatArray,
             valid: BoolArray, radius: FloatArray, ox: FloatArray, oy: FloatArray,
             along: bool) -> tuple[IntArray, FloatArray, FloatArray]:
    """RVO2's ``linearProgram2`` for rows (n,) over lines (n, L): the velocity nearest the
    optimum (``along``: farthest in its direction) in the speed disc and every valid
    half-plane. Returns (the first line that made it infeasible, L if none; x; y)."""
    n, lines = valid.shape
    if along:
        rx, ry = ox * radius, oy * radius
    else:
        speed2 = ox * ox + oy * oy
        scale = np.where(speed2 > radius * radius,
                         radius / np.sqrt(np.where(speed2 > 0.0, speed2, 1.0)), 1.0)
        rx, ry = ox * scale, oy * scale
    failed = np.full(n, lines, dtype=np.int64)
    # rows whose start violates no half-plane keep it: the program changes nothing there
    need = np.flatnonzero((valid & (dx * (py - ry[:, None]) - dy * (px - rx[:, None]) > 0.0))
                          .any(axis=1))
    if len(need) == 0:
        return failed, rx, ry
    px, py, dx, dy, valid = px[need], py[need], dx[need], dy[need], valid[need]
    ok, tx, ty = _line_optima(px, py, dx, dy, valid, radius[need], ox[need], oy[need], along)
    sx, sy = rx[need], ry[need]
    stopped = np.full(len(need), lines, dtype=np.int64)
    running = np.ones(len(need), dtype=bool)
    for i in range(lines):
        outside = running & valid[:, i] & (dx[:, i] * (py[:, i] - sy)
                                           - dy[:, i] * (px[:, i] - sx) > 0.0)
        move = outside & ok[:, i]
        sx, sy = np.where(move, tx[:, i], sx), np.where(move, ty[:, i], sy)
        stop = outside & ~ok[:, i]
        stopped[stop] = i
        running &= ~stop
    rx, ry = rx.copy(), ry.copy()
    rx[need], ry[need], failed[need] = sx, sy, stopped
    return failed, rx, ry


def _least_violation(px: FloatArray, py: FloatArray, dx: FloatArray, dy: FloatArray,
                     valid: BoolArray, begin: IntArray, radius: FloatArray, rx: FloatArray,
                     ry: FloatArray) -> tuple[FloatArray, FloatArray]:
    """RVO2's ``linearProgram3`` for rows (n,): from line ``begin`` on, the velocity that
    minimises the largest violation of the half-planes (no obstacle lines)."""
    rx, ry = rx.copy(), ry.copy()
    distance = np.zeros(len(rx))
    for i in range(valid.shape[1]):
        worse = valid[:, i] & (i >= begin) & (dx[:, i] * (py[:, i] - ry)
                                              - dy[:, i] * (px[:, i] - rx) > distance)
        if not worse.any():
            continue
        rows = np.flatnonzero(worse)
        pix, piy = px[rows, i:i + 1], py[rows, i:i + 1]
        dix, diy = dx[rows, i:i + 1], dy[rows, i:i + 1]
        pjx, pjy, djx, djy = px[rows, :i], py[rows, :i], dx[rows, :i], dy[rows, :i]
        determinant = dix * djy - diy * djx
        parallel = np.abs(determinant) <= EPSILON
        keep = valid[rows, :i] & ~(parallel & (dix * djx + diy * djy > 0.0))
        shift = (djx * (piy - pjy) - djy * (pix - pjx)) / np.where(parallel, 1.0, determinant)
        qx = np.where(parallel, 0.5 * (pix + pjx), pix + shift * dix)
        qy = np.where(parallel, 0.5 * (piy + pjy), piy + shift * diy)
        ex, ey = djx - dix, djy - diy
        norm = np.sqrt(ex * ex + ey * ey)
        norm = np.where(norm > 0.0, norm, 1.0)
        failed, nx, ny = _program(qx, qy, ex / norm, ey / norm, keep, radius[rows],
                                  -diy[:, 0], dix[:, 0], True)
        ok = failed >= i
        rx[rows] = np.where(ok, nx, rx[rows])
        ry[rows] = np.where(ok, ny, ry[rows])
        distance[rows] = dix[:, 0] * (piy[:, 0] - ry[rows]) - diy[:, 0] * (pix[:, 0] - rx[rows])
    return rx, ry


def feasible(point: FloatArray, direction: FloatArray, valid: BoolArray,
             max_speed: FloatArray, preferred: FloatArray) -> BoolArray:
    """Whether the valid half-planes (N, k) of :func:`orca_lines` and the speed disc have a
    common velocity (RVO2's ``linearProgram2`` succeeds from ``preferred`` (N, 2)), (N,)."""
    radius = np.broadcast_to(np.asarray(max_speed, dtype=np.float64), (len(valid),))
    px, py = np.where(valid, point[..., 0], 0.0), np.where(valid, point[..., 1], 0.0)
    dx, dy = np.where(valid, direction[..., 0], 0.0), np.where(valid, direction[..., 1], 0.0)
    failed, _, _ = _program(px, py, dx, dy, valid, radius, preferred[:, 0], preferred[:, 1],
                            False)
    return np.asarray(failed == valid.shape[1])


def orca_velocity(velocity: FloatArray, preferred: FloatArray, rel_position: FloatArray,
                  other_velocity: FloatArray, valid: BoolArray, combined_radius: FloatArray,
                  time_horizon: float, max_speed: FloatArray, dt: float) -> FloatArray:
    """The ORCA velocity of N robots, (N, 2) m/s: the velocity nearest ``preferred`` (N, 2)
    that avoids every valid neighbour (N, k) for ``time_horizon`` s, at most ``max_speed``
    (N,) m/s. The other arguments as :func:`orca_lines`; neighbours nearest first (the
    order of the incremental program, as RVO2 takes them)."""
    velocity = np.asarray(velocity, dtype=np.float64)
    preferred = np.asarray(preferred, dtype=np.float64)
    radius = np.broadcast_to(np.asarray(max_speed, dtype=np.float64), (len(velocity),))
    ox, oy = preferred[:, 0], preferred[:, 1]
    if valid.shape[1] == 0:
        empty = np.zeros((len(velocity), 0))
        _, rx, ry = _program(empty, empty, empty, empty, valid, radius, ox, oy, False)
        return np.column_stack((rx, ry))
    qx, qy, ex, ey = _lines_xy(velocity[:, 0:1], velocity[:, 1:2], rel_position[..., 0],
                               rel_position[..., 1], other_velocity[..., 0],
                               other_velocity[..., 1], combined_radius, time_horizon, dt)
    px, py = np.where(valid, qx, 0.0), np.where(valid, qy, 0.0)
    dx, dy = np.where(valid, ex, 0.0), np.where(valid, ey, 0.0)
    failed, rx, ry = _program(px, py, dx, dy, valid, radius, ox, oy, False)
    rows = np.flatnonzero(failed < valid.shape[1])
    if len(rows):
        rx[rows], ry[rows] = _least_violation(px[rows], py[rows], dx[rows], dy[rows],
                                              valid[rows], failed[rows], radius[rows],
                                              rx[rows], ry[rows])
    return np.column_stack((rx, ry))
