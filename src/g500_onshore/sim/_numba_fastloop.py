"""The numba side of :mod:`.fastloop` (imported only by :func:`.fastloop.load`): ONE compiled
call flies a whole mission of the headless loop (``sim/loop.py``, :class:`MissionLoop.run`).

Every block below is the readable code's arithmetic, statement by statement in the same
order (so that the figures are bit-identical, not merely close); each names the readable
function it mirrors. The three numeric hot spots are not rewritten: ``rk4_step``, ``fuse``
and ``rollout`` are compiled here from the very Python functions of :mod:`._numba_kernels`
(their ``py_func``), which ``test/unit/sim/test_kernels.py`` checks against the readable
``Girona500Model.step_tuple``, ``NavigationFilter._fuse`` and ``LoopPredictor.rollout``.

Random draws come from the readable objects' own ``numpy.random.Generator`` instances,
passed in (numba draws ``random()`` and ``standard_normal()`` from the same bit generator
with numpy's algorithms: the same stream, in the readable code's order).

What the kernel does not implement it does not guess: it returns a non-zero status (the
heartbeat rule firing, a non-finite state, ...) and :mod:`.fastloop` flies that run on the
readable loop instead.
"""
from __future__ import annotations

import math

import numba
import numpy as np

from . import _numba_kernels as _nk

def _py(f):
    """The Python function behind a numba dispatcher (itself when numba's JIT is disabled)."""
    return getattr(f, "py_func", f)


_rk4 = numba.njit(_py(_nk.rk4_step))
_fuse = numba.njit(_py(_nk.fuse))
_rollout = numba.njit(_py(_nk.rollout))
_wrapa = _nk._wrap

_PI = math.pi
_TWO_PI = 2.0 * math.pi
_INF = math.inf

# ---- status codes (0: flown to the end or to the time limit)
ST_OK = 0
ST_HEARTBEAT = 1        # the 60 s heartbeat rule fired (captain's abort and surface: not implemented)
ST_NONFINITE = 2        # a non-finite plant state (the readable loop raises)
ST_WRENCH = 3           # a non-finite wrench to allocate (the readable allocation raises)
ST_CAPACITY = 4         # a queue outgrew its arrays
ST_GUIDANCE = 5         # non-finite guidance input (the readable guidance raises)

# ---- indices of the scalar parameters (fp)
(DT, NAV_EVERY, CTRL_EVERY, K_END, K0,
 # plant
 G_Z, SURFACE, TC, LAG_A, LAG_M, THRUST_SCALE,
 # sensor
 NOISY,
 # filter settings
 F_MAX_AGE, F_FUTURE, F_DUP, F_REINIT_AFTER, F_CONSIST, F_REINIT_GAP, F_FROZEN_AFTER, F_MAX_SIGMA,
 F_GATE, F_GATE_C, F_HAS_FROZEN,
 # predictor
 PR_STEP, PR_MAX_H, PR_LAG, PR_TRANSIT, PR_TC, PR_ENABLED, PR_AUTO, PR_GZ,
 # controller
 C_CRUISE, C_DECEL, C_ZFF, C_DAMP_FF, C_DIST_FF, C_CRAB, C_MAX_CRAB, C_PHASE, C_W_POS, C_W_DEPTH, C_W_YAW,
 C_W_SPEED, C_SPEED_RATIO, C_ALONG_LIMIT, C_ALONG_SHARE, C_ALONG_FLOOR, C_XU, C_XUU,
 # guidance
 L_KP, L_KI, L_ILIM,
 # allocation (bridge, priority) and the headroom model
 A_MAXP, A_MAXN, A_ZF, H_MAXP, H_MAXN,
 # arbiter
 AR_NAV_TIMEOUT, AR_NAV_LATCH, AR_SAFETY_TIMEOUT,
 # COLA2 side
 V_ENABLED, V_HOLD_DEPTH, V_NAV_TIMEOUT, V_MAXP, V_MAXN, V_ZF, S_WINDOW, S_TIMEOUT, HB_PERIOD, HB_TIMEOUT,
 HB_T0, STATUS_PERIOD, LOOP_HEALTH_CYCLE, LOOP_HEALTH_NAV,
 N_FP) = range(75)

# ---- integer outputs (io)
(O_STATUS, O_K, O_CYCLES, O_SAT, O_NSAMP, O_DONE, O_LAST_AW, O_HAVE_LAST,
 O_F_ACCEPTED, O_F_REJECTED, O_F_INIT, O_F_REINIT_JUMP, O_F_REINIT_GAP, O_F_REINIT_NUM, O_F_OUTLIER,
 O_VCYCLES, O_HB_SENT, O_HB_ANSWERED, O_WINS_HOLD,
 O_LINK,                     # 4 links x (sent, dropped_loss, dropped_outage, delivered, pending): 20
 ) = range(20)
O_SEL = O_LINK + 20         # passed[4], dropped[4] per frame code
N_IO = O_SEL + 8

# ---- float outputs (fo)
F_DONE_AT, F_BRIDGE_TIME, F_CHARGE_T, F_IN_CHARGE, F_LAST_ANSWER, N_FO = range(6)

# frame codes of the selector's counters: the bridge's autonomy / safety / idle frames, the controller's
FR_AUTONOMY, FR_SAFETY, FR_IDLE, FR_CONTROLLER = 0, 1, 2, 3
SRC_AUTONOMY, SRC_SAFETY, SRC_IDLE = 0, 1, 2
# links
UP, DOWN, HB_UP, HB_DOWN = 0, 1, 2, 3
L_SENT, L_LOSS, L_OUTAGE, L_DELIVERED, L_HEAD, L_TAIL = 0, 1, 2, 3, 4, 5


@numba.njit(inline="always")
def _pymax(a, b):
    """Python's ``max(a, b)`` on floats (the first unless the second is larger)."""
    return b if b > a else a


@numba.njit(inline="always")
def _pymin(a, b):
    """Python's ``min(a, b)`` on floats (the first unless the second is smaller)."""
    return b if b < a else a


@numba.njit
def _send(li, t, rng, lf, li_, outages, q_arr):
    """``LinkModel.send_unchecked`` (vehicle/link.py), in-order: returns the queue slot or -1."""
    li_[li, L_SENT] += 1
    for j in range(outages.shape[0]):
        if outages[j, 0] <= t < outages[j, 1]:
            li_[li, L_OUTAGE] += 1
            return -1
    delay, jitter, loss = lf[li, 0], lf[li, 1], lf[li, 2]
    lost = rng.random() < loss if loss > 0.0 else False
    z = rng.standard_normal() if jitter > 0.0 else 0.0
    if lost:
        li_[li, L_LOSS] += 1
        return -1
    arrival = t + _pymax(0.0, delay + jitter * z)
    arrival = _pymax(arrival, lf[li, 3])
    lf[li, 3] = arrival
    slot = li_[li, L_TAIL]
    if slot >= q_arr.shape[1]:
        return -2
    q_arr[li, slot] = arrival
    li_[li, L_TAIL] = slot + 1
    return slot


@numba.njit
def _s2f_wrench(sp, T, ps, pf, ns, nf):
    """``ThrusterModel.wrench_tuple_unchecked`` (vehicle/thrusters.py): T @ f(setpoints)."""
    f = np.empty(5)
    for k in range(5):
        s = sp[k]
        if s > 0.0:
            xs, fs, a = ps, pf, s
        elif s < 0.0:
            xs, fs, a = ns, nf, -s
        else:
            f[k] = 0.0
            continue
        if a >= 1.0:
            fa = fs[fs.shape[0] - 1]
        else:
            i = np.searchsorted(xs, a, side="left")
            s0 = xs[i - 1]
            fa = fs[i - 1] + (fs[i] - fs[i - 1]) * (a - s0) / (xs[i] - s0)
        f[k] = fa if s > 0.0 else -fa
    f0, f1, f2, f3, f4 = f[0], f[1], f[2], f[3], f[4]
    return (T[0, 0] * f0 + T[0, 1] * f1 + T[0, 2] * f2 + T[0, 3] * f3 + T[0, 4] * f4,
            T[1, 0] * f0 + T[1, 1] * f1 + T[1, 2] * f2 + T[1, 3] * f3 + T[1, 4] * f4,
            T[2, 0] * f0 + T[2, 1] * f1 + T[2, 2] * f2 + T[2, 3] * f3 + T[2, 4] * f4,
            T[3, 0] * f0 + T[3, 1] * f1 + T[3, 2] * f2 + T[3, 3] * f3 + T[3, 4] * f4)


@numba.njit
def _uniform_scale(f, hi, lo):
    """``ThrusterModel._uniform_scale``."""
    scale = 1.0
    for k in range(5):
        fi = f[k]
        if fi > hi:
            scale = _pymin(scale, hi / fi)
        elif fi < lo:
            scale = _pymin(scale, lo / fi)
    return scale


@numba.njit
def _allocate(X, Y, Z, N, P, hi_, lo_, zf, pc, nc, priority):
    """``ThrusterModel._allocate`` + ``_setpoints`` (modes "priority" and "scale"):
    (setpoints (5,), saturated)."""
    f = np.empty(5)
    for k in range(5):
        f[k] = P[k, 0] * X + P[k, 1] * Y + P[k, 2] * Z + P[k, 3] * N
    hi, lo = hi_, -lo_
    saturated = False
    for k in range(5):
        if f[k] > hi or f[k] < lo:
            saturated = True
            break
    if saturated:
        if not priority:
            scale = _uniform_scale(f, hi, lo)
            for k in range(5):
                f[k] = f[k] * scale
        else:
            fzn = np.empty(5)
            fxy = np.empty(5)
            for k in range(5):
                fzn[k] = P[k, 2] * Z + P[k, 3] * N
                fxy[k] = P[k, 0] * X + P[k, 1] * Y
            pscale = _uniform_scale(fzn, hi, lo)
            if pscale < 1.0:
                for k in range(5):
                    f[k] = fzn[k] * pscale
            else:
                scale = 1.0
                for k in range(5):
                    fz, fx = fzn[k], fxy[k]
                    if fx > 0.0:
                        scale = _pymin(scale, (hi - fz) / fx)
                    elif fx < 0.0:
                        scale = _pymin(scale, (lo - fz) / fx)
                scale = _pymax(0.0, scale)
                for k in range(5):
                    f[k] = fzn[k] + scale * fxy[k]
        for k in range(5):
            fi = f[k]
            f[k] = hi if fi > hi else lo if fi < lo else fi
    sp = np.empty(5)
    p0, p1, p2, p3, p4, p5 = pc[0], pc[1], pc[2], pc[3], pc[4], pc[5]
    n0, n1, n2, n3, n4, n5 = nc[0], nc[1], nc[2], nc[3], nc[4], nc[5]
    for k in range(5):
        fk = f[k]
        if fk > zf:
            if fk >= hi:
                sp[k] = 1.0
            else:
                s = p0 + fk * (p1 + fk * (p2 + fk * (p3 + fk * (p4 + fk * p5))))
                sp[k] = 1.0 if s > 1.0 else s
        elif fk < -zf:
            if fk <= lo:
                sp[k] = -1.0
            else:
                a = -fk
                s = n0 + a * (n1 + a * (n2 + a * (n3 + a * (n4 + a * n5))))
                sp[k] = -1.0 if s > 1.0 else -s
        else:
            sp[k] = 0.0
    return sp, saturated


@numba.njit
def _headroom(X, Y, Z, N, dx, dy, dz, dn, P, hi_, lo_):
    """``ThrusterModel.headroom``."""
    hi, lo = hi_, -lo_
    t = _INF
    for k in range(P.shape[0]):
        p0, p1, p2, p3 = P[k, 0], P[k, 1], P[k, 2], P[k, 3]
        g = p0 * dx + p1 * dy + p2 * dz + p3 * dn
        if g > 1e-12:
            lim = (hi - (p0 * X + p1 * Y + p2 * Z + p3 * N)) / g
        elif g < -1e-12:
            lim = (lo - (p0 * X + p1 * Y + p2 * Z + p3 * N)) / g
        else:
            continue
        if lim < t:
            t = lim
    return t if t > 0.0 else 0.0


@numba.njit
def _leg_course(path, plen, i):
    """``PathGuidance._leg_course`` (and the "proper" flag of ``_leg``)."""
    a0, a1, b0, b1 = path[i, 0], path[i, 1], path[i + 1, 0], path[i + 1, 1]
    proper = math.hypot(b0 - a0, b1 - a1) > 1e-9
    for j in range(i, plen - 1):
        if math.hypot(path[j + 1, 0] - path[j, 0], path[j + 1, 1] - path[j, 1]) > 1e-9:
            return math.atan2(path[j + 1, 1] - path[j, 1], path[j + 1, 0] - path[j, 0]), proper
    for j in range(i - 1, -1, -1):
        if math.hypot(path[j + 1, 0] - path[j, 0], path[j + 1, 1] - path[j, 1]) > 1e-9:
            return math.atan2(path[j + 1, 1] - path[j, 1], path[j + 1, 0] - path[j, 0]), proper
    return 0.0, proper


@numba.njit
def _inside(wps, radii, k, n, e, d):
    """``PathGuidance._inside`` (Eq. 17)."""
    return (wps[k, 0] - n) ** 2 + (wps[k, 1] - e) ** 2 + (wps[k, 2] - d) ** 2 <= radii[k] ** 2


@numba.njit
def _build_tracking(wps, k, n, e, d, path, index):
    """``PathGuidance._build("tracking", k, position)``: returns the path's length."""
    nw = wps.shape[0]
    path[0, 0], path[0, 1], path[0, 2] = n, e, d
    index[0] = -1
    for j in range(k, nw):
        path[1 + j - k, 0], path[1 + j - k, 1], path[1 + j - k, 2] = wps[j, 0], wps[j, 1], wps[j, 2]
        index[1 + j - k] = j
    return 1 + nw - k


@numba.njit(cache=True)
def fly(fp, x0, plant_T, pl_ps, pl_pf, pl_ns, pl_nf, vc, lin, quad, inv_m, sigma,
        rl, qn, br_P, br_pc, br_nc, br_T, br_ps, br_pf, br_ns, br_nf, hd_P,
        pr_mass, pr_lin, pr_quad, pr_dlim, ax_inertia, ax_zeta, ax_ratio, ax_limit,
        ax_k0, wps, radii, yaw_tol, v_P, v_pc, v_nc, hold_kp, hold_ki, hold_imax, frame_rank,
        lf, outages_up, outages_down, outages_hbu, outages_hbd,
        rng_sensor, rng_up, rng_down, rng_hbu, rng_hbd,
        e_true, e_nav, depth_t, depth_err, io, fo):
    """:meth:`MissionLoop.run <g500_onshore.sim.loop.MissionLoop.run>` (no hooks, stop when
    done) of the COLA2 vehicle side and the pathframe bridge; see the module docstring."""
    dt = fp[DT]
    nav_every, ctrl_every = int(fp[NAV_EVERY]), int(fp[CTRL_EVERY])
    k_end = int(fp[K_END])
    # ------------------------------------------------------------------ links (vehicle/link.py)
    cap = (k_end + 2) // nav_every + 2
    capc = (k_end + 2) // ctrl_every + 2
    li_ = np.zeros((4, 6), dtype=np.int64)
    q_arr = np.empty((4, 2 * max(cap, capc) + 8))
    up_pay = np.empty((q_arr.shape[1], 9))
    down_pay = np.empty((q_arr.shape[1], 6))
    hbu_pay = np.zeros(q_arr.shape[1], dtype=np.int64)
    hbd_pay = np.zeros(q_arr.shape[1], dtype=np.int64)
    # ------------------------------------------------------------------ plant (vehicle/plant.py)
    x = (x0[0], x0[1], x0[2], x0[3], x0[4], x0[5], x0[6], x0[7])
    vct = (vc[0], vc[1], vc[2])
    lint = (lin[0], lin[1], lin[2], lin[3])
    quadt = (quad[0], quad[1], quad[2], quad[3])
    invt = (inv_m[0], inv_m[1], inv_m[2], inv_m[3])
    g_z, surface = fp[G_Z], fp[SURFACE] > 0.5
    tc, lag_a, lag_m, kscale = fp[TC], fp[LAG_A], fp[LAG_M], fp[THRUST_SCALE]
    w_lag = (0.0, 0.0, 0.0, 0.0)
    noisy = fp[NOISY] > 0.5
    # ------------------------------------------------------------------ COLA2 side (vehicle/cola2/)
    sel_values = np.zeros(5)
    sel_t = -_INF
    sel_arrival = np.full(4, -_INF)
    window, sel_timeout = fp[S_WINDOW], fp[S_TIMEOUT]
    v_enabled = fp[V_ENABLED] > 0.5
    v_nav_t, v_depth = -_INF, 0.0
    v_vel = (0.0, 0.0, 0.0, 0.0)
    holding = False
    hold_i = np.zeros(4)
    hold_t = math.nan          # NaN: None
    hb_sent = 0
    hb_next = fp[HB_T0]
    hb_last_answer = fp[HB_T0]
    hb_fired = False
    next_status = 0.0
    in_charge = 0              # 0 "", 1 bridge, 2 vehicle
    charge_t = 0.0
    bridge_time = 0.0
    last_cycle_t = -_INF
    last_nav_t = -_INF
    # ------------------------------------------------------------------ filter (gnc/navigation/)
    f_init = False
    f_time = math.nan
    xl = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    pa = (0.0,) * 21
    pb = (0.0, 0.0, 0.0)
    rn, re, rd, ry, ru, rv, rw, rrr = rl[0], rl[1], rl[2], rl[3], rl[4], rl[5], rl[6], rl[7]
    qnt = (qn[0], qn[1], qn[2], qn[3], qn[4])
    qa, qw, qr, qp, qy = qn[0], qn[1], qn[2], qn[3], qn[4]
    fz_has = False
    fz_c = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    fz_since = math.nan
    fz_frozen = False
    jr_has = False
    jr = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    j_count = 0
    reinit_after = int(fp[F_REINIT_AFTER])
    # ------------------------------------------------------------------ cycle (gnc/cycle.py)
    fix_age = math.nan
    fix_stamp = math.nan
    needs_start = True
    resume_pending = False
    have_last_g = False
    lg_phase, lg_aw = 0, 0
    lg = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)     # the last guidance's start and target
    # predictor (gnc/prediction.py)
    hcap = capc + 4
    h_ts = np.empty(hcap)
    h_ws = np.empty((hcap, 4))
    h_lo, h_hi = 0, 0
    pr_delay = fp[PR_TRANSIT] + fp[PR_LAG]
    dist = np.zeros(4)
    fix_have = False
    fix_t = 0.0
    fix_x = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    h_cached = math.nan
    hm = (0.0, 0.0, 0.0, 0.0)
    pr_lint = (pr_lin[0], pr_lin[1], pr_lin[2], pr_lin[3])
    pr_quadt = (pr_quad[0], pr_quad[1], pr_quad[2], pr_quad[3])
    pr_gz = fp[PR_GZ]
    pr_step, pr_maxh = fp[PR_STEP], fp[PR_MAX_H]
    # controller (gnc/control.py): axes cross, north, east, down, yaw, speed
    ax_int = np.zeros(6)
    ax_last = np.zeros(6)
    ax_kp = ax_k0[0].copy()          # the gains of the constructor's _schedule(0.0)
    ax_kd = ax_k0[1].copy()
    ax_ki = ax_k0[2].copy()
    c_last_t = math.nan
    c_sat = False
    c_sat_zn = False
    along_capped = False
    tuned_for = 0.0
    loop_delay = 0.0
    # guidance (gnc/guidance.py)
    nw = wps.shape[0]
    path = np.zeros((nw + 1, 3))
    index = np.zeros(nw + 1, dtype=np.int64)
    plen = 0
    seg = 0
    phase = 0                  # 0 tracking, 1 turning, 2 done
    g_started = False
    pend = False
    pend_k = 0
    los_i = 0.0
    los_t = math.nan           # NaN: None
    los_kp, los_ki, los_lim = fp[L_KP], fp[L_KI], fp[L_ILIM]
    # arbiter (gnc/arbiter.py): autostart -> running
    mode_running = True
    nav_bad_since = math.nan
    nav_good_since = math.nan
    nav_latch = False
    abort_latch = False
    safety_seen_at = math.nan
    safety_stale = False
    # loop (sim/loop.py)
    tracking = False
    leg_valid = False
    leg = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    lf_n0, lf_e0, lf_d1, lf_s, lf_c = 0.0, 0.0, 0.0, 0.0, 0.0
    nsamp = 0
    cycles = 0
    sat_cycles = 0
    done = False
    done_at = math.nan
    vcycles = 0
    hb_answered = 0
    wins_hold = 0
    sel_passed = np.zeros(4, dtype=np.int64)
    sel_dropped = np.zeros(4, dtype=np.int64)
    n_acc = 0
    n_rej = 0
    n_init = 0
    n_rjump = 0
    n_rgap = 0
    n_rnum = 0
    n_outl = 0
    last_aw = 0
    have_last = False
    status = ST_OK
    zeros5 = np.zeros(5)

    k = int(fp[K0])
    while k <= k_end:
        t = k * dt
        k += 1
        # --- vehicle side: navigator publishes, setpoints arrive --------------------------
        if (k - 1) % nav_every == 0:
            # NavigationSensor.measure_unchecked (vehicle/sensors.py)
            if noisy:
                m0 = x[0] + sigma[0] * rng_sensor.standard_normal()
                m1 = x[1] + sigma[1] * rng_sensor.standard_normal()
                m2 = x[2] + sigma[2] * rng_sensor.standard_normal()
                m3 = x[3] + sigma[3] * rng_sensor.standard_normal()
                m4 = x[4] + sigma[4] * rng_sensor.standard_normal()
                m5 = x[5] + sigma[5] * rng_sensor.standard_normal()
                m6 = x[6] + sigma[6] * rng_sensor.standard_normal()
                m7 = x[7] + sigma[7] * rng_sensor.standard_normal()
            else:
                m0, m1, m2, m3, m4, m5, m6, m7 = x
            m3 = (m3 + _PI) % _TWO_PI - _PI
            slot = _send(UP, t, rng_up, lf, li_, outages_up, q_arr)
            if slot == -2:
                status = ST_CAPACITY
                break
            if slot >= 0:
                up_pay[slot, 0] = t
                up_pay[slot, 1], up_pay[slot, 2], up_pay[slot, 3], up_pay[slot, 4] = m0, m1, m2, m3
                up_pay[slot, 5], up_pay[slot, 6], up_pay[slot, 7], up_pay[slot, 8] = m4, m5, m6, m7
            if tracking:
                e_true[nsamp] = -(x[0] - lf_n0) * lf_s + (x[1] - lf_e0) * lf_c       # Eq. 16, true
                e_nav[nsamp] = -(m0 - lf_n0) * lf_s + (m1 - lf_e0) * lf_c           # Eq. 16, navigation
                depth_t[nsamp] = t
                depth_err[nsamp] = x[2] - lf_d1
                nsamp += 1
            # Cola2VehicleSide.navigation_in -> Cola2Controller.navigation
            v_nav_t, v_depth = t, x[2]
            v_vel = (x[4], x[5], x[6], x[7])
        # downlink arrivals -> the selector (SetpointsSelector.accept), MissionLoop._charge
        while li_[DOWN, L_HEAD] < li_[DOWN, L_TAIL] and q_arr[DOWN, li_[DOWN, L_HEAD]] <= t:
            j = li_[DOWN, L_HEAD]
            li_[DOWN, L_HEAD] = j + 1
            li_[DOWN, L_DELIVERED] += 1
            fr = int(down_pay[j, 0])
            rank = frame_rank[fr]
            sel_arrival[rank] = t
            dropped = False
            for hr in range(rank + 1, 4):
                if t - sel_arrival[hr] <= window:
                    dropped = True
                    break
            if dropped:
                sel_dropped[fr] += 1
                continue
            for q in range(5):
                vq = down_pay[j, 1 + q]
                sel_values[q] = 1.0 if vq > 1.0 else -1.0 if vq < -1.0 else vq
            sel_t = t
            sel_passed[fr] += 1
            if in_charge != 1:
                if in_charge == 1:
                    bridge_time += t - charge_t
                in_charge, charge_t = 1, t
        if (k - 1) % ctrl_every == 0:
            # MissionLoop._vehicle_tick / Cola2VehicleSide.tick
            vcycles += 1
            beat = 0
            if not (t + 1e-9 < hb_next):                     # TeleoperationHeartbeat.beat
                hb_sent += 1
                hb_next = _pymax(hb_next + fp[HB_PERIOD], t - fp[HB_PERIOD])
                beat = hb_sent
            if not (hb_fired or t - hb_last_answer <= fp[HB_TIMEOUT]):   # .fired (captain idle)
                status = ST_HEARTBEAT
                break
            # Cola2Controller.step (no requests: the hold, or zeros)
            reason = not v_enabled or t - v_nav_t > fp[V_NAV_TIMEOUT]
            if not reason and v_depth > fp[V_HOLD_DEPTH]:
                if not holding:
                    hold_i[:] = 0.0
                    hold_t = math.nan
                holding = True
                # ZeroVelocityHold.request
                hdt = 0.0 if hold_t != hold_t else _pymax(0.0, _pymin(t - hold_t, 0.5))
                hold_t = t
                hx = np.empty(4)
                for q in range(4):
                    eq = -v_vel[q]
                    lim = hold_imax[q]
                    hold_i[q] = _pymax(-lim, _pymin(lim, hold_i[q] + hold_ki[q] * eq * hdt))
                    hx[q] = hold_kp[q] * eq + hold_i[q]
                csp, _csat = _allocate(hx[0], hx[1], hx[2], hx[3], v_P, fp[V_MAXP], fp[V_MAXN], fp[V_ZF],
                                       v_pc, v_nc, False)
                wins_hold += 1
            else:
                holding = False
                if reason:
                    csp = zeros5
                else:
                    csp, _csat = _allocate(0.0, 0.0, 0.0, 0.0, v_P, fp[V_MAXP], fp[V_MAXN], fp[V_ZF],
                                           v_pc, v_nc, False)
            # the controller's message into the selector
            rank = frame_rank[FR_CONTROLLER]
            sel_arrival[rank] = t
            dropped = False
            for hr in range(rank + 1, 4):
                if t - sel_arrival[hr] <= window:
                    dropped = True
                    break
            if dropped:
                sel_dropped[FR_CONTROLLER] += 1
            else:
                for q in range(5):
                    vq = csp[q]
                    sel_values[q] = 1.0 if vq > 1.0 else -1.0 if vq < -1.0 else vq
                sel_t = t
                sel_passed[FR_CONTROLLER] += 1
                if in_charge != 2:
                    if in_charge == 1:
                        bridge_time += t - charge_t
                    in_charge, charge_t = 2, t
            if beat > 0:
                slot = _send(HB_UP, t, rng_hbu, lf, li_, outages_hbu, q_arr)
                if slot == -2:
                    status = ST_CAPACITY
                    break
                if slot >= 0:
                    hbu_pay[slot] = beat
            if t + 1e-9 >= next_status:
                next_status = t + fp[STATUS_PERIOD]
                slot = _send(HB_UP, t, rng_hbu, lf, li_, outages_hbu, q_arr)
                if slot == -2:
                    status = ST_CAPACITY
                    break
                if slot >= 0:
                    hbu_pay[slot] = 0          # a SafetySample, level 0
            while li_[HB_UP, L_HEAD] < li_[HB_UP, L_TAIL] and q_arr[HB_UP, li_[HB_UP, L_HEAD]] <= t:
                j = li_[HB_UP, L_HEAD]
                li_[HB_UP, L_HEAD] = j + 1
                li_[HB_UP, L_DELIVERED] += 1
                item = hbu_pay[j]
                if item == 0:
                    safety_seen_at = t         # PriorityArbiter._process_safety: level 0, no abort
                elif t - last_cycle_t <= fp[LOOP_HEALTH_CYCLE] and t - last_nav_t <= fp[LOOP_HEALTH_NAV]:
                    slot = _send(HB_DOWN, t, rng_hbd, lf, li_, outages_hbd, q_arr)
                    if slot == -2:
                        status = ST_CAPACITY
                        break
                    if slot >= 0:
                        hbd_pay[slot] = item + 1
            if status != ST_OK:
                break
            while li_[HB_DOWN, L_HEAD] < li_[HB_DOWN, L_TAIL] and q_arr[HB_DOWN, li_[HB_DOWN, L_HEAD]] <= t:
                j = li_[HB_DOWN, L_HEAD]
                li_[HB_DOWN, L_HEAD] = j + 1
                li_[HB_DOWN, L_DELIVERED] += 1
                mnum = hbd_pay[j]
                if 1 <= mnum - 1 <= hb_sent:              # TeleoperationHeartbeat.answer
                    hb_last_answer = _pymax(hb_last_answer, t)
                    hb_fired = False
                    hb_answered += 1
        # --- shore side: the bridge's control cycle -----------------------------------------
        while li_[UP, L_HEAD] < li_[UP, L_TAIL] and q_arr[UP, li_[UP, L_HEAD]] <= t:
            j = li_[UP, L_HEAD]
            li_[UP, L_HEAD] = j + 1
            li_[UP, L_DELIVERED] += 1
            now = t
            st = up_pay[j, 0]
            sn, se, sd, sy = up_pay[j, 1], up_pay[j, 2], up_pay[j, 3], up_pay[j, 4]
            su, sv, sw, sr = up_pay[j, 5], up_pay[j, 6], up_pay[j, 7], up_pay[j, 8]
            last_nav_t = t
            # NavigationFilter.update: input_gate (gates.py)
            accepted = False
            rej = False
            if not math.isfinite(st + now + sn + se + sd + sy + su + sv + sw + sr):
                rej = True
            elif (abs(sn) > 1.0e5 or abs(se) > 1.0e5 or not -10.0 <= sd <= 1.0e4 or abs(su) > 5.0
                  or abs(sv) > 5.0 or abs(sw) > 3.0 or abs(sr) > 2.0):
                rej = True
            elif st - now > fp[F_FUTURE]:
                rej = True
            elif now - st > fp[F_MAX_AGE]:
                rej = True
            elif f_init and (abs(st - f_time) <= fp[F_DUP] or st < f_time):    # sequence_gate
                rej = True
            else:
                frozen_rej = False
                if fp[F_HAS_FROZEN] > 0.5:                      # FrozenCheck.update
                    content = (sn, se, sd, sy, su, sv, sw, sr)
                    if fz_has and content == fz_c:
                        if st - fz_since > fp[F_FROZEN_AFTER]:
                            fz_frozen = True
                            frozen_rej = True
                    else:
                        fz_has = True
                        fz_c = content
                        fz_since = st
                        fz_frozen = False
                if frozen_rej:
                    rej = True
                else:
                    zl = (sn, se, sd, _wrapa(sy), su, sv, sw, sr)
                    init_now = False
                    if not f_init:
                        init_now = True
                        n_init += 1
                    elif st - f_time > fp[F_REINIT_GAP]:
                        init_now = True
                        n_rgap += 1
                    else:
                        code, d2, d2r, aux, xs, pa1, pb1 = _fuse(xl, pa, pb, zl, st - f_time, (rn, re, rd, ry, ru, rv,
                                                                                            rw, rrr),
                                                                 qnt, fp[F_GATE], fp[F_GATE_C])
                        if code == 0:
                            jr_has = False
                            j_count = 0
                            xl, pa, pb = xs, pa1, pb1
                            f_time = st
                            accepted = True
                            n_acc += 1
                        elif code == 3:
                            zl = (zl[0], zl[1], zl[2], aux, zl[4], zl[5], zl[6], zl[7])
                            init_now = True
                            n_rnum += 1
                        else:
                            # NavigationFilter._outlier / JumpTracker.outlier
                            consistent = False
                            if jr_has:
                                ddt = st - jr[0]
                                if ddt >= 0.0:
                                    pm = jr[4] + 0.5 * jr[8] * ddt          # model.propagate
                                    cpm, spm = math.cos(pm), math.sin(pm)
                                    pn = jr[1] + ddt * (jr[5] * cpm - jr[6] * spm)
                                    pe = jr[2] + ddt * (jr[5] * spm + jr[6] * cpm)
                                    pdd = jr[3] + ddt * jr[7]
                                    consistent = math.sqrt((pn - sn) ** 2 + (pe - se) ** 2
                                                           + (pdd - sd) ** 2) <= fp[F_CONSIST]
                            j_count = j_count + 1 if consistent else 1
                            jr_has = True
                            jr = (st, sn, se, sd, sy, su, sv, sw, sr)
                            if j_count >= reinit_after:
                                init_now = True
                                n_rjump += 1
                            else:
                                rej = True
                                n_outl += 1
                    if init_now:
                        # NavigationFilter._initialise
                        pa = (rn, 0.0, 0.0, 0.0, 0.0, 0.0, re, 0.0, 0.0, 0.0, 0.0, ry, 0.0, 0.0, 0.0, ru, 0.0, 0.0,
                              rv, 0.0, rrr)
                        pb = (rd, 0.0, rw)
                        xl = zl
                        f_time = st
                        f_init = True
                        jr_has = False
                        j_count = 0
                        accepted = True
            if rej:
                n_rej += 1
            if accepted:
                # ControlCycle.on_navigation
                age = now - st
                if math.isfinite(age) and age >= 0.0:
                    a_ = fix_age
                    fix_age = age if not math.isfinite(a_) else a_ + 0.05 * (age - a_)
                    if fp[PR_AUTO] > 0.5:
                        pr_delay = fix_age + fp[PR_LAG]     # LoopPredictor.set_transit
        if (k - 1) % ctrl_every == 0:
            now = t
            # ---------------- ControlCycle.step: NavigationFilter.estimate
            est_ok = f_init
            healthy = False
            est_age = _INF
            xs0 = xs1 = xs2 = xs3 = 0.0
            vn_e = ve_e = vd_e = 0.0
            if est_ok:
                edt = now - f_time
                n_, e_, d_, psi, u, v, w, r = xl
                pm = psi + 0.5 * r * edt
                c, sn_ = math.cos(pm), math.sin(pm)
                ndot = u * c - v * sn_
                edot = u * sn_ + v * c
                psi1 = _wrapa(psi + edt * r)
                c1, s1 = math.cos(psi1), math.sin(psi1)
                xs0, xs1, xs2, xs3 = n_ + edt * ndot, e_ + edt * edot, d_ + edt * w, psi1
                (p00, p01, p03, p04, p05, p07, p11, p13, p14, p15, p17, p33, p34, p35, p37, p44, p45, p47, p55,
                 p57, p77) = pa
                p22, p26, p66 = pb
                h = 0.5 * edt * edt
                a3, a4, a5, a7 = -edt * edot, edt * c, -edt * sn_, -h * edot
                b3, b4, b5, b7 = edt * ndot, edt * sn_, edt * c, h * ndot
                cov0 = (p00 + a3 * a3 * p33 + a4 * a4 * p44 + a5 * a5 * p55 + a7 * a7 * p77
                        + 2.0 * (a3 * p03 + a4 * p04 + a5 * p05 + a7 * p07 + a3 * a4 * p34 + a3 * a5 * p35
                                 + a3 * a7 * p37 + a4 * a5 * p45 + a4 * a7 * p47 + a5 * a7 * p57))
                cov1 = (p11 + b3 * b3 * p33 + b4 * b4 * p44 + b5 * b5 * p55 + b7 * b7 * p77
                        + 2.0 * (b3 * p13 + b4 * p14 + b5 * p15 + b7 * p17 + b3 * b4 * p34 + b3 * b5 * p35
                                 + b3 * b7 * p37 + b4 * b5 * p45 + b4 * b7 * p47 + b5 * b7 * p57))
                cov2 = p22 + edt * (2.0 * p26 + edt * p66)
                cov3 = p33 + edt * (2.0 * p37 + edt * p77)
                adt = abs(edt)
                dt3 = adt * adt * adt / 3.0
                qpa = qp * adt
                cv0, cv1, cv2 = cov0 + qa * dt3 + qpa, cov1 + qa * dt3 + qpa, cov2 + qw * dt3 + qpa
                cv3, cv4, cv5 = cov3 + qr * dt3 + qy * adt, p44 + qa * adt, p55 + qa * adt
                cv6, cv7 = p66 + qw * adt, p77 + qr * adt
                est_age = edt if edt > 0.0 else 0.0
                ch = cv0 + cv1
                if fz_frozen:
                    healthy = False
                elif not est_age <= fp[F_MAX_AGE]:
                    healthy = False
                elif not math.isfinite(xs0 + xs1 + xs2 + xs3 + u + v + w + r + ch + cv2 + cv3 + cv4 + cv5 + cv6
                                       + cv7):
                    healthy = False
                else:
                    healthy = not (math.sqrt(_pymax(cv0, 0.0) + _pymax(cv1, 0.0)) > fp[F_MAX_SIGMA])
                vn_e, ve_e, vd_e = u * c1 - v * s1, u * s1 + v * c1, w
            nav_ok = est_ok and healthy
            have_g = False
            g_phase, g_aw = 0, 0
            gs = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
            auto = False
            saturated = False
            wr0, wr1, wr2, wr3 = 0.0, 0.0, 0.0, 0.0
            mission_completed = False
            asp = zeros5
            if nav_ok and mode_running:
                if needs_start:
                    # PathGuidance.start(est.position)
                    pend = False
                    if _inside(wps, radii, 0, xs0, xs1, xs2):
                        if nw == 1:
                            status = ST_GUIDANCE        # a one-waypoint mission: not in scope
                            break
                        for q in range(nw):
                            path[q, 0], path[q, 1], path[q, 2] = wps[q, 0], wps[q, 1], wps[q, 2]
                            index[q] = q
                        plen = nw
                    else:
                        plen = _build_tracking(wps, 0, xs0, xs1, xs2, path, index)
                    seg, phase, g_started = 0, 0, True
                    los_i, los_t = 0.0, math.nan
                    needs_start = resume_pending = False
                    reset_ctrl = True
                elif resume_pending:
                    # PathGuidance.skip_to(active_waypoint)
                    aw = pend_k if pend else (index[seg + 1] if g_started else 0)
                    pend, pend_k = True, aw
                    resume_pending = False
                    reset_ctrl = True
                else:
                    reset_ctrl = False
                if reset_ctrl:
                    # Controller.reset
                    ax_int[:] = 0.0
                    ax_last[:] = 0.0
                    c_last_t = math.nan
                    c_sat = c_sat_zn = along_capped = False
                n, e, d, yaw, r = xs0, xs1, xs2, xs3, xl[7]
                vn, ve, vd = vn_e, ve_e, vd_e
                stamp = f_time
                if stamp != fix_stamp:
                    fix_stamp = stamp
                    # LoopPredictor.on_fix(stamp, filter state)
                    prev_have, t0p, x0p = fix_have, fix_t, fix_x
                    fix_have, fix_t, fix_x = True, stamp, xl
                    ptc = fp[PR_TC]
                    if prev_have and ptc > 0.0:
                        fdt = stamp - t0p
                        if 0.0 < fdt <= 1.0:
                            span = _pymin(stamp - t0p, pr_maxh)
                            if span <= 0.0:
                                xp = x0p
                            else:
                                nst = max(1, int(math.ceil(span / pr_step - 1e-9)))
                                hh = span / nst
                                if hh != h_cached:
                                    h_cached = hh
                                    hm = (hh / pr_mass[0], hh / pr_mass[1], hh / pr_mass[2], hh / pr_mass[3])
                                xp = _rollout(h_ts[h_lo:h_hi], h_ws[h_lo:h_hi], t0p, x0p, nst, hh, hm, pr_lint,
                                              pr_quadt, (dist[0], dist[1], dist[2], dist[3]), pr_gz, pr_delay)
                            psi_f = xl[3]
                            cf, sf = math.cos(psi_f), math.sin(psi_f)
                            eu, ev, ew, er = xl[4] - xp[4], xl[5] - xp[5], xl[6] - xp[6], xl[7] - xp[7]
                            kk = 1.0 / _pymax(ptc, fdt)
                            fu, fv = pr_mass[0] * eu * kk, pr_mass[1] * ev * kk
                            upd = (cf * fu - sf * fv, sf * fu + cf * fv, pr_mass[2] * ew * kk, pr_mass[3] * er * kk)
                            for q in range(4):
                                val = dist[q] + upd[q]
                                dist[q] = _pymin(_pymax(val, -pr_dlim[q]), pr_dlim[q])
                loop_delay = (now - stamp) + pr_delay
                if fp[PR_ENABLED] > 0.5:
                    # LoopPredictor.predict(now)
                    target = now + pr_delay
                    span = _pymin(target - fix_t, pr_maxh)
                    if span <= 0.0:
                        xp = fix_x
                    else:
                        nst = max(1, int(math.ceil(span / pr_step - 1e-9)))
                        hh = span / nst
                        if hh != h_cached:
                            h_cached = hh
                            hm = (hh / pr_mass[0], hh / pr_mass[1], hh / pr_mass[2], hh / pr_mass[3])
                        xp = _rollout(h_ts[h_lo:h_hi], h_ws[h_lo:h_hi], fix_t, fix_x, nst, hh, hm, pr_lint,
                                      pr_quadt, (dist[0], dist[1], dist[2], dist[3]), pr_gz, pr_delay)
                    pn_, pe_, pd_, ppsi, pu, pv, pw, prr = xp
                    cp, sp_ = math.cos(ppsi), math.sin(ppsi)
                    n, e, d, yaw, vn, ve, vd, r = pn_, pe_, pd_, ppsi, cp * pu - sp_ * pv, sp_ * pu + cp * pv, pw, prr
                # ---------------- PathGuidance.update(now, n, e, d, yaw)
                if not math.isfinite(now + n + e + d + yaw):
                    status = ST_GUIDANCE
                    break
                switched = False
                if pend:
                    pend = False
                    plen = _build_tracking(wps, pend_k, n, e, d, path, index)
                    seg, phase, g_started = 0, 0, True
                    los_i, los_t = 0.0, math.nan
                if phase == 0:
                    tk = index[seg + 1]
                    if _inside(wps, radii, tk, n, e, d):
                        phase = 2 if seg + 1 == plen - 1 else 1
                if phase == 1:
                    tk = index[seg + 1]
                    chi_next, _pr = _leg_course(path, plen, seg + 1)
                    if abs(_wrapa(yaw - chi_next)) < yaw_tol[tk]:
                        seg += 1
                        phase = 0
                        los_i, los_t = 0.0, math.nan
                # PathGuidance._output
                chi_leg, proper = _leg_course(path, plen, seg)
                if phase == 0:
                    if proper:
                        sl, cl = math.sin(chi_leg), math.cos(chi_leg)
                        xte = -(n - path[seg, 0]) * sl + (e - path[seg, 1]) * cl
                        # LosGuidance.update
                        if los_t == los_t and now > los_t and los_ki > 0.0:
                            los_i += xte * (now - los_t)
                            bound = los_lim / los_ki
                            los_i = _pymin(bound, _pymax(-bound, los_i))
                        los_t = now
                        chi_r = math.atan(-los_kp * xte - los_ki * los_i)
                    else:
                        chi_r = 0.0
                    psi_d = (chi_leg + chi_r + _PI) % _TWO_PI - _PI
                elif phase == 1:
                    chi_p1, _pr = _leg_course(path, plen, seg + 1)
                    psi_d = (chi_p1 + _PI) % _TWO_PI - _PI
                else:
                    psi_d = (chi_leg + _PI) % _TWO_PI - _PI
                have_g = True
                g_phase, g_aw = phase, index[seg + 1]
                gs = (path[seg, 0], path[seg, 1], path[seg, 2], path[seg + 1, 0], path[seg + 1, 1], path[seg + 1, 2])
                if phase != 2:
                    # ---------------- Controller.update_values -> _robust (gnc/control.py)
                    cdt = 0.0 if c_last_t != c_last_t else now - c_last_t
                    c_last_t = now
                    cdt = _pymin(_pymax(cdt, 0.0), 1.0)
                    holdg = phase != 0
                    # Controller._schedule(loop_delay)
                    if not abs(loop_delay - tuned_for) < 0.02:
                        tuned_for = loop_delay
                        ph = fp[C_PHASE]
                        w0 = fp[C_W_POS]
                        wp_ = w0 / (1.0 + w0 * loop_delay / ph) if ph > 0.0 else w0
                        w0 = fp[C_W_DEPTH]
                        wd_ = w0 / (1.0 + w0 * loop_delay / ph) if ph > 0.0 else w0
                        w0 = fp[C_W_YAW]
                        wy_ = w0 / (1.0 + w0 * loop_delay / ph) if ph > 0.0 else w0
                        w0 = fp[C_W_SPEED]
                        ws_ = w0 / (1.0 + w0 * loop_delay / ph) if ph > 0.0 else w0
                        for q in range(5):
                            wq = wp_ if q < 3 else (wd_ if q == 3 else wy_)
                            m_ = ax_inertia[q]
                            ax_kp[q], ax_kd[q] = m_ * wq * wq, 2.0 * ax_zeta[q] * m_ * wq
                            ax_ki[q] = m_ * wq * wq * wq / ax_ratio[q] if ax_ratio[q] > 0.0 else 0.0
                        m_ = ax_inertia[5]
                        ax_kp[5], ax_kd[5] = m_ * ws_, 0.0
                        sr_ = fp[C_SPEED_RATIO]
                        ax_ki[5] = m_ * ws_ * ws_ / sr_ if sr_ > 0.0 else 0.0
                    sat, sat_zn = c_sat, c_sat_zn
                    if fp[C_DIST_FF] > 0.5:
                        dn, de, dd, dr = dist[0], dist[1], dist[2], dist[3]
                    else:
                        dn, de, dd, dr = 0.0, 0.0, 0.0, 0.0
                    # _Axis.update, inlined per axis: (index, error, rate, saturated)
                    # down (3)
                    err, rate, axs = gs[5] - d, vd, sat_zn
                    q = 3
                    if ax_ki[q] > 0.0 and cdt > 0.0 and (not axs or err * ax_last[q] < 0.0):
                        b_ = ax_limit[q] / ax_ki[q]
                        i_ = ax_int[q] + err * cdt
                        ax_int[q] = b_ if i_ > b_ else -b_ if i_ < -b_ else i_
                    out = ax_kp[q] * err + ax_ki[q] * ax_int[q] - ax_kd[q] * rate
                    ax_last[q] = out
                    f_d = out + fp[C_ZFF] - dd
                    chi = psi_d
                    f_t = 0.0
                    f_c = 0.0
                    f_n = 0.0
                    f_e = 0.0
                    c_ = 1.0
                    s_ = 0.0
                    if holdg:
                        for q in (1, 2):
                            if q == 1:
                                err, rate = gs[3] - n, vn
                            else:
                                err, rate = gs[4] - e, ve
                            if ax_ki[q] > 0.0 and cdt > 0.0 and (not sat or err * ax_last[q] < 0.0):
                                b_ = ax_limit[q] / ax_ki[q]
                                i_ = ax_int[q] + err * cdt
                                ax_int[q] = b_ if i_ > b_ else -b_ if i_ < -b_ else i_
                            out = ax_kp[q] * err + ax_ki[q] * ax_int[q] - ax_kd[q] * rate
                            ax_last[q] = out
                            if q == 1:
                                f_n = out - dn
                            else:
                                f_e = out - de
                        ax_int[0] = 0.0
                        ax_last[0] = 0.0
                        ax_int[5] = 0.0
                        ax_last[5] = 0.0
                    else:
                        n0, e0, n1, e1 = gs[0], gs[1], gs[3], gs[4]
                        chi = math.atan2(e1 - e0, n1 - n0)
                        c_, s_ = math.cos(chi), math.sin(chi)
                        ect = -(n - n0) * s_ + (e - e0) * c_
                        along_to_go = (n1 - n) * c_ + (e1 - e) * s_
                        v_t = vn * c_ + ve * s_
                        v_n = -vn * s_ + ve * c_
                        u_d = _pymin(fp[C_CRUISE], math.sqrt(2.0 * fp[C_DECEL] * _pymax(along_to_go, 0.0)))
                        ff = -(fp[C_XU] * u_d + fp[C_XUU] * abs(u_d) * u_d) if fp[C_DAMP_FF] > 0.5 else 0.0
                        d_t, d_c = dn * c_ + de * s_, -dn * s_ + de * c_
                        lim_ = fp[C_ALONG_LIMIT]
                        # speed axis (5)
                        q = 5
                        err, axs = u_d - v_t, sat or along_capped
                        if ax_ki[q] > 0.0 and cdt > 0.0 and (not axs or err * ax_last[q] < 0.0):
                            b_ = ax_limit[q] / ax_ki[q]
                            i_ = ax_int[q] + err * cdt
                            ax_int[q] = b_ if i_ > b_ else -b_ if i_ < -b_ else i_
                        out = ax_kp[q] * err + ax_ki[q] * ax_int[q] - ax_kd[q] * 0.0
                        ax_last[q] = out
                        f_t = ff - d_t + out
                        f_t = lim_ if f_t > lim_ else -lim_ if f_t < -lim_ else f_t
                        # cross axis (0)
                        q = 0
                        err, rate = -ect, v_n
                        if ax_ki[q] > 0.0 and cdt > 0.0 and (not sat or err * ax_last[q] < 0.0):
                            b_ = ax_limit[q] / ax_ki[q]
                            i_ = ax_int[q] + err * cdt
                            ax_int[q] = b_ if i_ > b_ else -b_ if i_ < -b_ else i_
                        out = ax_kp[q] * err + ax_ki[q] * ax_int[q] - ax_kd[q] * rate
                        ax_last[q] = out
                        f_c = out - d_c
                        f_n, f_e = c_ * f_t - s_ * f_c, s_ * f_t + c_ * f_c
                        ax_int[1] = 0.0
                        ax_last[1] = 0.0
                        ax_int[2] = 0.0
                        ax_last[2] = 0.0
                        if fp[C_CRAB] > 0.5:
                            slow_c = ax_ki[0] * ax_int[0] - d_c
                            beta = math.atan2(slow_c, _pymax(abs(f_t), 1.0))
                            beta = _pymin(_pymax(beta, -fp[C_MAX_CRAB]), fp[C_MAX_CRAB])
                            psi_d = psi_d + beta
                    yaw_err = (psi_d - yaw + _PI) % _TWO_PI - _PI
                    q = 4
                    err, rate = yaw_err, r
                    if ax_ki[q] > 0.0 and cdt > 0.0 and (not sat_zn or err * ax_last[q] < 0.0):
                        b_ = ax_limit[q] / ax_ki[q]
                        i_ = ax_int[q] + err * cdt
                        ax_int[q] = b_ if i_ > b_ else -b_ if i_ < -b_ else i_
                    out = ax_kp[q] * err + ax_ki[q] * ax_int[q] - ax_kd[q] * rate
                    ax_last[q] = out
                    m_yaw = out - dr
                    if not holdg and abs(f_t) <= fp[C_ALONG_FLOOR]:
                        along_capped = False
                    elif not holdg:
                        cd, sd_ = math.cos(chi - yaw), math.sin(chi - yaw)
                        sign = 1.0 if f_t >= 0.0 else -1.0
                        room = fp[C_ALONG_SHARE] * _headroom(-f_c * sd_, f_c * cd, f_d, m_yaw, sign * cd, sign * sd_,
                                                             0.0, 0.0, hd_P, fp[H_MAXP], fp[H_MAXN])
                        if room < fp[C_ALONG_FLOOR]:
                            room = fp[C_ALONG_FLOOR]
                        along_capped = abs(f_t) > room
                        if along_capped:
                            f_t = sign * room
                            f_n, f_e = c_ * f_t - s_ * f_c, s_ * f_t + c_ * f_c
                    cy, sy_ = math.cos(yaw), math.sin(yaw)
                    wr0, wr1, wr2, wr3 = cy * f_n + sy_ * f_e, -sy_ * f_n + cy * f_e, f_d, m_yaw
                    # ---------------- allocation (priority mode)
                    if not math.isfinite(wr0 + wr1 + wr2 + wr3):
                        status = ST_WRENCH
                        break
                    asp, saturated = _allocate(wr0, wr1, wr2, wr3, br_P, fp[A_MAXP], fp[A_MAXN], fp[A_ZF],
                                               br_pc, br_nc, True)
                    auto = True
                    c_sat = saturated
                    if saturated:
                        _sp2, sat2 = _allocate(0.0, 0.0, wr2, wr3, br_P, fp[A_MAXP], fp[A_MAXN], fp[A_ZF],
                                               br_pc, br_nc, True)
                        c_sat_zn = sat2
                    else:
                        c_sat_zn = False
                else:
                    mission_completed = True
            elif g_started and phase == 2 and not pend:
                mission_completed = True
            # ---------------- PriorityArbiter.step (autonomy / safety / idle)
            if mission_completed and mode_running:
                mode_running = False
            nav_bad = (not est_ok) or not (est_age <= fp[AR_NAV_TIMEOUT]) or not healthy
            if nav_bad:
                if nav_bad_since != nav_bad_since:
                    nav_bad_since = now
                if mode_running and not nav_latch and now - nav_bad_since > fp[AR_NAV_LATCH]:
                    nav_latch = True
                nav_good_since = math.nan
            else:
                nav_bad_since = math.nan
                if nav_good_since != nav_good_since:
                    nav_good_since = now
            if fp[AR_SAFETY_TIMEOUT] < _INF and safety_seen_at == safety_seen_at:
                stale = (now - safety_seen_at > fp[AR_SAFETY_TIMEOUT] and nav_good_since == nav_good_since
                         and now - nav_good_since > fp[AR_SAFETY_TIMEOUT])
                if stale and not safety_stale:
                    abort_latch = True
                safety_stale = stale
            if abort_latch or nav_latch or nav_bad:
                src, fr = SRC_SAFETY, FR_SAFETY
            elif not mode_running:
                src, fr = SRC_IDLE, FR_IDLE
            elif not auto:
                src, fr = SRC_IDLE, FR_IDLE
            else:
                src, fr = SRC_AUTONOMY, FR_AUTONOMY
            dsp = asp if src == SRC_AUTONOMY else zeros5
            if auto and src != SRC_AUTONOMY:
                ax_int[:] = 0.0
                ax_last[:] = 0.0
                c_last_t = math.nan
                c_sat = c_sat_zn = along_capped = False
                resume_pending = True
            if not have_g and nav_ok and have_last_g:
                have_g = True
                g_phase, g_aw, gs = lg_phase, lg_aw, lg
            elif have_g:
                have_last_g = True
                lg_phase, lg_aw, lg = g_phase, g_aw, gs
            cmd_sat = saturated and src == SRC_AUTONOMY
            # LoopPredictor.record
            if auto and not saturated and src == SRC_AUTONOMY:
                rw_ = (wr0, wr1, wr2, wr3)
            else:
                rw_ = _s2f_wrench(dsp, br_T, br_ps, br_pf, br_ns, br_nf)
            if h_hi >= hcap:
                status = ST_CAPACITY
                break
            h_ts[h_hi] = now
            h_ws[h_hi, 0], h_ws[h_hi, 1], h_ws[h_hi, 2], h_ws[h_hi, 3] = rw_
            h_hi += 1
            if h_hi - h_lo > 64:
                keep = now - pr_maxh - pr_delay - 1.0
                jj = np.searchsorted(h_ts[h_lo:h_hi], keep, side="right") - 1
                if jj > 0:
                    h_lo += jj
            # ---------------- back in MissionLoop.run
            cycles += 1
            last_cycle_t = t
            sat_cycles += 1 if cmd_sat else 0
            slot = _send(DOWN, t, rng_down, lf, li_, outages_down, q_arr)
            if slot == -2:
                status = ST_CAPACITY
                break
            if slot >= 0:
                down_pay[slot, 0] = fr
                for q in range(5):
                    down_pay[slot, 1 + q] = dsp[q]
            have_last = have_g
            last_aw = g_aw
            tracking = have_g and src == SRC_AUTONOMY and g_phase != 2
            if have_g:
                if not leg_valid or gs != leg:
                    leg_valid = True
                    leg = gs
                    chi_l = math.atan2(gs[4] - gs[1], gs[3] - gs[0])
                    lf_n0, lf_e0, lf_d1, lf_s, lf_c = gs[0], gs[1], gs[5], math.sin(chi_l), math.cos(chi_l)
            else:
                leg_valid = False
            if have_g and g_phase == 2 and not done:
                done = True
                done_at = t
                break
        # --- plant: SimulatedVehicle.step (vehicle/plant.py) -----------------------------------
        if t - sel_t <= sel_timeout:
            cw = _s2f_wrench(sel_values, plant_T, pl_ps, pl_pf, pl_ns, pl_nf)
        else:
            cw = _s2f_wrench(zeros5, plant_T, pl_ps, pl_pf, pl_ns, pl_nf)
        if kscale != 1.0:
            cw = (cw[0] * kscale, cw[1] * kscale, cw[2] * kscale, cw[3] * kscale)
        if tc <= 0.0:
            w_lag = cw
            tau = cw
        else:
            c0, c1_, c2, c3 = cw
            d0, d1, d2_, d3 = w_lag[0] - c0, w_lag[1] - c1_, w_lag[2] - c2, w_lag[3] - c3
            tau = (c0 + lag_m * d0, c1_ + lag_m * d1, c2 + lag_m * d2_, c3 + lag_m * d3)
            w_lag = (c0 + lag_a * d0, c1_ + lag_a * d1, c2 + lag_a * d2_, c3 + lag_a * d3)
        finite, x = _rk4(x, tau, dt, vct, lint, quadt, invt, g_z, surface)
        if not finite:
            status = ST_NONFINITE
            break
    # ------------------------------------------------------------------ outputs
    io[O_STATUS] = status
    io[O_K] = k
    io[O_CYCLES] = cycles
    io[O_SAT] = sat_cycles
    io[O_NSAMP] = nsamp
    io[O_DONE] = 1 if done else 0
    io[O_LAST_AW] = last_aw
    io[O_HAVE_LAST] = 1 if have_last else 0
    io[O_F_ACCEPTED] = n_acc + n_init + n_rgap + n_rnum + n_rjump
    io[O_F_REJECTED] = n_rej
    io[O_F_INIT] = n_init
    io[O_F_REINIT_JUMP] = n_rjump
    io[O_F_REINIT_GAP] = n_rgap
    io[O_F_REINIT_NUM] = n_rnum
    io[O_F_OUTLIER] = n_outl
    io[O_VCYCLES] = vcycles
    io[O_HB_SENT] = hb_sent
    io[O_HB_ANSWERED] = hb_answered
    io[O_WINS_HOLD] = wins_hold
    for li in range(4):
        b = O_LINK + 5 * li
        io[b] = li_[li, L_SENT]
        io[b + 1] = li_[li, L_LOSS]
        io[b + 2] = li_[li, L_OUTAGE]
        io[b + 3] = li_[li, L_DELIVERED]
        io[b + 4] = li_[li, L_TAIL] - li_[li, L_HEAD]
    for q in range(4):
        io[O_SEL + q] = sel_passed[q]
        io[O_SEL + 4 + q] = sel_dropped[q]
    fo[F_DONE_AT] = done_at
    fo[F_BRIDGE_TIME] = bridge_time
    fo[F_CHARGE_T] = charge_t
    fo[F_IN_CHARGE] = in_charge
    fo[F_LAST_ANSWER] = hb_last_answer
    return status
