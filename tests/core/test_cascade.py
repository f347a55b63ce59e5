"""The onboard cascade through the bindings: eq. (11) as hypothesis properties (finite and within
max tilt for any finite input; the thrust vector reproduces U within limits), the loops, and a
closed-loop hover flown from Python with the loops at exact divisions of a 1 kHz physics step."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pigeonlcm import _core

GRAVITY = 9.81
MASS = 1.45

any_finite = st.floats(allow_nan=False, allow_infinity=False)
moderate = st.floats(min_value=-4.0, max_value=4.0, allow_nan=False)
tilts = st.floats(min_value=0.05, max_value=1.5, allow_nan=False)
masses = st.floats(min_value=0.1, max_value=100.0, allow_nan=False)


def thrust_acceleration(setpoint, mass):
    quaternion = _core.quaternion_from_euler_angles(setpoint.roll_pitch_yaw)
    w, x, y, z = quaternion
    body_z = np.array([2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)])
    return body_z * setpoint.collective_thrust / mass - np.array([0.0, 0.0, GRAVITY])


@settings(max_examples=400, deadline=None)
@given(any_finite, any_finite, any_finite, any_finite, masses, tilts)
def test_attitude_from_acceleration_is_finite_and_within_max_tilt(ux, uy, uz, yaw, mass, max_tilt):
    setpoint = _core.attitude_from_acceleration([ux, uy, uz], yaw, mass, max_tilt)
    assert np.all(np.isfinite(setpoint.roll_pitch_yaw))
    assert math.isfinite(setpoint.collective_thrust) and setpoint.collective_thrust > 0.0
    roll, pitch, _ = setpoint.roll_pitch_yaw
    assert abs(roll) <= max_tilt + 1e-12 and abs(pitch) <= max_tilt + 1e-12
    # The vertical demand never falls below 0.3 g upward.
    assert thrust_acceleration(setpoint, mass)[2] >= -0.7 * GRAVITY - 1e-9


@settings(max_examples=300, deadline=None)
@given(moderate, moderate, moderate, st.floats(min_value=-math.pi, max_value=math.pi, allow_nan=False))
def test_thrust_vector_reproduces_the_command_within_limits(ux, uy, uz, yaw):
    command = np.array([ux, uy, uz])
    max_tilt = 0.9  # |horizontal| <= 4 sqrt(2) < (g - 4) tan(0.9): never limited
    setpoint = _core.attitude_from_acceleration(command, yaw, MASS, max_tilt)
    np.testing.assert_allclose(thrust_acceleration(setpoint, MASS), command, atol=1e-9)
    assert setpoint.roll_pitch_yaw[2] == yaw


def test_attitude_and_rate_controllers():
    attitude = _core.AttitudeController(_core.AttitudeControllerParameters(integral=[0.0, 0.0, 0.0]))
    rates = attitude.update([0.1, 0.0, 3.1], [0.0, 0.0, -3.1], 0.02)
    np.testing.assert_allclose(rates, [0.8, 0.0, 3.0 * (6.2 - 2 * math.pi)], atol=1e-12)
    rate = _core.RateController()
    torque = rate.update([1.0, 0.0, 0.0], [0.0, 0.0, 0.0], 0.004)
    np.testing.assert_allclose(torque, [0.4, 0.0, 0.0])
    assert np.array_equal(rate.update([math.nan, 0.0, 0.0], [0.0, 0.0, 0.0], 0.004), torque)
    with pytest.raises(ValueError, match="RateControllerParameters.proportional"):
        _core.RateController(_core.RateControllerParameters(proportional=[-1.0, 0.0, 0.0]))


def test_cascade_parameters_are_edited_in_place():
    parameters = _core.CascadeParameters()
    parameters.attitude.proportional = [5.0, 5.0, 2.0]
    parameters.rate.derivative = (0.0, 0.0, 0.0)
    np.testing.assert_array_equal(parameters.attitude.proportional, [5.0, 5.0, 2.0])
    np.testing.assert_array_equal(parameters.rate.derivative, [0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="max_tilt"):
        _core.VehicleCascade(_core.QuadrotorParameters(), _core.CascadeParameters(max_tilt=2.0))
    with pytest.raises(ValueError, match="acceleration"):
        _core.VehicleCascade(_core.QuadrotorParameters()).set_acceleration_command([1.0, 2.0])


def fly_position_hold(noise, seconds, reference, start=(0.0, 0.0, 5.0), seed=1):
    """Position hold U = -2.5 (p - p_ref) - 2.8 v at 20 Hz over the cascade; returns ground truth."""
    vehicle = _core.QuadrotorParameters()
    plant = _core.QuadrotorPlant(vehicle)
    plant.reset_to_hover(np.asarray(start, float))
    cascade = _core.VehicleCascade(vehicle)
    sensors = _core.SensorModel(_core.SensorNoiseParameters(enabled=noise), seed)
    reference = np.asarray(reference, float)
    commands = np.full(4, vehicle.mass * GRAVITY / 4.0)
    positions = []
    for step in range(int(round(seconds * 1000))):
        sample = sensors.sample(plant.state, 1e-3)
        if step % 50 == 0:
            cascade.set_acceleration_command(
                -2.5 * (sample.kinematics.position - reference) - 2.8 * sample.kinematics.velocity
            )
        if step % 20 == 0:
            cascade.update_attitude(sample, 0.02)
        if step % 4 == 0:
            commands = cascade.update_rate(sample, 0.004)
        plant.step(commands, None, 1e-3)
        positions.append(plant.state.position)
    return np.array(positions)


def test_closed_loop_hover_with_noise():
    start = np.array([0.0, 0.0, 5.0])
    positions = fly_position_hold(True, 5.0, start, start)
    error = np.linalg.norm(positions - start, axis=1)
    assert error.max() < 0.3
    assert error.max() > 1e-3  # the noise reached the loop


def test_closed_loop_horizontal_step():
    start = np.array([0.0, 0.0, 5.0])
    positions = fly_position_hold(False, 6.0, start + [1.0, 0.0, 0.0], start)
    progress = positions[:, 0] - start[0]
    assert progress.max() < 1.25
    assert progress[-1] == pytest.approx(1.0, abs=0.05)
    assert np.abs(positions[:, 2] - start[2]).max() < 0.05
