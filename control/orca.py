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
    p = rel_position
    rv = velocity[:, None, :] - other_velocity
    dist2 = _dot(p, p)
    r = combined_radius
    r2 = r * r
    inv_tau = 1.0 / time_horizon
    with np.errstate(divide="ignore", invalid="ignore"):
        w = rv - inv_tau * p
        w_len2 = _dot(w, w)
        dot1 = _dot(w, p)
        cutoff = (dot1 < 0.0) & (dot1 * dot1 > r2 * w_len2)
        w_len = np.sqrt(w_len2)
        unit_w = w / np.where(w_len > 0.0, w_len, 1.0)[..., None]
        cut_dir = np.stack((unit_w[..., 1], -unit_w[..., 0]), axis=-1)
        cut_u = ((r * inv_tau - w_len)[..., None]) * unit_w
        leg = np.sqrt(np.maximum(dist2 - r2, 0.0))
        px, py = p[..., 0], p[..., 1]
        left = _det(p, w) > 0.0
        inv_d2 = 1.0 / np.where(dist2 > 0.0, dist2, 1.0)
        left_dir = np.stack((px * leg - py * r, px * r + py * leg), axis=-1)
        right_dir = -np.stack((px * leg + py * r, -px * r + py * leg), axis=-1)
        leg_dir = np.where(left[..., None], left_dir, right_dir) * inv_d2[..., None]
        leg_u = _dot(rv, leg_dir)[..., None] * leg_dir - rv
        # already overlapping: the cut-off disc of one control period
        inv_dt = 1.0 / dt
        wc = rv - inv_dt * p
        wc_len = np.sqrt(_dot(wc, wc))
        unit_c = wc / np.where(wc_len > 0.0, wc_len, 1.0)[..., None]
        col_dir = np.stack((unit_c[..., 1], -unit_c[..., 0]), axis=-1)
        col_u = ((r * inv_dt - wc_len)[..., None]) * unit_c
    apart = (dist2 > r2)[..., None]
    direction = np.where(apart, np.where(cutoff[..., None], cut_dir, leg_dir), col_dir)
    u = np.where(apart, np.where(cutoff[..., None], cut_u, leg_u), col_u)
    return velocity[:, None, :] + 0.5 * u, direction


def _program_on_line(point: FloatArray, direction: FloatArray, valid: BoolArray, line: int,
                     radius: FloatArray, optimum: FloatArray, along: bool
                     ) -> tuple[BoolArray, FloatArray]:
    """RVO2's ``linearProgram1`` for rows (n,): the best point on line ``line`` inside the
    speed disc and every earlier valid half-plane; ``along``: the farthest point in the
    direction ``optimum`` instead of the nearest to it. Returns (feasible, result)."""
    p, d = point[:, line], direction[:, line]
    dot = _dot(p, d)
    disc = dot * dot + radius * radius - _dot(p, p)
    ok = disc >= 0.0
    root = np.sqrt(np.maximum(disc, 0.0))
    t_left, t_right = -dot - root, -dot + root
    if line:
        dj, pj, vj = direction[:, :line], point[:, :line], valid[:, :line]
        denominator = _det(d[:, None, :], dj)
        numerator = _det(dj, p[:, None, :] - pj)
        parallel = np.abs(denominator) <= EPSILON
        ok &= ~(vj & parallel & (numerator < 0.0)).any(axis=1)
        t = numerator / np.where(parallel, 1.0, denominator)
        use = vj & ~parallel
        t_right = np.minimum(t_right, np.where(use & (denominator >= 0.0), t, np.inf).min(axis=1))
        t_left = np.maximum(t_left, np.where(use & (denominator < 0.0), t, -np.inf).max(axis=1))
        ok &= t_left <= t_right
    if along:
        t = np.where(_dot(optimum, d) > 0.0, t_right, t_left)
    else:
        t = np.minimum(np.maximum(_dot(d, optimum - p), t_left), t_right)
    return ok, p + t[:, None] * d


def _program(point: FloatArray, direction: FloatArray, valid: BoolArray, radius: FloatArray,
             optimum: FloatArray, along: bool) -> tuple[IntArray, FloatArray]:
    """RVO2's ``linearProgram2`` for rows (n,) over lines (n, L): the velocity nearest
    ``optimum`` (``along``: farthest in its direction) in the speed disc and every valid
    half-plane. Returns (the first line that made it infeasible, L if none; result)."""
    n, lines = valid.shape
    if along:
        result = optimum * radius[:, None]
    else:
        speed2 = _dot(optimum, optimum)
        scale = np.where(speed2 > radius * radius,
                         radius / np.sqrt(np.where(speed2 > 0.0, speed2, 1.0)), 1.0)
        result = optimum * scale[:, None]
    failed = np.full(n, lines, dtype=np.int64)
    for i in range(lines):
        outside = (valid[:, i] & (failed == lines)
                   & (_det(direction[:, i], point[:, i] - result) > 0.0))
        if not outside.any():
            continue
        rows = np.flatnonzero(outside)
        ok, new = _program_on_line(point[rows], direction[rows], valid[rows], i, radius[rows],
                                   optimum[rows], along)
        result[rows[ok]] = new[ok]
        failed[rows[~ok]] = i
    return failed, result


def _least_violation(point: FloatArray, direction: FloatArray, valid: BoolArray,
                     begin: IntArray, radius: FloatArray, result: FloatArray) -> FloatArray:
    """RVO2's ``linearProgram3`` for rows (n,): from line ``begin`` on, the velocity that
    minimises the largest violation of the half-planes (no obstacle lines)."""
    result = result.copy()
    distance = np.zeros(len(result))
    for i in range(valid.shape[1]):
        pi, di = point[:, i], direction[:, i]
        worse = valid[:, i] & (i >= begin) & (_det(di, pi - result) > distance)
        if not worse.any():
            continue
        rows = np.flatnonzero(worse)
        pi, di = pi[rows], di[rows]
        pj, dj = point[rows, :i], direction[rows, :i]
        determinant = _det(di[:, None, :], dj)
        parallel = np.abs(determinant) <= EPSILON
        keep = valid[rows, :i] & ~(parallel & (_dot(di[:, None, :], dj) > 0.0))
        shift = _det(dj, pi[:, None, :] - pj) / np.where(parallel, 1.0, determinant)
        proj_point = np.where(parallel[..., None], 0.5 * (pi[:, None, :] + pj),
                              pi[:, None, :] + shift[..., None] * di[:, None, :])
        proj_dir = dj - di[:, None, :]
        norm = np.sqrt(_dot(proj_dir, proj_dir))
        proj_dir = proj_dir / np.where(norm > 0.0, norm, 1.0)[..., None]
        optimum = np.stack((-di[:, 1], di[:, 0]), axis=-1)
        failed, new = _program(proj_point, proj_dir, keep, radius[rows], optimum, True)
        ok = failed >= i
        result[rows[ok]] = new[ok]
        distance[rows] = _det(di, pi - result[rows])
    return result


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
    if valid.shape[1] == 0:
        return _program(np.zeros((len(velocity), 0, 2)), np.zeros((len(velocity), 0, 2)),
                        valid, radius, preferred, False)[1]
    point, direction = orca_lines(velocity, rel_position, other_velocity, combined_radius,
                                  time_horizon, dt)
    point = np.where(valid[..., None], point, 0.0)
    direction = np.where(valid[..., None], direction, 0.0)
    failed, result = _program(point, direction, valid, radius, preferred, False)
    infeasible = failed < valid.shape[1]
    if infeasible.any():
        rows = np.flatnonzero(infeasible)
        result[rows] = _least_violation(point[rows], direction[rows], valid[rows],
                                        failed[rows], radius[rows], result[rows])
    return result
