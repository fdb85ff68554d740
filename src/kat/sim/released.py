"""The ``released`` regime's behaviours and server model (compiled): the keepers and takers of the
thesis's released simulator, RoboCup# (``HyperNEAT Keepaway/Sources/KeepAway/FixedKeepawayPlayer.cs``,
a UvA Trilearn / keepaway 0.6 port), on RoboCup#'s server (``Sources/RoboCup/SoccerServer``:
``Player.cs`` dash/turn/kick, ``MovableObject.cs`` movement, ``Stadium.cs`` collisions).

Rules in docs/simulator.md ("The released regime"), each switch and its C# source in docs/fidelity.md.
Angles are in degrees where the C# players use degrees; body directions stay unit vectors in ``world``.

Per-player memory the C# players keep between cycles (trajectory-change counters, the intercept
bookkeeping, the last five ball positions) lives in ``mem`` (rows 0..n-1 players, row n shared), the
spare rows of the episode's GetOpen work array (see :func:`kat.sim.episode.allocate_work`).
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from kat.sim.params import (
    P_BACCEL,
    P_BDECAY,
    P_BRAND,
    P_BSIZE,
    P_BSPEED,
    P_CONE,
    P_DASH_RATE,
    P_GETOPEN_R,
    P_HOLD_DANGER,
    P_INERTIA,
    P_KD,
    P_KICK_RATE,
    P_KMARGIN,
    P_KRAND,
    P_MARK_DIST,
    P_MARK_SKIP,
    P_MAXPOWER,
    P_PACCEL,
    P_PASS_END,
    P_PASS_LEAD,
    P_PDECAY,
    P_PNOISE,
    P_PRAND,
    P_PSIZE,
    P_PSPEED,
)
from kat.sim.physics import disc_noise, disc_point
from kat.sim.state import BX, BY, C_CYCLE, VX, VY, X, Y

_jit = nb.njit(cache=True, nogil=True, inline="always")
# Without NRT: none of these functions allocates or returns an array (their caller in kat.sim.episode
# owns every array and outlives the call), so the reference counts numba would update on every call
# that passes arrays (a quarter of the time by perf in round 3) are not needed.
_njit = nb.njit(cache=True, nogil=True, _nrt=False)

# columns of a player's row of ``mem``
M_CHG = 0  # trajectoryChanges
M_SAME = 1  # trajectorySame
M_TURNS = 2  # turns (intercept)
M_PBX = 3  # prevBallPos
M_PBY = 4
M_TLI = 5  # timeLastIntercepted
M_OIX = 6  # posOldIntercept
M_OIY = 7
M_DONE = 8  # a primary command was issued this cycle
M_TURNED = 9  # a turn is pending: new body direction in M_NBX, M_NBY
M_NBX = 10
M_NBY = 11
M_BODY = 12  # body direction this cycle, degrees
M_COS = 13  # cos and sin of M_BODY (in radians), as every use computes them
M_SIN = 14
N_MEM = 15
# the shared row n of ``mem``: ring of the last 5 ball positions, its length, the previous ball velocity
R_COUNT = 0
R_X = 1  # 1..5
R_Y = 6  # 6..10
R_PVX = 11
R_PVY = 12
RING = 5

DEG = 180.0 / math.pi
RAD = math.pi / 180.0
K_ILLEGAL = 0
K_DASH = 1
K_TURN = 2
KEEPER_HOLD_RATIO = 0.7  # holdBall(0.7) in keeperWithBall
TAKER_HOLD_RATIO = 0.3  # holdBall(0.3) in taker()
CLOSE_KICK_RATIO = 0.16  # kickBallCloseToBody(0, 0.16) in kickTo
PASS_DASH_POWER = 100.0  # predictPlayerPosAfterNrCycles(teammate, 4, 100, ...) for the pass target
MAX_MOMENT = 180.0
MIN_POWER = -100.0
COLLISION_EPS = 1e-10
SELF_PREDICTION_CAP = 200  # bound on predictNrCyclesToPoint's self loop (the C# loop has none)
# The per-cycle prediction cache (rows of the episode's work array, see allocate_work): within one cycle
# the world does not change, so every player's predicted ball position after c cycles depends only on
# which velocity ball_velocity_for picks (its mode) and c, and cycles_to_point(o, me, point) only on o,
# the point and whether o == me. Row 2 (mode * N_PRED + c): ball x, y, (for mode 0: the factor g(c) of
# predict_ball, set at the episode's start), then the cycles of player o predicted by another player
# (column CACHE_OTHER + o, -1 not computed yet); the next row: by itself (column o). Mode 0's ball
# positions are filled at the start of each cycle (fill_predictions), modes 1 and 2 when a player first
# reads them (need_mode, before the loops), so the loops that read them call no function.
N_PRED = 32  # c = 0..31, the counts fastest_in_set and cycles_to_ball reach
N_MODES = 3
CACHE_ROWS = 2 * N_MODES * N_PRED
# After them, GetOpen's inverse distances of this cycle: row CACHE_ROWS + j, column g holds
# 1 / dist(player j, grid point g) (0 where they coincide), filled for all players and grid points
# when the cycle's first GetOpen needs them (the same values for every keeper; column 0 of row
# CACHE_ROWS is -1 until then). Row CACHE_ROWS + n: their column sums over all players (see get_open).
CACHE_G = 2
CACHE_OTHER = 3


@_jit
def norm_deg(a: float) -> float:
    while a > 180.0:
        a -= 360.0
    while a < -180.0:
        a += 360.0
    return a


@_jit
def theta_deg(x: float, y: float) -> float:
    """Vector.Theta in degrees (0 for the zero vector)."""
    if x == 0.0 and y == 0.0:
        return 0.0
    return math.atan2(y, x) * DEG


@_jit
def dist(ax: float, ay: float, bx: float, by: float) -> float:
    dx = ax - bx
    dy = ay - by
    return math.sqrt(dx * dx + dy * dy)


@_jit
def line_distance(px: float, py: float, ang: float, qx: float, qy: float) -> float:
    """Distance of q from the line through p with direction ``ang`` (degrees)."""
    ux = math.cos(ang * RAD)
    uy = math.sin(ang * RAD)
    return abs((qx - px) * uy - (qy - py) * ux)


@_jit
def geom_sum(first: float, ratio: float, n: float) -> float:
    return first * (1.0 - math.pow(ratio, n)) / (1.0 - ratio)


# --- ball prediction (predictBallPosAfterNrCycles) -------------------------------------------------

@_jit
def ball_velocity_for(world: np.ndarray, mem: np.ndarray, i: int, cycles: float) -> tuple[float, float]:
    """The ball velocity player ``i`` extrapolates over ``cycles``: the current one while the trajectory
    is settled (or for fewer than 3 cycles), the mean of the last displacements after repeated changes,
    else none (the ball is taken to stay where it is)."""
    nb_ = world.shape[0] - 1
    if mem[i, M_SAME] > 3 or cycles < 3:
        return world[nb_, VX], world[nb_, VY]
    if mem[i, M_CHG] > 2:
        n = mem.shape[0] - 1
        count = int(mem[n, R_COUNT])
        if count > 1:
            # the sum of successive differences / (count - 1) telescopes to (last - first) / (count - 1)
            return ((mem[n, R_X + count - 1] - mem[n, R_X]) / (count - 1),
                    (mem[n, R_Y + count - 1] - mem[n, R_Y]) / (count - 1))
    return 0.0, 0.0


@_jit
def predict_ball(world: np.ndarray, mem: np.ndarray, i: int, cycles: float,
                 prm: np.ndarray) -> tuple[float, float]:
    nb_ = world.shape[0] - 1
    vx, vy = ball_velocity_for(world, mem, i, cycles)
    g = (1.0 - math.pow(prm[P_BDECAY], cycles)) / (1.0 - prm[P_BDECAY])
    return world[nb_, X] + vx * g, world[nb_, Y] + vy * g


@_jit
def ball_mode(mem: np.ndarray, i: int, cycles: int) -> int:
    """Which velocity ball_velocity_for(i, cycles) extrapolates: 0 the current one, 1 the ring mean,
    2 none (the same tests in the same order)."""
    if mem[i, M_SAME] > 3 or cycles < 3:
        return 0
    if mem[i, M_CHG] > 2 and int(mem[mem.shape[0] - 1, R_COUNT]) > 1:
        return 1
    return 2


@_jit
def ball_factors(prm: np.ndarray, cache: np.ndarray) -> None:
    """g(c) = (1 - decay^c) / (1 - decay) for c < N_PRED, predict_ball's factor (the same expression),
    in column CACHE_G of the mode-0 rows: it depends only on the parameters."""
    d = prm[P_BDECAY]
    for c in range(N_PRED):
        cache[2 * c, CACHE_G] = (1.0 - math.pow(d, float(c))) / (1.0 - d)


@_njit
def fill_mode(world: np.ndarray, mem: np.ndarray, cache: np.ndarray, mode: int) -> None:
    """The cache rows of ``mode`` (see ball_row): predict_ball(me, c) for c < N_PRED (the velocity
    ball_velocity_for picks in that mode, times g(c), added to the ball's position: the same
    operations), no cycles computed yet."""
    n = world.shape[0] - 1
    if mode == 0:
        vx = world[n, VX]
        vy = world[n, VY]
    elif mode == 1:
        count = int(mem[n, R_COUNT])
        vx = (mem[n, R_X + count - 1] - mem[n, R_X]) / (count - 1)
        vy = (mem[n, R_Y + count - 1] - mem[n, R_Y]) / (count - 1)
    else:
        vx = 0.0
        vy = 0.0
    for c in range(0 if mode == 0 else 3, 4 if mode == 2 else N_PRED):
        row = 2 * (mode * N_PRED + c)
        g = cache[2 * c, CACHE_G]
        cache[row, 0] = world[n, X] + vx * g
        cache[row, 1] = world[n, Y] + vy * g
        for o in range(n):
            cache[row, CACHE_OTHER + o] = -1.0
            cache[row + 1, o] = -1.0
    if mode != 0:
        cache[2 * mode * N_PRED, 0] = 1.0


@_njit
def fill_predictions(world: np.ndarray, mem: np.ndarray, cache: np.ndarray) -> None:
    """This cycle's cache: mode 0's rows filled, modes 1 and 2 marked empty (filled by need_mode when a
    player first reads them: most cycles nobody does), GetOpen's inverse distances not filled."""
    fill_mode(world, mem, cache, 0)
    cache[2 * N_PRED, 0] = 0.0
    cache[4 * N_PRED, 0] = 0.0
    cache[CACHE_ROWS, 0] = -1.0


@_jit
def need_mode(world: np.ndarray, mem: np.ndarray, cache: np.ndarray, mode: int) -> None:
    """Fill ``mode``'s rows if this cycle has not yet (the world does not change while the players
    choose their commands, so filling late gives the same values). Its flag is column 0 of the mode's
    row for c = 0, which ball_row never returns."""
    if mode != 0 and cache[2 * mode * N_PRED, 0] == 0.0:
        fill_mode(world, mem, cache, mode)


@_jit
def ball_row(mode: int, c: int) -> int:
    """The cache row of predict_ball(me, c) for a player whose mode for c >= 3 is ``mode`` =
    ball_mode(mem, me, 3) (c < 3 always extrapolates the current velocity). Mode 2 (no velocity)
    predicts the same point for every c >= 3, so they share one row: the cycles to it too."""
    if c < 3:
        return 2 * c
    if mode == 2:
        return 2 * (2 * N_PRED + 3)
    return 2 * (mode * N_PRED + c)


# --- the players' model of their own motion ----------------------------------------------------------
# The innermost chain (turn_towards_cs, move_step, command_to_move, called hundreds of times a cycle)
# takes the motion parameters as a tuple of floats, passed by value: a non-inlined call with the
# ``prm`` array would update its reference count twice per call.
MM_KD, MM_INERTIA, MM_DECAY, MM_DASH_RATE, MM_SPEED, MM_MAXPOWER = range(6)
Motion = tuple[float, float, float, float, float, float]


@_jit
def motion(prm: np.ndarray) -> Motion:
    """The motion model's parameters of ``prm`` (indices MM_*)."""
    return prm[P_KD], prm[P_INERTIA], prm[P_PDECAY], prm[P_DASH_RATE], prm[P_PSPEED], prm[P_MAXPOWER]


@_jit
def after_dash_cs(power: float, px: float, py: float, vx: float, vy: float, c: float, s: float,
                  mm: Motion) -> tuple[float, float, float, float]:
    """predictStateAfterDash along a body direction of cosine ``c`` and sine ``s``: the players' model
    (acceleration not capped, speed capped)."""
    a = power * mm[MM_DASH_RATE]
    vx += a * c
    vy += a * s
    sq = vx * vx + vy * vy
    smax = mm[MM_SPEED]
    # below this the root is below smax (it is monotone and the margin dwarfs its rounding): skip it
    if sq > smax * smax * (1.0 - 1e-9):
        sp = math.sqrt(sq)
        if sp > smax:
            vx *= smax / sp
            vy *= smax / sp
    px += vx
    py += vy
    d = mm[MM_DECAY]
    return px, py, vx * d, vy * d


@_jit
def after_dash(power: float, px: float, py: float, vx: float, vy: float, ang: float,
               mm: Motion) -> tuple[float, float, float, float]:
    """predictStateAfterDash along ``ang`` (degrees)."""
    return after_dash_cs(power, px, py, vx, vy, math.cos(ang * RAD), math.sin(ang * RAD), mm)


@_jit
def after_turn(moment: float, px: float, py: float, vx: float, vy: float, ang: float,
               mm: Motion) -> tuple[float, float, float, float, float]:
    """predictStateAfterTurn: the body turns by moment / (1 + inertia * speed), then the player drifts."""
    ang = norm_deg(ang + moment / (1.0 + mm[MM_INERTIA] * math.sqrt(vx * vx + vy * vy)))
    d = mm[MM_DECAY]
    return px + vx, py + vy, vx * d, vy * d, ang


@_jit
def after_command(kind: int, value: float, px: float, py: float, vx: float, vy: float, ang: float,
                  mm: Motion) -> tuple[float, float, float, float, float]:
    """predictStateAfterCommand (an illegal command counts as a dash of power 0.01)."""
    if kind == K_TURN:
        return after_turn(value, px, py, vx, vy, ang, mm)
    power = value if kind == K_DASH else 0.01
    px, py, vx, vy = after_dash(power, px, py, vx, vy, ang, mm)
    return px, py, vx, vy, ang


@_jit
def drift(px: float, py: float, vx: float, vy: float, cycles: int, power: float, ang: float,
          mm: Motion) -> tuple[float, float, float, float]:
    """predictPlayerPosAfterNrCycles: ``cycles`` dashes of ``power`` along ``ang`` (its cosine and sine
    computed once: the same values every dash would compute)."""
    c = math.cos(ang * RAD)
    s = math.sin(ang * RAD)
    for _ in range(cycles):
        px, py, vx, vy = after_dash_cs(power, px, py, vx, vy, c, s, mm)
    return px, py, vx, vy


@_jit
def angle_for_turn(ang: float, speed: float, mm: Motion) -> float:
    a = ang * (1.0 + mm[MM_INERTIA] * speed)
    return min(MAX_MOMENT, max(-MAX_MOMENT, a))


@_jit
def power_for_dash_cs(rx: float, ry: float, c: float, s: float, vx: float, vy: float, cycles: int,
                      mm: Motion) -> float:
    """getPowerForDash given cos and sin of the body angle: the power that covers the along-body
    distance in ``cycles`` (speed capped)."""
    along = rx * c + ry * s
    if cycles <= 0:
        cycles = 1
    r = mm[MM_DECAY]
    acc = along * (1.0 - r) / (1.0 - math.pow(r, cycles))
    if acc > mm[MM_SPEED]:
        acc = mm[MM_SPEED]
    acc -= vx * c + vy * s
    power = acc / mm[MM_DASH_RATE]
    return min(mm[MM_MAXPOWER], max(MIN_POWER, power))


@_jit
def power_for_dash(rx: float, ry: float, ang: float, vx: float, vy: float, cycles: int,
                   mm: Motion) -> float:
    """getPowerForDash for a body angle ``ang`` (degrees)."""
    return power_for_dash_cs(rx, ry, math.cos(ang * RAD), math.sin(ang * RAD), vx, vy, cycles, mm)


@_njit
def turn_towards_cs(o_x: float, o_y: float, o_vx: float, o_vy: float, o_body: float, tx: float, ty: float,
                    cycles: int, px: float, py: float, vx: float, vy: float, ang: float, c0: float, s0: float,
                    mm: Motion) -> tuple[int, float]:
    """predictCommandTurnTowards (no backward moves, dDistBack 2.5): the first turn towards (tx, ty),
    or illegal when no turn is needed; ``c0``, ``s0`` are cos and sin of ``ang`` (degrees)."""
    kd = mm[MM_KD]
    back = 2.5
    qx, qy, _, _ = drift(px, py, vx, vy, min(cycles, 4), 0.0, 0.0, mm)
    # line_distance(qx, qy, ang, tx, ty) with the cosine and sine given
    d_line = abs((tx - qx) * s0 - (ty - qy) * c0)
    d_pos = dist(px, py, tx, ty)
    ratio = 3.0 if d_pos > 20.0 else (2.0 if d_pos > 10.0 else 0.9)
    d_pred = dist(qx, qy, tx, ty)
    # The loop below starts only if d_line > ratio * kd or (d_pred > back and |ang_to| > 90); without a
    # turn the answer is illegal. So when d_line is small the direction (an atan2) is needed only if
    # d_pred > back, and then not if the target lies clearly ahead: a dot product of at least 1e-6
    # d_pred puts it more than 5e-5 degrees inside 90, far beyond the rounding of ang_to.
    if d_line <= ratio * kd and (d_pred <= back or (tx - qx) * c0 + (ty - qy) * s0 >= 1e-6 * d_pred):
        return K_ILLEGAL, 0.0
    # the direction to the target from q: fixed while the loop below turns
    th = theta_deg(tx - qx, ty - qy)
    ang_to = norm_deg(th - ang)
    ang_tmp = ang_to
    turns = 0
    first_kind = K_ILLEGAL
    first_value = 0.0
    while ((d_line > ratio * kd or (d_pred > back and abs(ang_to) > 90.0))
           and turns < 5 and abs(ang_tmp) > 7.0):
        a = norm_deg(th - ang)
        value = angle_for_turn(a, math.sqrt(vx * vx + vy * vy), mm)
        if turns == 0:
            first_kind = K_TURN
            first_value = value
        px, py, vx, vy, ang = after_turn(value, px, py, vx, vy, ang, mm)
        d_line = line_distance(qx, qy, ang, tx, ty)
        ang_to = norm_deg(th - ang)
        turns += 1
    if turns > 1 and cycles < 4 and d_pred < back:
        a = norm_deg(th + 180.0 - o_body)
        value = angle_for_turn(a, math.sqrt(o_vx * o_vx + o_vy * o_vy), mm)
        _, _, _, _, ang2 = after_turn(value, o_x, o_y, o_vx, o_vy, o_body, mm)
        if line_distance(qx, qy, ang2, tx, ty) < 0.9 * kd:
            return K_TURN, value
    return first_kind, first_value


@_njit
def move_step(o_x: float, o_y: float, o_vx: float, o_vy: float, o_body: float, tx: float, ty: float,
              cycles: int, px: float, py: float, vx: float, vy: float, ang: float, c: float, s: float,
              mm: Motion) -> tuple[float, float, float, float, float, float, float]:
    """after_command(command_to_move(...)): one simulated cycle of a move to (tx, ty). ``c``, ``s`` are
    cos and sin of the body angle ``ang`` (degrees), returned for the new angle: they change only when
    the cycle turns, so a simulated approach computes them once per turn (the same values)."""
    kind, value = turn_towards_cs(o_x, o_y, o_vx, o_vy, o_body, tx, ty, cycles, px, py, vx, vy, ang, c, s,
                                  mm)
    if kind != K_ILLEGAL:
        px, py, vx, vy, ang = after_turn(value, px, py, vx, vy, ang, mm)
        return px, py, vx, vy, ang, math.cos(ang * RAD), math.sin(ang * RAD)
    power = power_for_dash_cs(tx - px, ty - py, c, s, vx, vy, cycles, mm)
    px, py, vx, vy = after_dash_cs(power, px, py, vx, vy, c, s, mm)
    return px, py, vx, vy, ang, c, s


@_njit
def command_to_move(o_x: float, o_y: float, o_vx: float, o_vy: float, o_body: float, tx: float, ty: float,
                    cycles: int, px: float, py: float, vx: float, vy: float, ang: float, c: float, s: float,
                    mm: Motion) -> tuple[int, float]:
    """predictCommandToMoveToPos: turn when needed (predictCommandTurnTowards), else dash; ``c``, ``s``
    are cos and sin of the body angle ``ang`` (degrees)."""
    kind, value = turn_towards_cs(o_x, o_y, o_vx, o_vy, o_body, tx, ty, cycles, px, py, vx, vy, ang, c, s,
                                  mm)
    if kind != K_ILLEGAL:
        return kind, value
    return K_DASH, power_for_dash_cs(tx - px, ty - py, c, s, vx, vy, cycles, mm)


@_jit
def cycles_for_distance(d: float, speed: float, mm: Motion) -> int:
    """predictNrCyclesForDistance: full dashes along a straight line, then the remaining distance at
    the speed reached."""
    prev = -1.0
    cycles = 0
    decay = mm[MM_DECAY]
    kd = mm[MM_KD]
    while d > kd and (abs(speed - prev) > 10e-5 or speed < 0.3) and cycles < 40:
        prev = speed
        speed += mm[MM_MAXPOWER] * mm[MM_DASH_RATE]
        if speed > mm[MM_SPEED]:
            speed = mm[MM_SPEED]
        d = max(0.0, d - speed)
        speed *= decay
        cycles += 1
    speed /= decay
    if d > kd:
        cycles += int(math.ceil((d - kd) / speed))
    return max(0, cycles)


@_njit
def cycles_to_point_of(ox: float, oy: float, ovx: float, ovy: float, obody: float, ocos: float, osin: float,
                       tx: float, ty: float, exact: bool, mm: Motion) -> int:
    """predictNrCyclesToPoint of a player at (ox, oy) with velocity (ovx, ovy) and body ``obody``
    (degrees; ``ocos``, ``osin`` its cosine and sine): exactly (``exact``: as it predicts itself), else
    by cycles_for_distance after the turns (as another player predicts it)."""
    kd = mm[MM_KD]
    if dist(tx, ty, ox, oy) < kd:
        return 0
    ang = obody
    c = ocos
    s = osin
    px, py, vx, vy = ox, oy, ovx, ovy
    cycles = 0
    kind, value = command_to_move(ox, oy, ovx, ovy, obody, tx, ty, 1, px, py, vx, vy, ang, c, s, mm)
    if kind == K_TURN:
        # the desired direction matters only to a turn (an atan2 saved for every dash)
        ang_des = theta_deg(tx - ox, ty - oy)
        while kind == K_TURN and abs(norm_deg(ang - ang_des)) > 20.0:
            cycles += 1
            px, py, vx, vy, ang = after_turn(value, px, py, vx, vy, ang, mm)
            if dist(tx, ty, px, py) < kd:
                return cycles
            c = math.cos(ang * RAD)
            s = math.sin(ang * RAD)
            kind, value = command_to_move(ox, oy, ovx, ovy, obody, tx, ty, 1, px, py, vx, vy, ang, c, s, mm)
    if not exact:
        along = vx * c + vy * s
        return cycles + cycles_for_distance(dist(px, py, tx, ty), along, mm)
    guard = 0
    while dist(px, py, tx, ty) > kd and guard < SELF_PREDICTION_CAP:
        px, py, vx, vy, ang, c, s = move_step(ox, oy, ovx, ovy, obody, tx, ty, 1, px, py, vx, vy, ang, c, s,
                                              mm)
        cycles += 1
        guard += 1
    return cycles


@_jit
def cycles_to_point(world: np.ndarray, mem: np.ndarray, o: int, me: int, tx: float, ty: float,
                    prm: np.ndarray) -> int:
    """predictNrCyclesToPoint of player ``o`` as player ``me`` predicts it (exactly for itself, by
    cycles_for_distance after the turns for others)."""
    return cycles_to_point_of(world[o, X], world[o, Y], world[o, VX], world[o, VY], mem[o, M_BODY],
                              mem[o, M_COS], mem[o, M_SIN], tx, ty, o == me, motion(prm))


@_njit
def fastest_in_set(world: np.ndarray, mem: np.ndarray, me: int, lo: int, hi: int,
                   prm: np.ndarray, cache: np.ndarray) -> tuple[int, int]:
    """getFastestInSetTo(set, ball): (the player of lo..hi-1 first at the ball as ``me`` predicts it,
    or -1; the cycle count reached)."""
    smax = prm[P_PSPEED]
    mode = ball_mode(mem, me, 3)
    need_mode(world, mem, cache, mode)
    mm = motion(prm)
    min_cycles = 100
    fastest = -1
    cycles = -1
    while cycles < min_cycles and cycles <= 30:
        cycles += 1
        min_cycles = 100
        row = ball_row(mode, cycles)
        bx = cache[row, 0]
        by = cache[row, 1]
        for p in range(lo, hi):
            d = dist(world[p, X], world[p, Y], bx, by) / smax
            if d < min_cycles and d < cycles + 1:
                v = cache[row + 1, p] if p == me else cache[row, CACHE_OTHER + p]
                if v < 0.0:
                    v = float(cycles_to_point_of(world[p, X], world[p, Y], world[p, VX], world[p, VY],
                                                 mem[p, M_BODY], mem[p, M_COS], mem[p, M_SIN], bx, by,
                                                 p == me, mm))
                    if p == me:
                        cache[row + 1, p] = v
                    else:
                        cache[row, CACHE_OTHER + p] = v
                c = int(v)
                if c < min_cycles:
                    min_cycles = c
                    fastest = p
    return fastest, cycles


@_njit
def cycles_to_ball(world: np.ndarray, mem: np.ndarray, me: int, o: int, prm: np.ndarray,
                   cache: np.ndarray) -> int:
    """predictNrCyclesToBall(o, ball) as ``me`` predicts it."""
    nb_ = world.shape[0] - 1
    bx0 = world[nb_, X]
    by0 = world[nb_, Y]
    if dist(bx0, by0, world[o, X], world[o, Y]) > 40.0:
        return 101
    bvx = world[nb_, VX]
    bvy = world[nb_, VY]
    if math.sqrt(bvx * bvx + bvy * bvy) < 0.01 or mem[me, M_CHG] > 1:
        return cycles_to_point(world, mem, o, me, bx0, by0, prm)
    mode = ball_mode(mem, me, 3)
    need_mode(world, mem, cache, mode)
    ox = world[o, X]
    oy = world[o, Y]
    ovx = world[o, VX]
    ovy = world[o, VY]
    obody = mem[o, M_BODY]
    ocos = mem[o, M_COS]
    osin = mem[o, M_SIN]
    mm = motion(prm)
    smax = prm[P_PSPEED]
    cycles = 0
    to_obj = 100
    qx, qy = bx0, by0
    prev_x, prev_y = -1000.0, -1000.0
    while cycles <= to_obj and cycles < 30 and dist(qx, qy, prev_x, prev_y) > 10e-3:
        cycles += 1
        prev_x, prev_y = qx, qy
        row = ball_row(mode, cycles)
        qx = cache[row, 0]
        qy = cache[row, 1]
        if dist(qx, qy, ox, oy) / smax < cycles + 1:
            v = cache[row + 1, o] if o == me else cache[row, CACHE_OTHER + o]
            if v < 0.0:
                v = float(cycles_to_point_of(ox, oy, ovx, ovy, obody, ocos, osin, qx, qy, o == me, mm))
                if o == me:
                    cache[row + 1, o] = v
                else:
                    cache[row, CACHE_OTHER + o] = v
            to_obj = int(v)
    return to_obj


# --- commands of the acting player -------------------------------------------------------------------

@_jit
def issue_dash(world: np.ndarray, acc: np.ndarray, mem: np.ndarray, i: int, power: float,
               prm: np.ndarray) -> None:
    """Player.dash: only the first primary command of a cycle runs; power in [-100, 100] along the body."""
    if mem[i, M_DONE] != 0.0:
        return
    mem[i, M_DONE] = 1.0
    power = min(prm[P_MAXPOWER], max(MIN_POWER, power))
    a = power * prm[P_DASH_RATE]
    acc[i, 0] += a * world[i, BX]
    acc[i, 1] += a * world[i, BY]


@_jit
def issue_turn(world: np.ndarray, mem: np.ndarray, i: int, moment: float, prm: np.ndarray) -> None:
    """Player.turn: the body turns by moment / (1 + inertia * speed) when the cycle is committed."""
    if mem[i, M_DONE] != 0.0:
        return
    mem[i, M_DONE] = 1.0
    moment = min(MAX_MOMENT, max(-MAX_MOMENT, moment))
    vx = world[i, VX]
    vy = world[i, VY]
    ang = (mem[i, M_BODY] + moment / (1.0 + prm[P_INERTIA] * math.sqrt(vx * vx + vy * vy))) * RAD
    mem[i, M_TURNED] = 1.0
    mem[i, M_NBX] = math.cos(ang)
    mem[i, M_NBY] = math.sin(ang)


@_jit
def issue_command(world: np.ndarray, acc: np.ndarray, mem: np.ndarray, i: int, kind: int, value: float,
                  prm: np.ndarray) -> None:
    if kind == K_DASH:
        issue_dash(world, acc, mem, i, value, prm)
    elif kind == K_TURN:
        issue_turn(world, mem, i, value, prm)


@_jit
def kick_rate(world: np.ndarray, mem: np.ndarray, i: int, prm: np.ndarray) -> float:
    """getActualKickPowerRate: kick_power_rate reduced by the ball's angle off the body and its gap."""
    nb_ = world.shape[0] - 1
    wx = world[nb_, X] - world[i, X]
    wy = world[nb_, Y] - world[i, Y]
    dir_diff = abs(norm_deg(theta_deg(wx, wy) - mem[i, M_BODY]))
    gap = math.sqrt(wx * wx + wy * wy) - prm[P_PSIZE] - prm[P_BSIZE]
    return prm[P_KICK_RATE] * (1.0 - 0.25 * dir_diff / 180.0 - 0.25 * gap / prm[P_KMARGIN])


@_jit
def issue_kick(world: np.ndarray, acc: np.ndarray, mem: np.ndarray, i: int, power: float, direction: float,
               prm: np.ndarray, rng: np.ndarray) -> None:
    """Player.kick (power, direction relative to the body in degrees): fails beyond the kickable
    distance; the acceleration and its noise go to the ball's row of ``acc``."""
    if mem[i, M_DONE] != 0.0:
        return
    mem[i, M_DONE] = 1.0
    nb_ = world.shape[0] - 1
    wx = world[nb_, X] - world[i, X]
    wy = world[nb_, Y] - world[i, Y]
    d = math.sqrt(wx * wx + wy * wy)
    if d > prm[P_KD]:
        return
    power = min(prm[P_MAXPOWER], max(MIN_POWER, power))
    direction = min(MAX_MOMENT, max(-MAX_MOMENT, direction))
    dir_diff = abs(norm_deg(theta_deg(wx, wy) - mem[i, M_BODY])) * RAD
    gap = d - prm[P_PSIZE] - prm[P_BSIZE]
    margin = prm[P_KMARGIN]
    eff = power * prm[P_KICK_RATE] * (1.0 - 0.25 * dir_diff / math.pi - 0.25 * gap / margin)
    ang = (direction + mem[i, M_BODY]) * RAD
    pos_ratio = 0.5 + 0.25 * (dir_diff / math.pi + gap / margin)
    bvx = world[nb_, VX]
    bvy = world[nb_, VY]
    speed_ratio = 0.5 + 0.5 * math.sqrt(bvx * bvx + bvy * bvy) / (prm[P_BSPEED] * prm[P_BDECAY])
    r = prm[P_KRAND] * (power / prm[P_MAXPOWER]) * (pos_ratio + speed_ratio)
    nx, ny = disc_noise(rng, max(0.0, r))
    acc[nb_, 0] += eff * math.cos(ang) + nx
    acc[nb_, 1] += eff * math.sin(ang) + ny


@_jit
def agent_pos(world: np.ndarray, i: int, cycles: int, prm: np.ndarray) -> tuple[float, float]:
    """predictAgentPos(cycles, 0): where player i drifts to without dashing."""
    px, py, _, _ = drift(world[i, X], world[i, Y], world[i, VX], world[i, VY], cycles, 0.0, 0.0, motion(prm))
    return px, py


@_jit
def turn_body_to_point(world: np.ndarray, mem: np.ndarray, i: int, tx: float, ty: float, cycles: int,
                       prm: np.ndarray) -> float:
    """turnBodyToPoint(pos, cycles): the turn moment that faces (tx, ty) from the drifted position."""
    px, py = agent_pos(world, i, cycles, prm)
    a = norm_deg(theta_deg(tx - px, ty - py) - mem[i, M_BODY])
    vx = world[i, VX]
    vy = world[i, VY]
    return angle_for_turn(a, math.sqrt(vx * vx + vy * vy), motion(prm))


@_jit
def dash_to_point(world: np.ndarray, mem: np.ndarray, i: int, tx: float, ty: float, cycles: int,
                  prm: np.ndarray) -> float:
    """dashToPoint(pos, cycles): the dash power."""
    return power_for_dash(tx - world[i, X], ty - world[i, Y], mem[i, M_BODY], world[i, VX], world[i, VY],
                          cycles, motion(prm))


@_jit
def final_pos(world: np.ndarray, i: int, prm: np.ndarray) -> tuple[float, float]:
    """predictFinalAgentPos: position plus the velocity's infinite geometric roll-out."""
    f = 1.0 / (1.0 - prm[P_PDECAY])
    return world[i, X] + world[i, VX] * f, world[i, Y] + world[i, VY] * f


@_njit
def move_to_pos(world: np.ndarray, mem: np.ndarray, i: int, tx: float, ty: float, ang_when_turn: float,
                dist_back: float, prm: np.ndarray) -> tuple[int, float]:
    """moveToPos(pos, angWhenToTurn, dDistBack, false) with directTowards."""
    qx, qy = final_pos(world, i, prm)
    body = mem[i, M_BODY]
    ang_to_abs = theta_deg(tx - qx, ty - qy)
    ang_to = norm_deg(ang_to_abs - body)
    ang_back = norm_deg(ang_to + 180.0)
    d = dist(world[i, X], world[i, Y], tx, ty)
    if abs(ang_to) < ang_when_turn or (abs(ang_back) < ang_when_turn and d < dist_back):
        return K_DASH, dash_to_point(world, mem, i, tx, ty, 1, prm)
    # directTowards: count the turns needed to face the target
    px, py = world[i, X], world[i, Y]
    vx, vy = world[i, VX], world[i, VY]
    ang = body
    a = norm_deg(ang_to_abs - ang)
    turns = 0
    while abs(a) > ang_when_turn and turns < 5:
        turns += 1
        px, py, vx, vy, ang = after_turn(angle_for_turn(a, math.sqrt(vx * vx + vy * vy), motion(prm)), px, py,
                                         vx, vy, ang, motion(prm))
        a = norm_deg(ang_to_abs - ang)
    if turns == 0:
        return K_ILLEGAL, 0.0
    if turns <= 2:
        return K_TURN, turn_body_to_point(world, mem, i, tx, ty, 2, prm)
    return K_DASH, dash_to_point(world, mem, i, world[i, X], world[i, Y], 1, prm)


# --- interception -------------------------------------------------------------------------------------

@_njit
def collide_with_ball(world: np.ndarray, mem: np.ndarray, i: int, prm: np.ndarray) -> tuple[int, float]:
    """collideWithBall: a turn or dash after which the player touches the ball, else illegal."""
    nb_ = world.shape[0] - 1
    bvx = world[nb_, VX]
    bvy = world[nb_, VY]
    if dist(world[i, X], world[i, Y], world[nb_, X], world[nb_, Y]) > math.sqrt(bvx * bvx + bvy * bvy) + \
            prm[P_PSPEED]:
        return K_ILLEGAL, 0.0
    qx, qy = predict_ball(world, mem, i, 1.0, prm)
    reach = prm[P_BSIZE] + prm[P_PSIZE]
    moment = turn_body_to_point(world, mem, i, world[i, X] + 1.0, world[i, Y], 1, prm)
    px, py, _, _, _ = after_command(K_TURN, moment, world[i, X], world[i, Y], world[i, VX], world[i, VY],
                                    mem[i, M_BODY], motion(prm))
    if dist(px, py, qx, qy) < reach:
        return K_TURN, moment
    power = dash_to_point(world, mem, i, qx, qy, 1, prm)
    px, py, _, _, _ = after_command(K_DASH, power, world[i, X], world[i, Y], world[i, VX], world[i, VY],
                                    mem[i, M_BODY], motion(prm))
    if dist(px, py, qx, qy) < reach:
        return K_DASH, power
    return K_ILLEGAL, 0.0


@_jit
def circle_line(px: float, py: float, ang: float, cx: float, cy: float,
                r: float) -> tuple[int, float, float, float, float]:
    """Line.getCircleIntersectionPoints for the line through p at ``ang`` degrees: (count, s1, s2);
    with one solution s2 is the line's point at x = 0 (or y = 0 when vertical), as in the C#."""
    ux = math.cos(ang * RAD)
    if abs(ux) < 10e-5:
        # vertical line x = px
        a = 1.0
        b = -2.0 * cy
        c = (px - cx) * (px - cx) + cy * cy - r * r
        disc = b * b - 4.0 * a * c
        if abs(disc) < 10e-5:
            return 1, px, -b / 2.0, px, 0.0
        if disc < 0.0:
            return 0, 0.0, 0.0, 0.0, 0.0
        sq = math.sqrt(disc)
        return 2, px, (-b + sq) / 2.0, px, (-b - sq) / 2.0
    slope = math.sin(ang * RAD) / ux
    # y = slope * x + icpt through p (the C# builds the line from p and p + unit direction)
    icpt = py - slope * px
    da = slope
    db = icpt
    a = 1.0 + da * da
    b = 2.0 * (da * db - cx - cy * da)
    c = cx * cx + db * db - 2.0 * cy * db + cy * cy - r * r
    disc = b * b - 4.0 * a * c
    if abs(disc) < 10e-5:
        x1 = -b / (2.0 * a)
        return 1, x1, da * x1 + db, 0.0, db
    if disc < 0.0:
        return 0, 0.0, 0.0, 0.0, 0.0
    sq = math.sqrt(disc)
    x1 = (-b + sq) / (2.0 * a)
    x2 = (-b - sq) / (2.0 * a)
    return 2, x1, da * x1 + db, x2, da * x2 + db


@_jit
def opponents(i: int, n_keepers: int, n: int) -> tuple[int, int]:
    """The players opposing player ``i``: the takers for a keeper, the keepers for a taker. (Computed
    here rather than passed by the callers: a constant 0 passed by the takers' calls would make numba
    compile a second copy of each function for it.)"""
    if i < n_keepers:
        return n_keepers, n
    return 0, n_keepers


@_njit
def intercept_close(world: np.ndarray, mem: np.ndarray, i: int, opp_lo: int, opp_hi: int,
                    prm: np.ndarray) -> tuple[int, float]:
    """interceptClose: the command that gets the ball within reach in one or two cycles (facing
    direction 0), or illegal."""
    nb_ = world.shape[0] - 1
    kd = prm[P_KD]
    mx = world[i, X]
    my = world[i, Y]
    mvx = world[i, VX]
    mvy = world[i, VY]
    body = mem[i, M_BODY]
    far = 3.0 * prm[P_PSPEED] + (1.0 + prm[P_BDECAY]) * prm[P_BSPEED] + kd
    ready = dist(mx, my, world[nb_, X], world[nb_, Y]) > far
    c_kind, c_val = collide_with_ball(world, mem, i, prm)
    d_opp = 10000.0
    for j in range(opp_lo, opp_hi):
        dj = dist(world[j, X], world[j, Y], mx, my)
        if d_opp > dj:
            d_opp = dj
    ang_turn = norm_deg(0.0 - body)
    b1x, b1y = predict_ball(world, mem, i, 1.0, prm)
    p1x, p1y = agent_pos(world, i, 1, prm)
    d1 = dist(p1x, p1y, b1x, b1y)
    b2x, b2y = predict_ball(world, mem, i, 2.0, prm)
    p2x, p2y = agent_pos(world, i, 2, prm)
    d2 = dist(p2x, p2y, b2x, b2y)
    threshold = 25.0
    opp_close = d_opp < 3.0
    # one dash onto the line of the body, kickable_distance / 6 from the ball
    d1_kind = K_ILLEGAL
    d1_val = 0.0
    n_sol, s1x, s1y, s2x, s2y = circle_line(p1x, p1y, body, b1x, b1y, kd / 6.0)
    if n_sol > 0:
        if n_sol == 2 and s2x > s1x:
            s1x, s1y = s2x, s2y
        power = power_for_dash(s1x - mx, s1y - my, body, mvx, mvy, 1, motion(prm))
        qx, qy, _, _ = drift(mx, my, mvx, mvy, 1, float(int(power)), body, motion(prm))
        if dist(qx, qy, b1x, b1y) < 0.95 * kd:
            d1_kind = K_DASH
            d1_val = power
        else:
            power = power_for_dash(s2x - mx, s2y - my, body, mvx, mvy, 1, motion(prm))
            qx, qy, _, _ = drift(mx, my, mvx, mvy, 1, float(int(power)), body, motion(prm))
            if dist(qx, qy, b1x, b1y) < 0.95 * kd:
                d1_kind = K_DASH
                d1_val = power
    if d1_kind == K_ILLEGAL:
        power = dash_to_point(world, mem, i, b1x, b1y, 1, prm)
        qx, qy, _, _, _ = after_command(K_DASH, power, mx, my, mvx, mvy, body, motion(prm))
        if dist(qx, qy, b1x, b1y) < 0.95 * kd:
            d1_kind = K_DASH
            d1_val = power
    f_kind = K_ILLEGAL
    f_val = 0.0
    if not ready:
        if opp_close and d1_kind != K_ILLEGAL:
            return d1_kind, d1_val
        t_kind = K_ILLEGAL
        t_val = 0.0
        moment = turn_body_to_point(world, mem, i, p1x + 1.0, p1y, 1, prm)
        qx, qy, qvx, qvy, qang = after_command(K_TURN, moment, mx, my, mvx, mvy, body, motion(prm))
        if dist(qx, qy, b1x, b1y) < 0.8 * kd:
            t_kind = K_TURN
            t_val = moment
            if abs(norm_deg(0.0 - qang)) < threshold:
                f_kind = K_TURN
                f_val = moment
        if f_kind == K_ILLEGAL:
            a = norm_deg(0.0 - qang)
            mm = motion(prm)
            qx, qy, qvx, qvy, qang = after_turn(angle_for_turn(a, math.sqrt(qvx * qvx + qvy * qvy), mm),
                                                qx, qy, qvx, qvy, qang, mm)
            if dist(qx, qy, b2x, b2y) < 0.8 * kd:
                t_kind = K_TURN
                t_val = moment
                if abs(norm_deg(0.0 - qang)) < threshold:
                    f_kind = K_TURN
                    f_val = moment
        if f_kind == K_ILLEGAL and c_kind != K_ILLEGAL and abs(ang_turn) > threshold:
            f_kind = c_kind
            f_val = c_val
        if f_kind == K_ILLEGAL and abs(ang_turn) > threshold:
            power = dash_to_point(world, mem, i, mx, my, 1, prm)
            qx, qy, _, _, _ = after_command(K_DASH, power, mx, my, mvx, mvy, body, motion(prm))
            if dist(qx, qy, b2x, b2y) < 0.8 * kd:
                f_kind = K_DASH
                f_val = power
        if f_kind == K_ILLEGAL and t_kind != K_ILLEGAL:
            f_kind = t_kind
            f_val = t_val
        if f_kind == K_ILLEGAL and d1_kind != K_ILLEGAL:
            f_kind = d1_kind
            f_val = d1_val
        return f_kind, f_val
    if abs(ang_turn) > threshold and not opp_close and d1 < 0.7 * kd:
        return K_TURN, turn_body_to_point(world, mem, i, p1x + 1.0, p1y, 1, prm)
    if not opp_close and d2 < 0.7 * kd:
        return K_TURN, turn_body_to_point(world, mem, i, p2x + 1.0, p2y, 2, prm)
    if c_kind != K_ILLEGAL and abs(ang_turn) > threshold:
        return c_kind, c_val
    return d1_kind, d1_val


@_jit
def reach_bounds(u: float, mm: Motion, cache: np.ndarray) -> None:
    """``r[k]`` = cache[2 k + 1, -1] (the spare last column of the mode-0 self rows, k = 0..31): a bound
    on the distance k simulated cycles can move a player whose velocity now has length ``u``; r[c] - r[k]
    bounds cycles k+1..c of the same approach. (In the cache rather than a new array: an allocation per
    intercept cost more than the bound saved in short approaches.)

    Why: a simulated cycle (move_step) either turns, moving the player by its velocity, or dashes with
    |power| <= max(max_power, 100), adding at most a = that * dash_power_rate to the velocity, whose length
    is then capped at player_speed_max; either way the velocity is then decayed. So if its length before
    the cycle is at most u, the cycle moves the player by at most m(u) = max(u, min(speed_max, u + a)) and
    leaves at most decay * m(u). m is non-decreasing, so the lengths u_k of the sequence started here
    bound the player's velocity before cycle k + 1 and m(u_k) its move in that cycle, whatever the
    commands. Rounding makes the true moves exceed these by relative errors of order 1e-15; the caller's
    margins (relative and absolute 1e-9) cover them."""
    a = max(mm[MM_MAXPOWER], -MIN_POWER) * mm[MM_DASH_RATE]
    smax = mm[MM_SPEED]
    decay = mm[MM_DECAY]
    col = cache.shape[1] - 1
    total = 0.0
    cache[1, col] = 0.0
    for k in range(1, N_PRED):
        m = max(u, min(smax, u + a))
        total += m
        cache[2 * k + 1, col] = total
        u = decay * m


@_jit
def in_field(x: float, y: float, half: float) -> bool:
    return -half <= x <= half and -half <= y <= half


@_njit
def command_to_intercept(world: np.ndarray, mem: np.ndarray, i: int, close_kind: int, close_val: float,
                         t: int, half: float, prm: np.ndarray, cache: np.ndarray) -> tuple[int, float]:
    """predictCommandToInterceptBall: simulate the approach to each predicted ball position, keep the
    first reachable one (or one near the previous intercept point), and move there (the predicted
    ball positions come from the cycle's cache: the same values as predict_ball)."""
    kd = prm[P_KD]
    smax = prm[P_PSPEED]
    if t - mem[i, M_TLI] > 2:
        mem[i, M_OIX] = -1000.0
        mem[i, M_OIY] = -1000.0
    mem[i, M_TLI] = t
    oix = mem[i, M_OIX]
    oiy = mem[i, M_OIY]
    ox = world[i, X]
    oy = world[i, Y]
    ovx = world[i, VX]
    ovy = world[i, VY]
    obody = mem[i, M_BODY]
    nb_ = world.shape[0] - 1
    mm = motion(prm)
    reach_bounds(math.sqrt(ovx * ovx + ovy * ovy), mm, cache)
    r_col = cache.shape[1] - 1
    mode = ball_mode(mem, i, 3)
    need_mode(world, mem, cache, mode)
    cos_body = mem[i, M_COS]
    sin_body = mem[i, M_SIN]
    # agent_pos after 0..4 cycles (drift one cycle at a time is the same sequence of operations)
    x1, y1, vx1, vy1 = drift(ox, oy, ovx, ovy, 1, 0.0, 0.0, mm)
    x2, y2, vx2, vy2 = drift(x1, y1, vx1, vy1, 1, 0.0, 0.0, mm)
    x3, y3, vx3, vy3 = drift(x2, y2, vx2, vy2, 1, 0.0, 0.0, mm)
    x4, y4, _, _ = drift(x3, y3, vx3, vy3, 1, 0.0, 0.0, mm)
    drifted = ((ox, oy), (x1, y1), (x2, y2), (x3, y3), (x4, y4))
    min_cycles = 100
    first = 100
    min_old = 100.0
    d_intercept = 10.0
    old = -1000
    c = 0
    bx = 0.0
    by = 0.0
    while c <= 30 and c <= first + 20 and in_field(bx, by, half):
        row = ball_row(mode, c)
        tx = cache[row, 0]
        ty = cache[row, 1]
        if c == 0:
            vbx = world[nb_, VX]
            vby = world[nb_, VY]
        else:
            vbx = tx - bx
            vby = ty - by
        bx, by = tx, ty
        qx, qy = drifted[min(c, 4)]
        if dist(qx, qy, bx, by) / smax > c + kd or not in_field(bx, by, half):
            c += 1
            continue
        if first != 100 and (c > max(min_cycles, old) + 3 or d_intercept <= 0.5 * kd) and not (
                dist(bx, by, oix, oiy) < min(1.0, min_old) and math.sqrt(vbx * vbx + vby * vby) > 0.6):
            # neither test below can pass at this c whatever the approach gives: skip simulating it.
            # Once the first reachable count is known (min_cycles != 100), the approach's distance d
            # matters only through them: the first needs the ball near the old intercept point and fast
            # (excluded here), the second needs d_intercept > 0.5 kd and c within 3 of min_cycles or
            # old. Nothing else reads d, and skipping leaves every variable as a failed test would.
            c += 1
            continue
        px, py, vx, vy, ang, cb, sb = ox, oy, ovx, ovy, obody, cos_body, sin_body
        far = False
        reach_c = cache[2 * c + 1, r_col]
        for k in range(c):
            if dist(px, py, bx, by) > (reach_c - cache[2 * k + 1, r_col]) * (1.0 + 1e-9) + kd + 1e-9:
                # out of reach in the cycles left (see reach_bounds): the approach ends beyond kd,
                # which changes nothing
                far = True
                break
            px, py, vx, vy, ang, cb, sb = move_step(ox, oy, ovx, ovy, obody, bx, by, c - k, px, py, vx, vy,
                                                    ang, cb, sb, mm)
        if far:
            c += 1
            continue
        d = dist(px, py, bx, by)
        if d < kd:
            if min_cycles == 100:
                first = c
                min_cycles = c
            d_old = dist(bx, by, oix, oiy)
            if d_old < min(1.0, min_old) and d < 0.7 * kd and math.sqrt(vbx * vbx + vby * vby) > 0.6:
                old = c
                d_intercept = d
                min_old = d_old
            elif (d < d_intercept and d_intercept > 0.5 * kd and (c <= min_cycles + 3 or c <= old + 3)
                  and abs(by) < 32.0 and abs(bx) < 50.0):
                min_cycles = c
                d_intercept = d
                if old == min_cycles - 1:
                    old = min_cycles
        c += 1
    # keep the point near the previous intercept unless the first reachable one is much earlier
    min_cycles = old if not min_cycles > old + 2 and old != -1000 else first
    if min_cycles < N_PRED:
        row = ball_row(mode, min_cycles)
        bx = cache[row, 0]
        by = cache[row, 1]
    else:
        bx, by = predict_ball(world, mem, i, float(min_cycles), prm)
    mem[i, M_OIX] = bx
    mem[i, M_OIY] = by
    qx, qy = drifted[min(min_cycles, 4)]
    if min_cycles < 3 and close_kind != K_ILLEGAL:
        return close_kind, close_val
    if dist(qx, qy, bx, by) < 0.5:
        return K_ILLEGAL, 0.0
    return command_to_move(ox, oy, ovx, ovy, obody, bx, by, min_cycles, ox, oy, ovx, ovy, obody, cos_body,
                           sin_body, mm)


@_njit
def intercept(world: np.ndarray, acc: np.ndarray, mem: np.ndarray, i: int, n_keepers: int,
              t: int, half: float, prm: np.ndarray, cache: np.ndarray) -> None:
    """intercept(): interceptClose, else the simulated interception; after two turns in a row, go to
    the ball's previous position instead."""
    nb_ = world.shape[0] - 1
    opp_lo, opp_hi = opponents(i, n_keepers, nb_)
    c_kind, c_val = intercept_close(world, mem, i, opp_lo, opp_hi, prm)
    kind, value = command_to_intercept(world, mem, i, c_kind, c_val, t, half, prm, cache)
    if kind == K_ILLEGAL:
        kind = K_TURN
        value = turn_body_to_point(world, mem, i, world[i, X] + 1.0, world[i, Y], 1, prm)
    if mem[i, M_TURNS] > 1:
        if c_kind == K_ILLEGAL or mem[i, M_TURNS] > 2:
            kind, value = move_to_pos(world, mem, i, mem[i, M_PBX], mem[i, M_PBY], 7.0, 0.0, prm)
        else:
            kind, value = c_kind, c_val
    if kind == K_DASH:
        issue_dash(world, acc, mem, i, value, prm)
        mem[i, M_TURNS] = 0.0
    elif kind == K_TURN:
        issue_turn(world, mem, i, value, prm)
        mem[i, M_TURNS] += 1.0
    if mem[i, M_TURNS] < 2:
        mem[i, M_PBX] = world[nb_, X]
        mem[i, M_PBY] = world[nb_, Y]


# --- GetOpen -----------------------------------------------------------------------------------------

@_jit
def in_cone_released(sx: float, sy: float, ex: float, ey: float, ox: float, oy: float,
                     ratio: float) -> bool:
    """getNrInSetInCone's test: off the line by less than ``ratio`` times the distance along it, the
    projection between start and end, and closer to the start than the end is."""
    ux = ex - sx
    uy = ey - sy
    uu = ux * ux + uy * uy
    wx = ox - sx
    wy = oy - sy
    if not wx * wx + wy * wy < uu:
        return False
    dot = wx * ux + wy * uy
    return 0.0 <= dot <= uu and abs(wx * uy - wy * ux) < ratio * abs(dot)


@nb.njit(cache=True, nogil=True, error_model="numpy")
def inverse_distances(world: np.ndarray, grid_x: np.ndarray, grid_y: np.ndarray, out: np.ndarray) -> None:
    """out[j, g] = 1 / dist(player j, grid point g), 0 where they coincide: the congestion terms of
    GetOpen. One branch-free pass over all pairs (the numpy error model drops the division's zero test,
    the coincident case is a select), so the compiler can vectorise it; sqrt and division are correctly
    rounded in every lane, the same values as one pair at a time. Row ``n`` (the last) gets each grid
    point's sum over all n players, in player order."""
    n = out.shape[0] - 1
    for g in range(grid_x.shape[0]):
        out[n, g] = 0.0
    for j in range(n):
        wx = world[j, X]
        wy = world[j, Y]
        for g in range(grid_x.shape[0]):
            dx = wx - grid_x[g]
            dy = wy - grid_y[g]
            # a coincident player adds 0.0, which leaves the (non-negative) sum as it is
            v = 0.0 if dx == 0.0 and dy == 0.0 else 1.0 / math.sqrt(dx * dx + dy * dy)
            out[j, g] = v
            out[n, g] += v


@_njit
def get_open(world: np.ndarray, acc: np.ndarray, mem: np.ndarray, i: int, n_keepers: int, fx: float,
             fy: float, prm: np.ndarray, grid_x: np.ndarray, grid_y: np.ndarray, cache: np.ndarray) -> None:
    """getOpenForPassFromInRectangle: the least congested grid point with no taker in the pass cone
    from (fx, fy), ((0, 0) if none); within 1.5 m of it face the ball, else moveToPos(point, 15)."""
    n = world.shape[0] - 1
    ratio = prm[P_CONE]
    if cache[CACHE_ROWS, 0] < 0.0:
        inverse_distances(world, grid_x, grid_y, cache[CACHE_ROWS:CACHE_ROWS + n + 1])
    best = 1000.0
    tx = 0.0
    ty = 0.0
    for g in range(grid_x.shape[0]):
        gx = grid_x[g]
        gy = grid_y[g]
        total = cache[CACHE_ROWS + n, g]
        if total - cache[CACHE_ROWS + i, g] - 1e-12 * total >= best:
            # A lower bound of the sum below, which then cannot be < best. The terms v_j are >= 0; the
            # sum over m <= n terms rounded one addition at a time lies within a factor (1 +- u)^(m-1)
            # (u = 2^-53) of the exact one, so cong >= (total / (1 + u)^(n-1) - v_i)(1 - u)^(n-2)
            # >= total - v_i - 2 n u total; the margin 1e-12 total (n < 1000) also covers the three
            # roundings of this test.
            continue
        cong = 0.0
        for j in range(n):
            if j != i:
                cong += cache[CACHE_ROWS + j, g]
                if cong >= best:
                    # the terms are positive and a rounded sum never falls when a term >= 0 is added:
                    # the full sum cannot get below best either
                    break
        if cong < best:
            blocked = False
            for t in range(n_keepers, n):
                if in_cone_released(fx, fy, gx, gy, world[t, X], world[t, Y], ratio):
                    blocked = True
                    break
            if not blocked:
                best = cong
                tx = gx
                ty = gy
    if best == 1000.0:
        tx = 0.0
        ty = 0.0
    if dist(world[i, X], world[i, Y], tx, ty) < prm[P_GETOPEN_R]:
        issue_turn(world, mem, i, turn_body_to_point(world, mem, i, world[n, X], world[n, Y], 1, prm), prm)
    else:
        kind, value = move_to_pos(world, mem, i, tx, ty, 15.0, 0.0, prm)
        issue_command(world, acc, mem, i, kind, value, prm)


# --- ball handling -----------------------------------------------------------------------------------

@_njit
def accelerate_ball_to(world: np.ndarray, acc: np.ndarray, mem: np.ndarray, i: int, vx: float, vy: float,
                       prm: np.ndarray, rng: np.ndarray) -> None:
    """accelerateBallToVelocity: one kick towards velocity (vx, vy); at full power along its direction
    when it cannot be reached."""
    nb_ = world.shape[0] - 1
    body = mem[i, M_BODY]
    ax = vx - world[nb_, VX]
    ay = vy - world[nb_, VY]
    a = math.sqrt(ax * ax + ay * ay)
    rate = kick_rate(world, mem, i, prm)
    if a <= prm[P_BACCEL]:
        power = a / rate
        if power <= prm[P_MAXPOWER]:
            issue_kick(world, acc, mem, i, power, norm_deg(theta_deg(ax, ay) - body), prm, rng)
            return
    power = prm[P_MAXPOWER]
    speed = rate * power
    th = theta_deg(vx, vy)
    # the ball velocity's component across the desired direction
    cross = -world[nb_, VX] * math.sin(th * RAD) + world[nb_, VY] * math.cos(th * RAD)
    x = cross / speed
    asin_deg = 90.0 if x >= 1.0 else (-90.0 if x <= -1.0 else math.asin(x) * DEG)
    issue_kick(world, acc, mem, i, power, norm_deg(th - asin_deg - body), prm, rng)


@_njit
def freeze_ball(world: np.ndarray, acc: np.ndarray, mem: np.ndarray, i: int, prm: np.ndarray,
                rng: np.ndarray) -> None:
    """freezeBall: kick against the ball's motion, or towards a point beside the body."""
    nb_ = world.shape[0] - 1
    kd = prm[P_KD]
    px, py = agent_pos(world, i, 1, prm)
    bvx = world[nb_, VX]
    bvy = world[nb_, VY]
    rate = kick_rate(world, mem, i, prm)
    power = min(prm[P_MAXPOWER], math.sqrt(bvx * bvx + bvy * bvy) / rate)
    body = mem[i, M_BODY]
    direction = norm_deg(theta_deg(bvx, bvy) + 180.0 - body)
    # predictBallInfoAfterCommand truncates power and direction to integers
    ang = (float(int(direction)) + body) * RAD
    nvx = bvx + rate * float(int(power)) * math.cos(ang)
    nvy = bvy + rate * float(int(power)) * math.sin(ang)
    s = math.sqrt(nvx * nvx + nvy * nvy)
    if s > prm[P_BSPEED]:
        nvx *= prm[P_BSPEED] / s
        nvy *= prm[P_BSPEED] / s
    if dist(world[nb_, X] + nvx, world[nb_, Y] + nvy, px, py) < 0.8 * kd:
        issue_kick(world, acc, mem, i, power, direction, prm, rng)
        return
    r = min(0.7 * kd, dist(world[nb_, X], world[nb_, Y], px, py) - 0.1)
    # the C# converts the (radian) direction to radians a second time: the angle is nearly 0
    th = theta_deg(world[nb_, X] - px, world[nb_, Y] - py) * RAD * RAD
    tx = px + r * math.cos(th)
    ty = py + r * math.sin(th)
    accelerate_ball_to(world, acc, mem, i, tx - world[nb_, X], ty - world[nb_, Y], prm, rng)


@_njit
def kick_close_to_body(world: np.ndarray, acc: np.ndarray, mem: np.ndarray, i: int, ang: float,
                       ratio: float, prm: np.ndarray, rng: np.ndarray) -> None:
    """kickBallCloseToBody(ang, ratio): put the ball at player_size + ball_size + ratio * margin from
    next cycle's position, ``ang`` off the body (the pitch-edge clipping never applies on 20 m)."""
    nb_ = world.shape[0] - 1
    body = mem[i, M_BODY]
    px, py = agent_pos(world, i, 1, prm)
    d = prm[P_PSIZE] + prm[P_BSIZE] + prm[P_KMARGIN] * ratio
    g = norm_deg(body + ang) * RAD
    sx = px + d * math.cos(g) - world[nb_, X] - world[nb_, VX]
    sy = py + d * math.sin(g) - world[nb_, Y] - world[nb_, VY]
    power = math.sqrt(sx * sx + sy * sy) / kick_rate(world, mem, i, prm)
    direction = norm_deg(theta_deg(sx, sy) - body)
    bvx = world[nb_, VX]
    bvy = world[nb_, VY]
    if power > prm[P_MAXPOWER] and math.sqrt(bvx * bvx + bvy * bvy) > 0.1:
        freeze_ball(world, acc, mem, i, prm, rng)
        return
    if power > prm[P_MAXPOWER]:
        power = prm[P_MAXPOWER]
    issue_kick(world, acc, mem, i, power, direction, prm, rng)


@_njit
def hold_ball(world: np.ndarray, acc: np.ndarray, mem: np.ndarray, i: int, n_keepers: int,
              ratio: float, toward_x: float, prm: np.ndarray, rng: np.ndarray) -> None:
    """holdBall(ratio): with an opponent within 5 m of the ball, keep the ball 45 degrees off the line
    from it (to the side its body turns away from); when the ball already lies at the hold spot, turn
    towards the far goal if the ball stays kickable; else kickBallCloseToBody."""
    nb_ = world.shape[0] - 1
    opp_lo, opp_hi = opponents(i, n_keepers, nb_)
    kd = prm[P_KD]
    bx = world[nb_, X]
    by = world[nb_, Y]
    o = 0
    d_opp = 10000.0
    for j in range(opp_lo, opp_hi):
        dj = dist(world[j, X], world[j, Y], bx, by)
        if d_opp > dj:
            d_opp = dj
            o = j
    mx = world[i, X]
    my = world[i, Y]
    ang = 0.0
    if d_opp < prm[P_HOLD_DANGER]:
        ang = theta_deg(mx - world[o, X], my - world[o, Y])
        sign = -1.0 if norm_deg(mem[o, M_BODY] - ang) >= 0.0 else 1.0
        ang = norm_deg(ang + sign * 45.0 - mem[i, M_BODY])
    # the C# tests the spot at ``ratio`` metres in the (body-relative) direction taken as global
    if dist(bx, by, mx + ratio * math.cos(ang * RAD), my + ratio * math.sin(ang * RAD)) < 0.3:
        moment = turn_body_to_point(world, mem, i, toward_x, 0.0, 1, prm)
        qx, qy = predict_ball(world, mem, i, 1.0, prm)
        px, py, _, _, _ = after_command(K_TURN, moment, mx, my, world[i, VX], world[i, VY], mem[i, M_BODY],
                                        motion(prm))
        if dist(px, py, qx, qy) < 0.85 * kd:
            issue_turn(world, mem, i, moment, prm)
            return
    kick_close_to_body(world, acc, mem, i, ang, ratio, prm, rng)


@_jit
def kick_speed_to_travel(d: float, end_speed: float, prm: np.ndarray) -> float:
    """getKickSpeedToTravel: end_speed / decay^n with n the rounded length of the geometric series."""
    decay = prm[P_BDECAY]
    if end_speed < 0.0001:
        return d * (1.0 - decay)
    ratio = 1.0 / decay
    temp = d * (ratio - 1.0) / end_speed + 1.0
    n = -1.0 if temp <= 0.0 else math.log(temp) / math.log(ratio)
    rounded = math.floor(abs(n) + 0.5) * (1.0 if n >= 0.0 else -1.0)
    return end_speed * math.pow(ratio, rounded)


@_njit
def kick_to(world: np.ndarray, acc: np.ndarray, mem: np.ndarray, i: int, tx: float, ty: float,
            end_speed: float, opp_lo: int, opp_hi: int, prm: np.ndarray, rng: np.ndarray) -> None:
    """kickTo(pos, endSpeed): one kick if the wanted velocity can be given, else freeze the ball or
    bring it close to the body first."""
    nb_ = world.shape[0] - 1
    bx = world[nb_, X]
    by = world[nb_, Y]
    bvx = world[nb_, VX]
    bvy = world[nb_, VY]
    wx = tx - bx
    wy = ty - by
    th = theta_deg(wx, wy) * RAD
    speed = kick_speed_to_travel(math.sqrt(wx * wx + wy * wy), end_speed, prm)
    vx = speed * math.cos(th)
    vy = speed * math.sin(th)
    reach = prm[P_BSIZE] + prm[P_PSIZE]
    px, py = agent_pos(world, i, 1, prm)
    if dist(px, py, bx + vx, by + vy) < reach:
        # go round the player's body: the projection of its position on the ball's line
        ux = math.cos(th)
        uy = math.sin(th)
        along = (world[i, X] - bx) * ux + (world[i, Y] - by) * uy
        d = abs(along)
        d = d - reach if speed < d else d + reach
        vx = d * ux
        vy = d * uy
        speed = abs(d)
    d_opp = 10000.0
    for j in range(opp_lo, opp_hi):
        dj = dist(world[j, X], world[j, Y], bx, by)
        if d_opp > dj:
            d_opp = dj
    rate = kick_rate(world, mem, i, prm)
    if speed > prm[P_BSPEED]:
        k_speed = rate * prm[P_MAXPOWER]
        th_d = theta_deg(vx, vy)
        cross = -bvx * math.sin(th_d * RAD) + bvy * math.cos(th_d * RAD)
        x = cross / k_speed
        asin_deg = 90.0 if x >= 1.0 else (-90.0 if x <= -1.0 else math.asin(x) * DEG)
        a = norm_deg(th_d - asin_deg) * RAD
        sx = bvx + k_speed * math.cos(a)
        sy = bvy + k_speed * math.sin(a)
        if math.sqrt(sx * sx + sy * sy) > 0.85 * prm[P_BACCEL]:
            accelerate_ball_to(world, acc, mem, i, vx, vy, prm, rng)
        elif rate > 0.85 * prm[P_KICK_RATE]:
            freeze_ball(world, acc, mem, i, prm, rng)
        else:
            kick_close_to_body(world, acc, mem, i, 0.0, CLOSE_KICK_RATIO, prm, rng)
        return
    ax = vx - bvx
    ay = vy - bvy
    power = math.sqrt(ax * ax + ay * ay) / rate
    max_power = prm[P_MAXPOWER]
    if power <= 1.05 * max_power or (d_opp < 2.0 and power <= 1.30 * max_power):
        accelerate_ball_to(world, acc, mem, i, vx, vy, prm, rng)
    else:
        kick_close_to_body(world, acc, mem, i, 0.0, CLOSE_KICK_RATIO, prm, rng)


@_njit
def pass_to(world: np.ndarray, acc: np.ndarray, mem: np.ndarray, i: int, k: int, n_keepers: int, n: int,
            prm: np.ndarray, rng: np.ndarray) -> None:
    """directPass(predictPlayerPosAfterNrCycles(k, lead, 100), "normal"): kick to where keeper k would
    be after ``lead`` full dashes along its body, arriving at the pass end speed."""
    lead = int(prm[P_PASS_LEAD])
    tx, ty, _, _ = drift(world[k, X], world[k, Y], world[k, VX], world[k, VY], lead, PASS_DASH_POWER,
                         mem[k, M_BODY], motion(prm))
    kick_to(world, acc, mem, i, tx, ty, prm[P_PASS_END], n_keepers, n, prm, rng)


# --- takers ------------------------------------------------------------------------------------------

@_jit
def ang_in_interval(ang: float, lo: float, hi: float) -> bool:
    """isAngInInterval on 0..360."""
    if ang + 360.0 < 360.0:
        ang += 360.0
    if lo + 360.0 < 360.0:
        lo += 360.0
    if hi + 360.0 < 360.0:
        hi += 360.0
    if lo < hi:
        return lo < ang < hi
    return not (hi < ang < lo)


@_njit
def mark_most_open(world: np.ndarray, acc: np.ndarray, mem: np.ndarray, j: int, n_keepers: int,
                   with_ball: int, prm: np.ndarray) -> bool:
    """markMostOpenOpponent + mark(o, 4): mark the keeper with the fewest takers in the cone from the
    keeper fastest to the ball (keepers within 3 m of the ball skipped), from a point 1 m towards -x."""
    n = world.shape[0] - 1
    bx = world[n, X]
    by = world[n, Y]
    if with_ball >= 0:
        fx = world[with_ball, X]
        fy = world[with_ball, Y]
    else:
        fx = bx
        fy = by
    target = with_ball
    fewest = n - n_keepers
    skip = prm[P_MARK_SKIP]
    ratio = prm[P_CONE]
    for k in range(n_keepers):
        kx = world[k, X]
        ky = world[k, Y]
        if abs(ky) == 37.0 or dist(bx, by, kx, ky) < skip:
            continue
        count = 0
        for t in range(n_keepers, n):
            if in_cone_released(fx, fy, kx, ky, world[t, X], world[t, Y], ratio):
                count += 1
        if count < fewest:
            fewest = count
            target = k
    if target < 0:
        # the C# looks up keeper -1 and fails; kat intercepts instead (see docs/fidelity.md)
        return False
    ox = world[target, X]
    oy = world[target, Y]
    # getMarkingPosition: the keeper is assumed to move 1 m towards -x
    if ox > -52.5 + 4.0:
        ox -= 1.0
    a = theta_deg(bx - ox, by - oy) * RAD
    d_mark = prm[P_MARK_DIST]
    mx = ox + d_mark * math.cos(a)
    my = oy + d_mark * math.sin(a)
    px = world[j, X]
    py = world[j, Y]
    if dist(px, py, mx, my) < 2.0:
        ang_opp = theta_deg(world[target, X] - px, world[target, Y] - py)
        ang_ball = theta_deg(bx - px, by - py)
        if ang_in_interval(ang_ball, ang_opp, norm_deg(ang_opp + 180.0)):
            ang_opp += 80.0
        else:
            ang_opp -= 80.0
        ang_opp = norm_deg(ang_opp) * RAD
        moment = turn_body_to_point(world, mem, j, px + math.cos(ang_opp), py + math.sin(ang_opp), 1, prm)
        issue_turn(world, mem, j, moment, prm)
        return True
    kind, value = move_to_pos(world, mem, j, mx, my, 25.0, 3.0, prm)
    issue_command(world, acc, mem, j, kind, value, prm)
    return True


# --- one cycle ----------------------------------------------------------------------------------------

@_njit
def start_memory(world: np.ndarray, mem: np.ndarray) -> None:
    """Fresh per-player memory at an episode's start (the C# players carry theirs over; see
    docs/fidelity.md)."""
    n = world.shape[0] - 1
    for i in range(n):
        for c in range(N_MEM):
            mem[i, c] = 0.0
        mem[i, M_SAME] = 4.0
        mem[i, M_TLI] = -1000.0
        mem[i, M_OIX] = -1000.0
        mem[i, M_OIY] = -1000.0
        mem[i, M_PBX] = world[n, X]
        mem[i, M_PBY] = world[n, Y]
    for c in range(mem.shape[1]):
        mem[n, c] = 0.0


@_njit
def observe(world: np.ndarray, mem: np.ndarray) -> None:
    """The start of every player's PlayerCommand: body directions, the ball trajectory counters (a
    change of direction over 7 degrees between cycles) and the ring of ball positions."""
    n = world.shape[0] - 1
    for i in range(n):
        body = math.atan2(world[i, BY], world[i, BX]) * DEG
        mem[i, M_BODY] = body
        mem[i, M_COS] = math.cos(body * RAD)
        mem[i, M_SIN] = math.sin(body * RAD)
        mem[i, M_DONE] = 0.0
        mem[i, M_TURNED] = 0.0
    bvx = world[n, VX]
    bvy = world[n, VY]
    change = abs(norm_deg(theta_deg(bvx, bvy) - theta_deg(mem[n, R_PVX], mem[n, R_PVY]))) > 7.0
    for i in range(n):
        if change:
            mem[i, M_CHG] += 1.0
            mem[i, M_SAME] = 0.0
        else:
            mem[i, M_CHG] = 0.0
            mem[i, M_SAME] += 1.0
    mem[n, R_PVX] = bvx
    mem[n, R_PVY] = bvy
    count = int(mem[n, R_COUNT])
    if count == RING:
        for k in range(RING - 1):
            mem[n, R_X + k] = mem[n, R_X + k + 1]
            mem[n, R_Y + k] = mem[n, R_Y + k + 1]
        count -= 1
    mem[n, R_X + count] = world[n, X]
    mem[n, R_Y + count] = world[n, Y]
    mem[n, R_COUNT] = count + 1


@_njit
def keepers_act(world: np.ndarray, acc: np.ndarray, mem: np.ndarray, n_keepers: int, holder: int,
                action_target: int, prm: np.ndarray, rng: np.ndarray, half: float, t: int,
                grid_x: np.ndarray, grid_y: np.ndarray, cache: np.ndarray) -> None:
    """keeper() for every keeper. The holder plays ``action_target`` (-1 hold, else the keeper to pass
    to); another keeper with the ball kickable holds it. Then, as in the C#, every keeper works out the
    fastest keeper and intercepts or gets open; a keeper that already kicked or turned keeps only the
    side effects (its first command is the one that runs)."""
    n = world.shape[0] - 1
    kd = prm[P_KD]
    bx = world[n, X]
    by = world[n, Y]
    for i in range(n_keepers):
        if dist(world[i, X], world[i, Y], bx, by) < kd:
            mem[i, M_TURNS] = 0.0
            mem[i, M_CHG] = 0.0
            mem[i, M_SAME] = 2.0
            if i == holder and action_target >= 0:
                pass_to(world, acc, mem, i, action_target, n_keepers, n, prm, rng)
            else:
                hold_ball(world, acc, mem, i, n_keepers, KEEPER_HOLD_RATIO, 52.5, prm, rng)
        fastest, _ = fastest_in_set(world, mem, i, 0, n_keepers, prm, cache)
        if fastest == i:
            intercept(world, acc, mem, i, n_keepers, t, half, prm, cache)
            continue
        mem[i, M_TURNS] = 0.0
        cycles = cycles_to_ball(world, mem, i, fastest, prm, cache) if fastest >= 0 else 31
        if cycles < N_PRED:
            # the cache row holds predict_ball(i, cycles) (i's mode now: the same velocity)
            mode = ball_mode(mem, i, 3)
            need_mode(world, mem, cache, mode)
            row = ball_row(mode, cycles)
            fx = cache[row, 0]
            fy = cache[row, 1]
        else:
            fx, fy = predict_ball(world, mem, i, float(cycles), prm)
        if mem[i, M_DONE] == 0.0:
            get_open(world, acc, mem, i, n_keepers, fx, fy, prm, grid_x, grid_y, cache)


@_njit
def takers_act(world: np.ndarray, acc: np.ndarray, mem: np.ndarray, n_keepers: int, prm: np.ndarray,
               rng: np.ndarray, half: float, t: int, cache: np.ndarray) -> None:
    """taker() for every taker: the closest taker with the ball holds it; with more than two takers,
    all but the two closest to the ball mark; a taker turns to the ball when a keeper is closer to it
    than the closest taker and that taker (not itself) has it within reach; else it intercepts."""
    n = world.shape[0] - 1
    kd = prm[P_KD]
    bx = world[n, X]
    by = world[n, Y]
    n_takers = n - n_keepers
    closest = n_keepers
    d_team = 10000.0
    for j in range(n_keepers, n):
        dj = dist(world[j, X], world[j, Y], bx, by)
        if d_team > dj:
            d_team = dj
            closest = j
    d_opp = 10000.0
    for k in range(n_keepers):
        dk = dist(world[k, X], world[k, Y], bx, by)
        if d_opp > dk:
            d_opp = dk
    for j in range(n_keepers, n):
        dj = dist(world[j, X], world[j, Y], bx, by)
        if dj < kd and closest == j:
            mem[j, M_CHG] = 0.0
            mem[j, M_SAME] = 2.0
            mem[j, M_TURNS] = 0.0
            hold_ball(world, acc, mem, j, n_keepers, TAKER_HOLD_RATIO, -52.5, prm, rng)
            continue
        if n_takers > 2:
            rank = 0
            for k in range(n_keepers, n):
                if k != j:
                    dk = dist(world[k, X], world[k, Y], bx, by)
                    if dk < dj or (dk == dj and k < j):
                        rank += 1
            if rank >= 2:
                with_ball, _ = fastest_in_set(world, mem, j, 0, n_keepers, prm, cache)
                if not mark_most_open(world, acc, mem, j, n_keepers, with_ball, prm):
                    intercept(world, acc, mem, j, n_keepers, t, half, prm, cache)
                continue
        if d_opp < d_team and closest != j and d_team < kd:
            qx, qy = predict_ball(world, mem, j, 1.0, prm)
            issue_turn(world, mem, j, turn_body_to_point(world, mem, j, qx, qy, 1, prm), prm)
            continue
        intercept(world, acc, mem, j, n_keepers, t, half, prm, cache)


@_njit
def move_released(world: np.ndarray, acc: np.ndarray, mem: np.ndarray, prm: np.ndarray,
                  rng: np.ndarray) -> None:
    """MovingObject.incrementObjectState for the ball and every player: acceleration capped, speed
    capped, pending turns committed, noise (ball; players only with player_noise), move, decay."""
    n = world.shape[0] - 1
    for k in range(n + 1):
        ax = acc[k, 0]
        ay = acc[k, 1]
        ball = k == n
        amax = prm[P_BACCEL] if ball else prm[P_PACCEL]
        vmax = prm[P_BSPEED] if ball else prm[P_PSPEED]
        vx = world[k, VX]
        vy = world[k, VY]
        if ax != 0.0 or ay != 0.0:
            a = math.sqrt(ax * ax + ay * ay)
            if a > amax:
                ax *= amax / a
                ay *= amax / a
            vx += ax
            vy += ay
            s = math.sqrt(vx * vx + vy * vy)
            if s > vmax:
                vx *= vmax / s
                vy *= vmax / s
        if not ball and mem[k, M_TURNED] != 0.0:
            world[k, BX] = mem[k, M_NBX]
            world[k, BY] = mem[k, M_NBY]
        rand = prm[P_BRAND] if ball else (prm[P_PRAND] if prm[P_PNOISE] != 0.0 else 0.0)
        if rand > 0.0:
            nx, ny = disc_noise(rng, rand * math.sqrt(vx * vx + vy * vy))
            vx += nx
            vy += ny
        decay = prm[P_BDECAY] if ball else prm[P_PDECAY]
        world[k, X] += vx
        world[k, Y] += vy
        world[k, VX] = vx * decay
        world[k, VY] = vy * decay


@_jit
def _separate(world: np.ndarray, a: int, b: int, sa: float, sb: float, post: np.ndarray,
              rng: np.ndarray) -> None:
    """Stadium.calcCollPos: both objects pushed apart from their midpoint to touching distance."""
    mx = 0.5 * (world[a, X] + world[b, X])
    my = 0.5 * (world[a, Y] + world[b, Y])
    ax = world[a, X] - mx
    ay = world[a, Y] - my
    r = 0.5 * (sa + sb) + COLLISION_EPS
    la = math.sqrt(ax * ax + ay * ay)
    if la < COLLISION_EPS:
        ux, uy = disc_noise(rng, 1.0)
        lu = math.sqrt(ux * ux + uy * uy)
        ax = ux / lu
        ay = uy / lu
    else:
        ax /= la
        ay /= la
    post[a, 0] += mx + ax * r
    post[a, 1] += my + ay * r
    post[a, 2] += 1.0
    post[b, 0] += mx - ax * r
    post[b, 1] += my - ay * r
    post[b, 2] += 1.0


@_njit
def collide_released(world: np.ndarray, prm: np.ndarray, post: np.ndarray, rng: np.ndarray) -> None:
    """Stadium.collisions: up to 10 rounds of ball-player and player-player separations (each object
    moved to the mean of its separated positions); every object that collided has its velocity
    multiplied by -0.1. ``post`` (n + 1, 4) is work space."""
    n = world.shape[0] - 1
    ps = prm[P_PSIZE]
    bs = prm[P_BSIZE]
    for k in range(n + 1):
        post[k, 3] = 0.0
    for _ in range(10):
        col = False
        for k in range(n + 1):
            post[k, 0] = 0.0
            post[k, 1] = 0.0
            post[k, 2] = 0.0
        for i in range(n):
            if dist(world[n, X], world[n, Y], world[i, X], world[i, Y]) < bs + ps:
                col = True
                _separate(world, n, i, bs, ps, post, rng)
        for i in range(n - 1):
            for j in range(i + 1, n):
                if dist(world[i, X], world[i, Y], world[j, X], world[j, Y]) < ps + ps:
                    col = True
                    _separate(world, i, j, ps, ps, post, rng)
        for k in range(n + 1):
            if post[k, 2] > 0.0:
                world[k, X] = post[k, 0] / post[k, 2]
                world[k, Y] = post[k, 1] / post[k, 2]
                post[k, 3] = 1.0
        if not col:
            break
    for k in range(n + 1):
        if post[k, 3] != 0.0:
            world[k, VX] *= -0.1
            world[k, VY] *= -0.1


@_njit
def released_commands(world: np.ndarray, counters: np.ndarray, n_keepers: int, prm: np.ndarray,
                      rng: np.ndarray, acc: np.ndarray, mem: np.ndarray, holder: int, target: int,
                      half: float, grid_x: np.ndarray, grid_y: np.ndarray, cache: np.ndarray) -> None:
    """Every player's command for this cycle (``target``: the keeper the holder passes to, -1 hold);
    ``cache`` (CACHE_ROWS + n + 1, >= max(CACHE_OTHER + n, grid points)) is the per-cycle cache's work
    space."""
    if counters[C_CYCLE] == 0:
        start_memory(world, mem)
        ball_factors(prm, cache)
    observe(world, mem)
    fill_predictions(world, mem, cache)
    t = int(counters[C_CYCLE])
    keepers_act(world, acc, mem, n_keepers, holder, target, prm, rng, half, t, grid_x, grid_y, cache)
    takers_act(world, acc, mem, n_keepers, prm, rng, half, t, cache)


@_jit
def random_bodies(world: np.ndarray, rng: np.ndarray) -> None:
    """Uniform body directions (the C# keeps each player's direction from the previous episode)."""
    n = world.shape[0] - 1
    for i in range(n):
        u1, u2, s = disc_point(rng)
        r = math.sqrt(s)
        world[i, BX] = u1 / r
        world[i, BY] = u2 / r
