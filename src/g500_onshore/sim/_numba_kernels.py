"""The numba side of :mod:`.kernels` (imported only by :func:`.kernels.load`): explicit
signatures, so each kernel is compiled (or loaded from numba's disk cache, ``cache=True``)
when this module is imported and never again while a mission flies. Each kernel is its
readable function's arithmetic, statement by statement in the same order (see
:mod:`.kernels` for which function each one replaces); the pure free functions
(``spd6_inv``, ``component_d2``, ``wrap_angle``) are compiled from the readable code itself.
"""
from __future__ import annotations

import math

import numba
import numpy as np
from numba import types as nt

from ..geometry import wrap_angle
from ..gnc.navigation.filter import spd6_inv
from ..gnc.navigation.gates import component_d2

_f8 = nt.float64
_T3, _T4, _T8, _T21 = nt.UniTuple(_f8, 3), nt.UniTuple(_f8, 4), nt.UniTuple(_f8, 8), nt.UniTuple(_f8, 21)
_T5 = nt.UniTuple(_f8, 5)

_wrap = numba.njit((_f8,), cache=True)(wrap_angle)
_spd6_inv = numba.njit((_T21,), cache=True)(spd6_inv)
_component_d2 = numba.njit((_f8,) * 10, cache=True)(component_d2)

_PI = math.pi


@numba.njit((_T8, _T4, _f8, _T3, _T4, _T4, _T4, _f8, nt.boolean), cache=True)
def rk4_step(x, tau, dt, vc, lin, quad, inv_m, g_z, surface):
    """``Girona500Model.step_tuple`` (vehicle/model.py); returns (finite, new state)."""
    X, Y, Z, Nm = tau
    n0, e0, d0, p0, u0, v0, w0, r0 = x
    vn, ve, vd = vc
    l1, l2, l3, l4 = lin
    q1, q2, q3, q4 = quad
    i1, i2, i3, i4 = inv_m
    Zg = Z - g_z
    cos, sin = math.cos, math.sin
    h = 0.5 * dt
    a1 = (Nm - (l4 + q4 * abs(r0)) * r0) * i4
    r1 = r0 + h * a1
    a2 = (Nm - (l4 + q4 * abs(r1)) * r1) * i4
    r2 = r0 + h * a2
    a3 = (Nm - (l4 + q4 * abs(r2)) * r2) * i4
    r3 = r0 + dt * a3
    a4 = (Nm - (l4 + q4 * abs(r3)) * r3) * i4
    c, s = cos(p0), sin(p0)
    ur = u0 - (c * vn + s * ve)
    vr = v0 - (c * ve - s * vn)
    wr = w0 - vd
    kn1 = c * u0 - s * v0
    ke1 = s * u0 + c * v0
    ku1 = (X - (l1 + q1 * abs(ur)) * ur) * i1
    kv1 = (Y - (l2 + q2 * abs(vr)) * vr) * i2
    kw1 = (Zg - (l3 + q3 * abs(wr)) * wr) * i3
    p = p0 + h * r0
    u = u0 + h * ku1
    v = v0 + h * kv1
    w = w0 + h * kw1
    c, s = cos(p), sin(p)
    ur = u - (c * vn + s * ve)
    vr = v - (c * ve - s * vn)
    wr = w - vd
    kn2 = c * u - s * v
    ke2 = s * u + c * v
    kd2 = w
    ku2 = (X - (l1 + q1 * abs(ur)) * ur) * i1
    kv2 = (Y - (l2 + q2 * abs(vr)) * vr) * i2
    kw2 = (Zg - (l3 + q3 * abs(wr)) * wr) * i3
    p = p0 + h * r1
    u = u0 + h * ku2
    v = v0 + h * kv2
    w = w0 + h * kw2
    c, s = cos(p), sin(p)
    ur = u - (c * vn + s * ve)
    vr = v - (c * ve - s * vn)
    wr = w - vd
    kn3 = c * u - s * v
    ke3 = s * u + c * v
    kd3 = w
    ku3 = (X - (l1 + q1 * abs(ur)) * ur) * i1
    kv3 = (Y - (l2 + q2 * abs(vr)) * vr) * i2
    kw3 = (Zg - (l3 + q3 * abs(wr)) * wr) * i3
    p = p0 + dt * r2
    u = u0 + dt * ku3
    v = v0 + dt * kv3
    w = w0 + dt * kw3
    c, s = cos(p), sin(p)
    ur = u - (c * vn + s * ve)
    vr = v - (c * ve - s * vn)
    wr = w - vd
    kn4 = c * u - s * v
    ke4 = s * u + c * v
    kd4 = w
    ku4 = (X - (l1 + q1 * abs(ur)) * ur) * i1
    kv4 = (Y - (l2 + q2 * abs(vr)) * vr) * i2
    kw4 = (Zg - (l3 + q3 * abs(wr)) * wr) * i3
    g = dt / 6.0
    o0 = n0 + g * (kn1 + 2.0 * (kn2 + kn3) + kn4)
    o1 = e0 + g * (ke1 + 2.0 * (ke2 + ke3) + ke4)
    o2 = d0 + g * (w0 + 2.0 * (kd2 + kd3) + kd4)
    o3 = p0 + g * (r0 + 2.0 * (r1 + r2) + r3)
    o4 = u0 + g * (ku1 + 2.0 * (ku2 + ku3) + ku4)
    o5 = v0 + g * (kv1 + 2.0 * (kv2 + kv3) + kv4)
    o6 = w0 + g * (kw1 + 2.0 * (kw2 + kw3) + kw4)
    o7 = r0 + g * (a1 + 2.0 * (a2 + a3) + a4)
    finite = math.isfinite(o0 + o1 + o2 + o3 + o4 + o5 + o6 + o7)
    if finite and o2 < 0.0 and surface:
        o2 = 0.0
        o6 = max(o6, 0.0)
    return finite, (o0, o1, o2, o3, o4, o5, o6, o7)


@numba.njit((nt.float64[::1], nt.float64[:, ::1], _f8, _T8, nt.int64, _f8, _T4, _T4, _T4, _T4, _f8, _f8),
            cache=True)
def rollout(ts, ws, t0, x, n_steps, h, hm, lin, quad, dist, gz, delay):
    """The loop of ``LoopPredictor.rollout`` (gnc/prediction.py) over the wrench history
    ``ts`` (n,) / ``ws`` (n, 4); ``n_steps`` and ``h`` as the readable method computes them."""
    n, e, d, psi, u, v, w, r = x
    m1, m2, m3, m4 = hm
    l1, l2, l3, l4 = lin
    q1, q2, q3, q4 = quad
    dn, de, dd, dr = dist
    cos, sin = math.cos, math.sin
    nt_ = ts.shape[0]
    i = np.searchsorted(ts, t0 - delay + 1e-9, side="right") - 1   # bisect_right
    s = t0
    for _ in range(n_steps):
        while i + 1 < nt_ and ts[i + 1] <= s - delay + 1e-9:
            i += 1
        if i >= 0:
            X, Y, Z, Nm = ws[i, 0], ws[i, 1], ws[i, 2], ws[i, 3]
        else:
            X, Y, Z, Nm = 0.0, 0.0, 0.0, 0.0
        c, sn = cos(psi), sin(psi)
        bx = c * dn + sn * de
        by = c * de - sn * dn
        u1 = u + (X + bx - (l1 + q1 * abs(u)) * u) * m1
        v1 = v + (Y + by - (l2 + q2 * abs(v)) * v) * m2
        w1 = w + (Z + dd - (l3 + q3 * abs(w)) * w - gz) * m3
        r1 = r + (Nm + dr - (l4 + q4 * abs(r)) * r) * m4
        rm = 0.5 * (r + r1)
        um, vm = 0.5 * (u + u1), 0.5 * (v + v1)
        psi_m = psi + 0.5 * h * rm
        cm, sm = cos(psi_m), sin(psi_m)
        n += h * (cm * um - sm * vm)
        e += h * (sm * um + cm * vm)
        d += h * 0.5 * (w + w1)
        psi += h * rm
        u, v, w, r = u1, v1, w1, r1
        s += h
    return (n, e, d, psi, u, v, w, r)


_ZERO8 = (0.0,) * 8
_ZERO21 = (0.0,) * 21


@numba.njit((_T8, _T21, _T3, _T8, _f8, _T8, _T5, _f8, _f8), cache=True)
def fuse(xl, pa, pb, zl, dt, rl, qn, gate, gate_component):
    """The arithmetic of ``NavigationFilter._fuse`` (gnc/navigation/filter.py).

    Returns (code, d2, d2_component, aux, x, P_A, P_B): code 0 accepted (aux = the wrapped
    yaw innovation), 1 position-gate outlier, 2 component-gate outlier, 3 S not positive
    definite (aux = the predicted yaw + its wrapped innovation: the fix's yaw to
    re-initialise on)."""
    n, e, d, psi, u, v, w, r = xl
    pm = psi + 0.5 * r * dt
    c, sn = math.cos(pm), math.sin(pm)
    ndot = u * c - v * sn
    edot = u * sn + v * c
    xp0 = n + dt * ndot
    xp1 = e + dt * edot
    xp2 = d + dt * w
    xp3 = _wrap(psi + dt * r)
    dt2 = dt * dt * 0.5
    ay, au, av, ar = -dt * edot, dt * c, -dt * sn, -dt2 * edot
    by, bu, bv, br = dt * ndot, dt * sn, dt * c, dt2 * ndot
    (nn, ne, ny, nu, nv, nr, ee, ey, eu, ev, er, yy, yu, yv, yr, uu, uv, ur, vv, vr, rr) = pa
    mnn = nn + ay * ny + au * nu + av * nv + ar * nr
    mne = ne + ay * ey + au * eu + av * ev + ar * er
    mny = ny + ay * yy + au * yu + av * yv + ar * yr
    mnu = nu + ay * yu + au * uu + av * uv + ar * ur
    mnv = nv + ay * yv + au * uv + av * vv + ar * vr
    mnr = nr + ay * yr + au * ur + av * vr + ar * rr
    mee = ee + by * ey + bu * eu + bv * ev + br * er
    mey = ey + by * yy + bu * yu + bv * yv + br * yr
    meu = eu + by * yu + bu * uu + bv * uv + br * ur
    mev = ev + by * yv + bu * uv + bv * vv + br * vr
    mer = er + by * yr + bu * ur + bv * vr + br * rr
    myy = yy + dt * yr
    myr = yr + dt * rr
    qa, qw, qr, qp, qy = qn
    dt3 = dt * dt * dt / 3.0
    a = qa * dt2
    ca, sa = math.cos(psi) * a, math.sin(psi) * a
    pp = qa * dt3 + qp * dt
    nn = mnn + ay * mny + au * mnu + av * mnv + ar * mnr + pp
    ne = mne + by * mny + bu * mnu + bv * mnv + br * mnr
    ee = mee + by * mey + bu * meu + bv * mev + br * mer + pp
    ny = mny + dt * mnr
    ey = mey + dt * mer
    yy = myy + dt * myr + qr * dt3 + qy * dt
    nu, nv, nr = mnu + ca, mnv - sa, mnr
    eu, ev, er = meu + sa, mev + ca, mer
    yu, yv, yr = yu + dt * ur, yv + dt * vr, myr + qr * dt2
    adt = qa * dt
    uu += adt
    vv += adt
    rr += qr * dt
    dd, dw, ww = pb
    dd += dt * (2.0 * dw + dt * ww) + qw * dt3 + qp * dt
    dw += dt * ww + qw * dt2
    ww += qw * dt
    rn, re, rd, ry, ru, rv, rw, rrr = rl
    y0, y1, y2 = zl[0] - xp0, zl[1] - xp1, zl[2] - xp2
    sa_, sb_, sd_ = nn + rn, ne, ee + re
    det = sa_ * sd_ - sb_ * sb_
    sdd = dd + rd
    if det > 0.0 and sdd > 0.0:
        d2 = (y0 * (sd_ * y0 - sb_ * y1) + y1 * (sa_ * y1 - sb_ * y0)) / det + y2 * y2 / sdd
    else:
        d2 = math.inf
    if not d2 <= gate:
        return 1, d2, math.nan, 0.0, _ZERO8, _ZERO21, (0.0, 0.0, 0.0)
    dyaw = _wrap(zl[3] - xp3)
    si = _spd6_inv((nn + rn, ne, ny, nu, nv, nr, ee + re, ey, eu, ev, er, yy + ry, yu, yv, yr,
                    uu + ru, uv, ur, vv + rv, vr, rr + rrr))
    sww = ww + rw
    detb = sdd * sww - dw * dw
    if si is None or not detb > 0.0:
        return 3, d2, math.nan, xp3 + dyaw, _ZERO8, _ZERO21, (0.0, 0.0, 0.0)
    (i00, i01, i02, i03, i04, i05, i11, i12, i13, i14, i15, i22, i23, i24, i25, i33, i34, i35, i44, i45,
     i55) = si
    y3, y4, y5, y6, y7 = dyaw, zl[4] - u, zl[5] - v, zl[6] - w, zl[7] - r
    q0 = i00 * y0 + i01 * y1 + i02 * y3 + i03 * y4 + i04 * y5 + i05 * y7
    q1 = i01 * y0 + i11 * y1 + i12 * y3 + i13 * y4 + i14 * y5 + i15 * y7
    q2 = i02 * y0 + i12 * y1 + i22 * y3 + i23 * y4 + i24 * y5 + i25 * y7
    q3 = i03 * y0 + i13 * y1 + i23 * y3 + i33 * y4 + i34 * y5 + i35 * y7
    q4 = i04 * y0 + i14 * y1 + i24 * y3 + i34 * y4 + i44 * y5 + i45 * y7
    q5 = i05 * y0 + i15 * y1 + i25 * y3 + i35 * y4 + i45 * y5 + i55 * y7
    ib = 1.0 / detb
    jdd, jdw, jww = sww * ib, -dw * ib, sdd * ib
    qd = jdd * y2 + jdw * y6
    qw_ = jdw * y2 + jww * y6
    d2r = _component_d2(dyaw, y4, y5, y6, y7, yy + ry, uu + ru, vv + rv, ww + rw, rr + rrr)
    if not d2r <= gate_component:
        return 2, d2, d2r, 0.0, _ZERO8, _ZERO21, (0.0, 0.0, 0.0)
    yaw = xp3 + y3 - ry * q2
    if not -_PI <= yaw < _PI:
        yaw = _wrap(yaw)
    xs = (xp0 + y0 - rn * q0, xp1 + y1 - re * q1, xp2 + y2 - rd * qd, yaw,
          u + y4 - ru * q3, v + y5 - rv * q4, w + y6 - rw * qw_, r + y7 - rrr * q5)
    pa1 = (rn - rn * rn * i00, -rn * re * i01, -rn * ry * i02, -rn * ru * i03, -rn * rv * i04,
           -rn * rrr * i05, re - re * re * i11, -re * ry * i12, -re * ru * i13, -re * rv * i14,
           -re * rrr * i15, ry - ry * ry * i22, -ry * ru * i23, -ry * rv * i24, -ry * rrr * i25,
           ru - ru * ru * i33, -ru * rv * i34, -ru * rrr * i35, rv - rv * rv * i44, -rv * rrr * i45,
           rrr - rrr * rrr * i55)
    pb1 = (rd - rd * rd * jdd, -rd * rw * jdw, rw - rw * rw * jww)
    return 0, d2, d2r, dyaw, xs, pa1, pb1


def warm() -> None:
    """Nothing to do: the explicit signatures compiled (or loaded) every kernel at import.
    Kept so that :func:`.kernels.load` states where the cost is paid."""
    for k in (rk4_step, rollout, fuse, _wrap, _spd6_inv, _component_d2):
        assert k.signatures, k
        k.disable_compile()
