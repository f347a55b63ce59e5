"""The lockstep NetworkModel's latency, loss and range as flights: four vehicles in a square past a
post in gusts, each run against the same seed with a perfect network, judged from ground truth
(the recorded positions' shape error, separation and clearance). A network that hides neighbours
from the consensus term of (4) must show as a larger shape error; avoidance must hold throughout."""

import pytest

from flight_scenarios import four_vehicle_square_along_minus_y
from pigeonlcm import simulate

SEED = 2
SETTLED_AFTER_S = 3.0


def square_past_a_post(network=None):
    return four_vehicle_square_along_minus_y(
        "network-effects",
        SEED,
        0.8,
        obstacles=[{"shape": "cylinder", "center": [0.3, -12.0], "radius": 0.5}],
        wind={"gust_stddev": 0.6, "gust_time_constant": 1.0},
        **({"network": network} if network is not None else {}),
    )


def mean_shape_error(result):
    return float(result.formation_error()[result.times > SETTLED_AFTER_S].mean())


def assert_flown_safely(result):
    assert result.metrics["collisions"] == {"vehicle_vehicle": 0, "vehicle_obstacle": 0}
    assert result.metrics["min_obstacle_clearance_m"] > 0.3
    assert result.metrics["min_inter_vehicle_distance_m"] > 1.0


@pytest.fixture(scope="module")
def perfect_network():
    result = simulate(square_past_a_post())
    assert result.network["delivered"] == result.network["sent"] > 0
    assert_flown_safely(result)
    return result


def test_a_range_below_the_spacing_leaves_the_consensus_term_empty_and_the_shape_error_grows(perfect_network):
    result = simulate(square_past_a_post({"range_m": 1.0}))
    assert result.network["delivered"] == 0 and result.network["out_of_range"] == result.network["sent"]
    assert_flown_safely(result)
    # Measured (seeds 2 and 3): 0.194 m against 0.092 m with every neighbour heard (2.1x).
    assert mean_shape_error(result) > 1.5 * mean_shape_error(perfect_network)


def test_heavy_loss_still_avoids_and_the_shape_error_grows(perfect_network):
    result = simulate(square_past_a_post({"loss": 0.9}))
    assert 0.85 < result.network["lost"] / result.network["sent"] < 0.95
    assert_flown_safely(result)
    # Measured (seeds 2 and 3): 0.117 and 0.109 m against 0.092 and 0.093 m (1.26x, 1.18x).
    assert mean_shape_error(result) > 1.1 * mean_shape_error(perfect_network)


def test_latency_costs_shape_and_past_the_neighbour_timeout_the_consensus(perfect_network):
    # Below the neighbour timeout (0.5 s) the law extrapolates each state over its age, so latency
    # costs little but never nothing; 800 ms is past the timeout: every neighbour is stale and
    # leaves the consensus sum, as with the range cut. Measured mean shape error at 0, 200, 400,
    # 800 ms: (seed 2) 0.0923, 0.0931, 0.0933, 0.1943 m; (seed 3) 0.0926, 0.0941, 0.0941, 0.1934 m.
    # Every message is delayed, none dropped (the simulator sizes the links for the delay).
    perfect = mean_shape_error(perfect_network)
    errors = {}
    for latency_ms in (200, 400, 800):
        result = simulate(square_past_a_post({"latency_ms": latency_ms}))
        assert_flown_safely(result)
        assert result.network["overflowed"] == 0, result.network
        errors[latency_ms] = mean_shape_error(result)
    print(f"mean shape error at 0 ms {perfect:.4f}, then", {key: round(value, 4) for key, value in errors.items()})
    assert perfect < errors[200] < perfect + 0.01 and perfect < errors[400] < perfect + 0.01, (perfect, errors)
    assert errors[800] > 1.5 * perfect, (perfect, errors)
