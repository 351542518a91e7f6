"""Girona500 4-DOF model (Eq. 3-11) and its RK4 integrator."""
import math

import numpy as np
import pytest

from g500_onshore.params import HydroCoefficients, ParameterError, load_coefficients, config_path
from g500_onshore.vehicle.model import DEFAULT_DT, Girona500Model, convergence_error
from g500_onshore.vehicle.thrusters import ThrusterModel

# Table 1 and the environment, written out here so the test does not share the model's arithmetic.
M, VOL, IZ, RHO, G = 180.0, 0.1837, 40.70, 1025.0, 9.81
NET_BUOYANCY = RHO * G * VOL - M * G           # B - W, about +81.35 N
DOF_KEYS = {"u": ("X_u", "X_uu"), "v": ("Y_v", "Y_vv"), "w": ("Z_w", "Z_ww"), "r": ("N_r", "N_rr")}
TAU_INDEX = {"u": 0, "v": 1, "w": 2, "r": 3}
STATE_INDEX = {"u": 4, "v": 5, "w": 6, "r": 7}


def root_of_damping(coeffs: HydroCoefficients, dof: str, force: float) -> float:
    """Independent root of -(X_u + X_|u|u |s|) s = F via numpy.roots on the sign branch."""
    lin, quad = (-getattr(coeffs, k) for k in DOF_KEYS[dof])
    sign = math.copysign(1.0, force)
    roots = np.roots([quad, lin, -abs(force)]) if quad > 0 else np.array([abs(force) / lin])
    real = [r.real for r in np.atleast_1d(roots) if abs(r.imag) < 1e-12 and r.real >= 0]
    assert len(real) == 1
    return sign * real[0]


def test_terms_match_equations_4_and_8(vehicle_params):
    c = vehicle_params.coefficients
    m = Girona500Model(vehicle_params, surface=False)
    assert m.mass_terms == pytest.approx((M - c.X_udot, M - c.Y_vdot, M - c.Z_wdot, IZ - c.N_rdot))
    assert m.restoring[2] == pytest.approx(NET_BUOYANCY)
    assert m.g_z == pytest.approx(81.349, abs=1e-3)
    # At rest, the only force is buoyancy: w-dot = -(B - W) / (m - Z_wdot) < 0 (rising).
    d = m.derivatives(np.zeros(8), np.zeros(4))
    assert d[:6] == pytest.approx(np.zeros(6))
    assert d[7] == 0.0
    assert d[6] == pytest.approx(-NET_BUOYANCY / (M - c.Z_wdot))


def test_kinematics_yaw_rotation(default_params):
    m = Girona500Model(default_params, surface=False)
    x = np.array([0, 0, 0, math.pi / 2, 1.0, 0.5, 0.2, 0.1])
    d = m.derivatives(x, np.zeros(4))
    # psi = 90 deg (heading East): surge goes East, sway (to starboard) goes South.
    assert d[0] == pytest.approx(-0.5)
    assert d[1] == pytest.approx(1.0)
    assert d[2] == pytest.approx(0.2)
    assert d[3] == pytest.approx(0.1)


@pytest.mark.parametrize("dof,force", [("u", 150.0), ("u", -120.0), ("v", 60.0), ("v", -90.0),
                                       ("r", 25.0), ("r", -10.0)])
def test_steady_speed_under_constant_thrust(vehicle_params, dof, force):
    model = Girona500Model(vehicle_params, surface=False)
    expected = root_of_damping(vehicle_params.coefficients, dof, force)
    assert model.steady_state_speed(dof, force) == pytest.approx(expected, rel=1e-9)
    tau = [0.0, 0.0, NET_BUOYANCY, 0.0]            # hold depth: cancel buoyancy exactly
    tau[TAU_INDEX[dof]] = force
    x = model.advance(np.zeros(8), tau, 300.0)
    assert x[STATE_INDEX[dof]] == pytest.approx(expected, rel=1e-6, abs=1e-6)
    assert abs(x[6]) < 1e-9                         # no heave motion


@pytest.mark.parametrize("force", [200.0, -200.0, 60.0])
def test_steady_heave_includes_buoyancy(vehicle_params, force):
    model = Girona500Model(vehicle_params, surface=False)
    expected = root_of_damping(vehicle_params.coefficients, "w", force - NET_BUOYANCY)
    assert model.steady_state_speed("w", force) == pytest.approx(expected, rel=1e-9)
    x = model.advance(np.zeros(8), [0.0, 0.0, force, 0.0], 300.0)
    assert x[6] == pytest.approx(expected, rel=1e-6)


def test_steady_speed_from_thruster_setpoints(vehicle_params):
    """Full forward setpoint on both surge thrusters: speed = root at X = 2 * 104.659 N."""
    tm = ThrusterModel(vehicle_params.thrusters)
    model = Girona500Model(vehicle_params, surface=False)
    tau = tm.wrench_from_setpoints([-1.0, -1.0, 0.0, 0.0, 0.0])
    assert tau == pytest.approx([2 * 104.659, 0, 0, 0])
    x = model.advance(np.zeros(8), tau + np.array([0, 0, NET_BUOYANCY, 0]), 200.0)
    assert x[4] == pytest.approx(root_of_damping(vehicle_params.coefficients, "u", 2 * 104.659), rel=1e-6)


def test_zero_thrust_rises_at_terminal_speed(vehicle_params):
    model = Girona500Model(vehicle_params, surface=False)
    c = vehicle_params.coefficients
    lin, quad = -c.Z_w, -c.Z_ww
    terminal = (-lin + math.sqrt(lin * lin + 4 * quad * NET_BUOYANCY)) / (2 * quad)
    assert model.steady_state_speed("w", 0.0) == pytest.approx(-terminal, rel=1e-9)
    x0 = np.array([0, 0, 10.0, 0, 0, 0, 0, 0])
    x = model.advance(x0, np.zeros(4), 60.0)
    assert x[6] == pytest.approx(-terminal, rel=1e-6)
    assert x[2] < 10.0 - 0.8 * terminal * 60.0      # depth decreased: the vehicle rose


@pytest.mark.parametrize("psi0", [0.0, 0.7, -2.5])
def test_current_carries_the_vehicle(vehicle_params, psi0):
    vc = (0.2 * math.cos(math.radians(60)), 0.2 * math.sin(math.radians(60)), 0.05)
    model = Girona500Model(vehicle_params, vc, surface=False)
    x0 = np.array([0, 0, 5.0, psi0, 0, 0, 0, 0])
    x = model.advance(x0, np.zeros(4), 1500.0)
    c, s = math.cos(x[3]), math.sin(x[3])
    u_c, v_c = c * vc[0] + s * vc[1], -s * vc[0] + c * vc[1]
    assert x[3] == pytest.approx(psi0)              # no yaw moment from a current
    assert x[4] - u_c == pytest.approx(0.0, abs=2e-3)
    assert x[5] - v_c == pytest.approx(0.0, abs=2e-3)
    # Vertical: relative heave speed is the buoyant terminal speed; over ground it adds V_D.
    assert x[6] == pytest.approx(vc[2] + model.steady_state_speed("w", 0.0), abs=1e-6)
    # Over the last 10 s the vehicle moves with the water horizontally.
    x2 = model.advance(x, np.zeros(4), 10.0)
    assert (x2[0] - x[0]) / 10.0 == pytest.approx(vc[0], abs=2e-3)
    assert (x2[1] - x[1]) / 10.0 == pytest.approx(vc[1], abs=2e-3)


def test_current_setter_and_relative_damping(default_params):
    model = Girona500Model(default_params, surface=False)
    model.current_ned = (0.3, 0.0, 0.0)
    # Vehicle at rest heading North in a 0.3 m/s northward current: dragged forward.
    d = model.derivatives(np.zeros(8), np.array([0, 0, NET_BUOYANCY, 0]))
    assert d[4] == pytest.approx(model.damping_force("u", 0.3) / model.mass_terms[0])
    # Moving with the water: no force.
    d = model.derivatives(np.array([0, 0, 0, 0, 0.3, 0, 0, 0]), np.array([0, 0, NET_BUOYANCY, 0]))
    assert d[4:] == pytest.approx(np.zeros(4))


def test_step_is_classical_rk4(default_params):
    """The hand-inlined step equals a generic RK4 written on derivatives()."""
    model = Girona500Model(default_params, (0.1, -0.05, 0.02), surface=False)
    rng = np.random.default_rng(3)
    for _ in range(20):
        x = rng.normal(size=8)
        tau = rng.normal(scale=80.0, size=4)
        dt = 0.05
        k1 = model.derivatives(x, tau)
        k2 = model.derivatives(x + dt / 2 * k1, tau)
        k3 = model.derivatives(x + dt / 2 * k2, tau)
        k4 = model.derivatives(x + dt * k3, tau)
        ref = x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        assert model.step(x, tau, dt) == pytest.approx(ref, rel=1e-12, abs=1e-12)


def test_integrator_converges(vehicle_params):
    err = convergence_error(vehicle_params, DEFAULT_DT)
    assert err < 1e-3
    # The check can fail: a coarse step is visibly worse.
    assert convergence_error(vehicle_params, 1.0) > 10 * err


def test_simulate_shapes_and_inputs(default_params):
    model = Girona500Model(default_params, surface=False)
    seen = []

    def tau_fn(t, x):
        seen.append((t, x.shape))
        return [10.0, 0.0, 0.0, 0.0]

    t, X = model.simulate(np.zeros(8), tau_fn, 1.03, 0.05)
    assert X.shape == (len(t), 8)
    assert t[0] == 0.0 and t[-1] == pytest.approx(1.03)
    assert len(seen) == len(t) - 1 and seen[0] == (0.0, (8,))
    assert np.all(np.diff(t) > 0)
    # Same as advance() over the same duration.
    assert X[-1] == pytest.approx(model.advance(np.zeros(8), [10.0, 0, 0, 0], 1.03, 0.05))


@pytest.mark.parametrize("x,tau", [
    (np.zeros(8), [math.nan, 0, 0, 0]),
    (np.zeros(8), [0, 0, 0, math.inf]),
    ([0, 0, 0, math.nan, 0, 0, 0, 0], np.zeros(4)),
    (np.zeros(7), np.zeros(4)),
    (np.zeros(8), np.zeros(5)),
    (np.zeros((2, 4)), np.zeros(4)),
    ("abcdefgh", np.zeros(4)),
])
def test_bad_inputs_raise(default_params, x, tau):
    model = Girona500Model(default_params, surface=False)
    with pytest.raises(ValueError):
        model.step(x, tau, 0.05)
    with pytest.raises(ValueError):
        model.derivatives(x, tau)


def test_bad_dt_and_dof(default_params):
    model = Girona500Model(default_params, surface=False)
    for dt in (0.0, -0.1, math.nan):
        with pytest.raises(ValueError, match="dt"):
            model.step(np.zeros(8), np.zeros(4), dt)
    with pytest.raises(ValueError, match="dof"):
        model.steady_state_speed("q", 1.0)
    with pytest.raises(ValueError, match="force"):
        model.steady_state_speed("u", math.nan)
    with pytest.raises(ValueError, match="current_ned"):
        Girona500Model(default_params, (math.nan, 0.0, 0.0))
    with pytest.raises(ValueError, match="current_ned"):
        Girona500Model(default_params, (0.1, 0.0))


def test_positive_damping_coefficient_rejected(default_params):
    c = load_coefficients(config_path("coefficients_current.yaml")).as_dict()
    c["X_u"] = 5.0
    bad = default_params.with_coefficients(HydroCoefficients(**c))
    with pytest.raises(ParameterError, match="X_u"):
        Girona500Model(bad)


def test_yaw_is_not_wrapped_in_the_state(default_params):
    model = Girona500Model(default_params, surface=False)
    x = model.advance(np.zeros(8), [0, 0, NET_BUOYANCY, 30.0], 120.0)
    assert x[3] > 2 * math.pi                        # continuous yaw angle, turned > 1 revolution


def test_the_surface_bounds_the_depth(default_params) -> None:
    """Idle and buoyant, the vehicle rises and then floats at D = 0 (never above)."""
    model = Girona500Model(default_params)
    x = model.advance([0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0], 60.0)
    assert x[2] == 0.0 and x[6] == 0.0
    # pushing down from the surface still dives
    x = model.advance(x, [0.0, 0.0, 150.0, 0.0], 10.0)
    assert x[2] > 0.5
