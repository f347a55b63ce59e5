# Type stubs of the C++ module, generated from the built module by pybind11-stubgen:
#   PYTHONPATH=BUILD/pythonpath pybind11-stubgen pigeonlcm._core -o OUT --numpy-array-use-type-var \
#     --ignore-invalid-expressions '<.*>'
# Regenerate after changing the bindings; do not edit by hand.
"""
C++ core of pigeonlcm: control law, cascade, plant, obstacles, network, simulator, message authentication
"""
from __future__ import annotations
import collections.abc
import numpy
import numpy.typing
import typing
__all__: list[str] = ['ArtificialPotentialField', 'ArtificialPotentialFieldParameters', 'AttitudeController', 'AttitudeControllerParameters', 'AttitudeSetpoint', 'AuthenticationKeys', 'CASCADE_TRACKING_LAG', 'CascadeParameters', 'FormationAvoidanceLaw', 'FormationDescription', 'FormationReference', 'KinematicState', 'LawOutput', 'LawParameters', 'LockstepSimulator', 'MAX_TRACKED_OBSTACLES', 'MetricsAccumulator', 'MixerOutput', 'ModelPredictiveController', 'ModelPredictiveParameters', 'MotorMixer', 'NeighbourInput', 'NeighbourMessage', 'NetworkCounters', 'NetworkModel', 'NetworkParameters', 'ObstacleDescription', 'ObstacleField', 'ObstacleInput', 'PolicyParameters', 'QuadrotorParameters', 'QuadrotorPlant', 'QuadrotorState', 'RUNTIME_MAX_VEHICLES', 'RateController', 'RateControllerParameters', 'SafetyParameters', 'SensorModel', 'SensorNoiseParameters', 'SensorSample', 'SharedLibraryParameters', 'SimulationConfig', 'StateEstimatorParameters', 'SteppedFlight', 'VehicleCascade', 'VehicleFault', 'WindModel', 'WindParameters', 'attitude_from_acceleration', 'collision_repulsion', 'euler_angles_from_quaternion', 'is_authenticated_channel', 'load_authentication_keys', 'obstacle_in_field_of_view', 'parameter_schema', 'policy_commands', 'policy_observation_bounds', 'quaternion_from_euler_angles', 'record_metrics', 'simulation_config_from_json', 'simulation_config_to_json', 'tag_message', 'validate_runtime_config', 'verify_message', 'write_new_authentication_keys', 'write_vehicle_key_set']
class SimulationConfig:
    """
    One flight: vehicles, formation, graph, obstacles, every model.
    """
    __hash__: typing.ClassVar[None] = None
    def __eq__(self, arg0: SimulationConfig) -> bool:
        ...
    def __init__(self, **kwargs) -> None:
        """
        Any field by name; the others keep their defaults.
        """
    def __repr__(self) -> str:
        ...
    def differences(self, other: SimulationConfig) -> list[str]:
        """
        The paths of the fields whose bits differ from other's.
        """
    def validate(self) -> str:
        """
        '' when valid, else 'field: value: expected ...'.
        """
    @property
    def cascade(self) -> CascadeParameters:
        """
        the onboard cascade below the law
        """
    @cascade.setter
    def cascade(self, arg0: CascadeParameters) -> None:
        ...
    @property
    def controller(self) -> str:
        """
        in each vehicle's 20 Hz slot: the paper's law, a baseline, a Python class (lockstep only), a saved policy or a controller library of your own
        """
    @controller.setter
    def controller(self, arg1: str) -> None:
        ...
    @property
    def duration(self) -> float:
        """
        simulated or flown time (s)
        """
    @duration.setter
    def duration(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def edges(self) -> tuple:
        """
        (j, i): vehicle i hears vehicle j, w_ij = 1
        """
    @edges.setter
    def edges(self, arg1: collections.abc.Sequence[tuple[typing.SupportsInt | typing.SupportsIndex, typing.SupportsInt | typing.SupportsIndex]]) -> None:
        ...
    @property
    def formation(self) -> FormationDescription:
        """
        the desired formation c(t)
        """
    @formation.setter
    def formation(self, arg0: FormationDescription) -> None:
        ...
    @property
    def initial_positions(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        one per vehicle (m)
        """
    @initial_positions.setter
    def initial_positions(self, arg1: typing.Any) -> None:
        ...
    @property
    def initial_yaws(self) -> tuple:
        """
        one per vehicle, or none: all zero (rad)
        """
    @initial_yaws.setter
    def initial_yaws(self, arg1: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex]) -> None:
        ...
    @property
    def law(self) -> LawParameters:
        """
        the paper's law
        """
    @law.setter
    def law(self, arg0: LawParameters) -> None:
        ...
    @property
    def model_predictive(self) -> ModelPredictiveParameters:
        """
        the MPC baseline
        """
    @model_predictive.setter
    def model_predictive(self, arg0: ModelPredictiveParameters) -> None:
        ...
    @property
    def neighbour_timeout(self) -> float:
        """
        a neighbour silent for longer leaves the consensus sum (still avoided) (s)
        """
    @neighbour_timeout.setter
    def neighbour_timeout(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def network(self) -> NetworkParameters:
        """
        the WLAN of the lockstep simulator
        """
    @network.setter
    def network(self, arg0: NetworkParameters) -> None:
        ...
    @property
    def obstacles(self) -> tuple:
        """
        the obstacles, static or moving
        """
    @obstacles.setter
    def obstacles(self, arg1: collections.abc.Sequence[ObstacleDescription]) -> None:
        ...
    @property
    def physics_rate_hz(self) -> int:
        """
        the plant's rate, a multiple of 500 (the 250, 50 and 20 Hz loops divide it) (Hz)
        """
    @physics_rate_hz.setter
    def physics_rate_hz(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def policy(self) -> PolicyParameters:
        """
        a policy saved from the learning environment
        """
    @policy.setter
    def policy(self, arg0: PolicyParameters) -> None:
        ...
    @property
    def potential_field(self) -> ArtificialPotentialFieldParameters:
        """
        the APF baseline
        """
    @potential_field.setter
    def potential_field(self, arg0: ArtificialPotentialFieldParameters) -> None:
        ...
    @property
    def record_budget_mb(self) -> float:
        """
        the stored record's most memory; beyond it every k-th sample is stored (metrics see all) (MB)
        """
    @record_budget_mb.setter
    def record_budget_mb(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def record_rate_hz(self) -> int:
        """
        the record's rate, a divisor of the physics' (Hz)
        """
    @record_rate_hz.setter
    def record_rate_hz(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def recorded_vehicles(self) -> tuple:
        """
        the vehicles recorded, increasing; none: every vehicle
        """
    @recorded_vehicles.setter
    def recorded_vehicles(self, arg1: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex]) -> None:
        ...
    @property
    def safety(self) -> SafetyParameters:
        """
        the barrier filter
        """
    @safety.setter
    def safety(self, arg0: SafetyParameters) -> None:
        ...
    @property
    def safety_filter(self) -> str:
        """
        after the controller, in the same slot
        """
    @safety_filter.setter
    def safety_filter(self, arg1: str) -> None:
        ...
    @property
    def seed(self) -> int:
        """
        of every random draw (sensors, wind, network)
        """
    @seed.setter
    def seed(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def sensors(self) -> SensorNoiseParameters:
        """
        the sensors' noise
        """
    @sensors.setter
    def sensors(self, arg0: SensorNoiseParameters) -> None:
        ...
    @property
    def shared_library(self) -> SharedLibraryParameters:
        """
        a controller library of your own (pigeon/controller_plugin.h)
        """
    @shared_library.setter
    def shared_library(self, arg0: SharedLibraryParameters) -> None:
        ...
    @property
    def threads(self) -> int:
        """
        of the lockstep step; the result is the same for any
        """
    @threads.setter
    def threads(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def vehicle(self) -> QuadrotorParameters:
        """
        the quadrotor
        """
    @vehicle.setter
    def vehicle(self, arg0: QuadrotorParameters) -> None:
        ...
    @property
    def vehicle_count(self) -> int:
        """
        how many vehicles fly
        """
    @vehicle_count.setter
    def vehicle_count(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def vehicle_faults(self) -> tuple:
        """
        vehicles that stop cooperating during the flight (lockstep simulator only)
        """
    @vehicle_faults.setter
    def vehicle_faults(self, arg1: collections.abc.Sequence[VehicleFault]) -> None:
        ...
    @property
    def vehicle_model(self) -> str:
        """
        what flies in the lockstep simulator: the quadrotor, or a point mass following U exactly (needs the estimator none; launch flies quadrotors)
        """
    @vehicle_model.setter
    def vehicle_model(self, arg1: str) -> None:
        ...
    @property
    def wind(self) -> WindParameters:
        """
        the wind
        """
    @wind.setter
    def wind(self, arg0: WindParameters) -> None:
        ...
class FormationDescription:
    """
    c(t): offsets about a moving, optionally rotating centre.
    """
    __hash__: typing.ClassVar[None] = None
    def __eq__(self, arg0: FormationDescription) -> bool:
        ...
    def __init__(self, **kwargs) -> None:
        """
        Any field by name; the others keep their defaults.
        """
    def __repr__(self) -> str:
        ...
    def differences(self, other: FormationDescription) -> list[str]:
        """
        The paths of the fields whose bits differ from other's.
        """
    def validate(self) -> str:
        """
        '' when valid, else 'field: value: expected ...'.
        """
    @property
    def centre_start(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        the centre until it moves (m)
        """
    @centre_start.setter
    def centre_start(self, arg1: typing.Any) -> None:
        ...
    @property
    def centre_start_time(self) -> float:
        """
        when the centre starts moving (s)
        """
    @centre_start_time.setter
    def centre_start_time(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def centre_velocity(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        the centre's velocity once moving (m/s)
        """
    @centre_velocity.setter
    def centre_velocity(self, arg1: typing.Any) -> None:
        ...
    @property
    def offsets(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        one per vehicle about the centre, at time 0 (m)
        """
    @offsets.setter
    def offsets(self, arg1: typing.Any) -> None:
        ...
    @property
    def rotation_rate(self) -> float:
        """
        of the offsets about +z (rad/s)
        """
    @rotation_rate.setter
    def rotation_rate(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class ObstacleDescription:
    """
    One obstacle: shape, size and motion.
    """
    __hash__: typing.ClassVar[None] = None
    def __eq__(self, arg0: ObstacleDescription) -> bool:
        ...
    def __init__(self, **kwargs) -> None:
        """
        Any field by name; the others keep their defaults.
        """
    def __repr__(self) -> str:
        ...
    def differences(self, other: ObstacleDescription) -> list[str]:
        """
        The paths of the fields whose bits differ from other's.
        """
    def validate(self) -> str:
        """
        '' when valid, else 'field: value: expected ...'.
        """
    @property
    def centre(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        position at time 0 (a cylinder's z is ignored) (m)
        """
    @centre.setter
    def centre(self, arg1: typing.Any) -> None:
        ...
    @property
    def half_extents(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        of an axis-aligned box (m)
        """
    @half_extents.setter
    def half_extents(self, arg1: typing.Any) -> None:
        ...
    @property
    def height(self) -> float:
        """
        of a cylinder (m)
        """
    @height.setter
    def height(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def is_quadrotor(self) -> bool:
        """
        a parked or scripted quadrotor: a sphere
        """
    @is_quadrotor.setter
    def is_quadrotor(self, arg0: bool) -> None:
        ...
    @property
    def motion(self) -> str:
        """
        how it moves (the scenario: velocity or waypoints given)
        """
    @motion.setter
    def motion(self, arg1: str) -> None:
        ...
    @property
    def radius(self) -> float:
        """
        of a cylinder or sphere (m)
        """
    @radius.setter
    def radius(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def shape(self) -> str:
        """
        a vertical cylinder on the ground, or in the air
        """
    @shape.setter
    def shape(self, arg1: str) -> None:
        ...
    @property
    def start_time(self) -> float:
        """
        motion begins here (s)
        """
    @start_time.setter
    def start_time(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def velocity(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        of constant-velocity motion (m/s)
        """
    @velocity.setter
    def velocity(self, arg1: typing.Any) -> None:
        ...
    @property
    def waypoint_loop(self) -> bool:
        """
        from the first waypoint again after the last
        """
    @waypoint_loop.setter
    def waypoint_loop(self, arg0: bool) -> None:
        ...
    @property
    def waypoint_speed(self) -> float:
        """
        along the waypoints (m/s)
        """
    @waypoint_speed.setter
    def waypoint_speed(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def waypoints(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        the path of waypoint motion; the first is the start (m)
        """
    @waypoints.setter
    def waypoints(self, arg1: typing.Any) -> None:
        ...
class LawParameters:
    """
    The paper's law (4)-(10), named as in the paper; defaults its values.
    """
    __hash__: typing.ClassVar[None] = None
    def __eq__(self, arg0: LawParameters) -> bool:
        ...
    def __init__(self, **kwargs) -> None:
        """
        Any field by name; the others keep their defaults.
        """
    def __repr__(self) -> str:
        ...
    def differences(self, other: LawParameters) -> list[str]:
        """
        The paths of the fields whose bits differ from other's.
        """
    def validate(self) -> str:
        """
        '' when valid, else 'field: value: expected ...'.
        """
    @property
    def R_c(self) -> float:
        """
        (5) distance below which two vehicles repel (m)
        """
    @R_c.setter
    def R_c(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def R_o(self) -> float:
        """
        (8) trigger distance (not given in the paper), measured as avoidance_range_from says (m)
        """
    @R_o.setter
    def R_o(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def R_p(self) -> float:
        """
        (6) range of the sector field of view, measured as perception_range_from says (m)
        """
    @R_p.setter
    def R_p(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def a_max(self) -> float:
        """
        (10) acceleration limit (m/s^2)
        """
    @a_max.setter
    def a_max(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def along_track_behind(self) -> str:
        """
        (9)'s along-track term once the obstacle is behind: off, or sign(p_o,y) literally, reversed
        """
    @along_track_behind.setter
    def along_track_behind(self, arg1: str) -> None:
        ...
    @property
    def along_track_magnitude(self) -> str:
        """
        (9)'s along-track magnitude: |k_y_v| (rho - e_f)+, or the constant |k_y_v|
        """
    @along_track_magnitude.setter
    def along_track_magnitude(self, arg1: str) -> None:
        ...
    @property
    def along_track_sense(self) -> str:
        """
        (9)'s along-track sense: brake while the obstacle is ahead, or push along the flight
        """
    @along_track_sense.setter
    def along_track_sense(self, arg1: str) -> None:
        ...
    @property
    def avoidance_range_from(self) -> str:
        """
        R_o of (8)-(9) measured from the obstacle's surface, or from its centre as (8) writes it
        """
    @avoidance_range_from.setter
    def avoidance_range_from(self, arg1: str) -> None:
        ...
    @property
    def blocking_side_rule(self) -> str:
        """
        the side a blocked vehicle passes on: the wider gap (kept while engaged), or its own
        """
    @blocking_side_rule.setter
    def blocking_side_rule(self, arg1: str) -> None:
        ...
    @property
    def collision_neighbours(self) -> str:
        """
        (5) acts between every vehicle heard, or the topology's neighbours only (Remark 3)
        """
    @collision_neighbours.setter
    def collision_neighbours(self, arg1: str) -> None:
        ...
    @property
    def command_time_constant(self) -> float:
        """
        extension, not the paper's (0: off): U through a first-order filter of this time constant (s)
        """
    @command_time_constant.setter
    def command_time_constant(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def flight_direction_min_speed(self) -> float:
        """
        a reference or own velocity this slow does not set the flight direction (m/s)
        """
    @flight_direction_min_speed.setter
    def flight_direction_min_speed(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def flight_direction_source(self) -> str:
        """
        the flight direction of (6)-(9): the reference's velocity first, or the vehicle's own
        """
    @flight_direction_source.setter
    def flight_direction_source(self, arg1: str) -> None:
        ...
    @property
    def k1c(self) -> float:
        """
        (5) stiffness of the repulsion (1/s^2)
        """
    @k1c.setter
    def k1c(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def k1d(self) -> float:
        """
        (10) weight of the formation term
        """
    @k1d.setter
    def k1d(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def k1o(self) -> float:
        """
        (7) gain on the position-effect vector (1/s^2)
        """
    @k1o.setter
    def k1o(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def k1p(self) -> float:
        """
        (4) K1 on the position error (negative feedback) (1/s^2)
        """
    @k1p.setter
    def k1p(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def k1v(self) -> float:
        """
        (4) K1 on the velocity error (negative feedback) (1/s)
        """
    @k1v.setter
    def k1v(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def k2c(self) -> float:
        """
        (5) damping of the closing speed (1/s)
        """
    @k2c.setter
    def k2c(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def k2d(self) -> float:
        """
        (10) weight of the collision term
        """
    @k2d.setter
    def k2d(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def k2o(self) -> float:
        """
        (7) braking on the vehicle's own velocity (1/s)
        """
    @k2o.setter
    def k2o(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def k2p(self) -> float:
        """
        (4) K2, consensus on the neighbours' position errors (1/s^2)
        """
    @k2p.setter
    def k2p(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def k2v(self) -> float:
        """
        (4) K2, consensus on the neighbours' velocity errors (1/s)
        """
    @k2v.setter
    def k2v(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def k3d(self) -> float:
        """
        (10) weight of the obstacle term
        """
    @k3d.setter
    def k3d(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def k_x_v(self) -> float:
        """
        (8)-(9) lateral steering strength (1/m)
        """
    @k_x_v.setter
    def k_x_v(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def k_y_v(self) -> float:
        """
        (8)-(9) along-track steering strength (the paper's sign: flying along -Y) (1/m)
        """
    @k_y_v.setter
    def k_y_v(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def lag_compensation(self) -> float:
        """
        extension, not the paper's (0: off): the law acts on its state and slot this far ahead (s)
        """
    @lag_compensation.setter
    def lag_compensation(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def lateral_offset_scale(self) -> str:
        """
        (9)'s lateral offset: |e_l| as a distance, or the literal p_o,x = |p_xi - o_xk| k_x_v
        """
    @lateral_offset_scale.setter
    def lateral_offset_scale(self, arg1: str) -> None:
        ...
    @property
    def obstacle_memory(self) -> str:
        """
        (6)-(9) act on obstacles seen and kept while within R_o, or only those in the sector now
        """
    @obstacle_memory.setter
    def obstacle_memory(self, arg1: str) -> None:
        ...
    @property
    def pass_half_width(self) -> float:
        """
        a vehicle laterally nearer than radius + this passes on the wider gap's side (m)
        """
    @pass_half_width.setter
    def pass_half_width(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def perception_range_from(self) -> str:
        """
        R_p of (6) measured from the obstacle's surface, or from its centre as (6) writes it
        """
    @perception_range_from.setter
    def perception_range_from(self, arg1: str) -> None:
        ...
    @property
    def theta_p(self) -> float:
        """
        (6) half-angle of the field of view either side of the flight direction (rad)
        """
    @theta_p.setter
    def theta_p(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def v_max(self) -> float:
        """
        (10) speed limit (m/s)
        """
    @v_max.setter
    def v_max(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class ArtificialPotentialFieldParameters:
    """
    The modified artificial potential field baseline (docs/experiments.md).
    """
    __hash__: typing.ClassVar[None] = None
    def __eq__(self, arg0: ArtificialPotentialFieldParameters) -> bool:
        ...
    def __init__(self, **kwargs) -> None:
        """
        Any field by name; the others keep their defaults.
        """
    def __repr__(self) -> str:
        ...
    def differences(self, other: ArtificialPotentialFieldParameters) -> list[str]:
        """
        The paths of the fields whose bits differ from other's.
        """
    def validate(self) -> str:
        """
        '' when valid, else 'field: value: expected ...'.
        """
    @property
    def a_max(self) -> float:
        """
        acceleration limit, as the paper's (10) (m/s^2)
        """
    @a_max.setter
    def a_max(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def attractive_gain(self) -> float:
        """
        attraction to the slot: quadratic within conic_distance, conic beyond (1/s^2)
        """
    @attractive_gain.setter
    def attractive_gain(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def conic_distance(self) -> float:
        """
        where the attraction turns conic (m)
        """
    @conic_distance.setter
    def conic_distance(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def damping_gain(self) -> float:
        """
        damping of v - vc (1/s)
        """
    @damping_gain.setter
    def damping_gain(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def neighbour_gain(self) -> float:
        """
        FIRAS repulsion from neighbours (m^3/s^2)
        """
    @neighbour_gain.setter
    def neighbour_gain(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def neighbour_influence(self) -> float:
        """
        centre distance below which a neighbour repels (above two vehicle radii) (m)
        """
    @neighbour_influence.setter
    def neighbour_influence(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def obstacle_gain(self) -> float:
        """
        FIRAS repulsion from obstacles (m^3/s^2)
        """
    @obstacle_gain.setter
    def obstacle_gain(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def obstacle_influence(self) -> float:
        """
        clearance below which an obstacle repels (m)
        """
    @obstacle_influence.setter
    def obstacle_influence(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def rotational_ratio(self) -> float:
        """
        the tangential component relative to the repulsion
        """
    @rotational_ratio.setter
    def rotational_ratio(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def v_max(self) -> float:
        """
        speed limit, as the paper's (10) (m/s)
        """
    @v_max.setter
    def v_max(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def vehicle_radius(self) -> float:
        """
        subtracted from neighbour distances (m)
        """
    @vehicle_radius.setter
    def vehicle_radius(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class ModelPredictiveParameters:
    """
    The nonlinear model predictive baseline (docs/experiments.md).
    """
    __hash__: typing.ClassVar[None] = None
    def __eq__(self, arg0: ModelPredictiveParameters) -> bool:
        ...
    def __init__(self, **kwargs) -> None:
        """
        Any field by name; the others keep their defaults.
        """
    def __repr__(self) -> str:
        ...
    def differences(self, other: ModelPredictiveParameters) -> list[str]:
        """
        The paths of the fields whose bits differ from other's.
        """
    def validate(self) -> str:
        """
        '' when valid, else 'field: value: expected ...'.
        """
    @property
    def a_max(self) -> float:
        """
        acceleration limit (m/s^2)
        """
    @a_max.setter
    def a_max(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def acceleration_rate_weight(self) -> float:
        """
        on |a_k - a_k-1|^2
        """
    @acceleration_rate_weight.setter
    def acceleration_rate_weight(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def acceleration_weight(self) -> float:
        """
        on |a_k|^2 (positive: each quadratic program strictly convex)
        """
    @acceleration_weight.setter
    def acceleration_weight(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def horizon_steps(self) -> int:
        """
        prediction steps N
        """
    @horizon_steps.setter
    def horizon_steps(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def iterations(self) -> int:
        """
        Gauss-Newton iterations per call
        """
    @iterations.setter
    def iterations(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def limit_weight(self) -> float:
        """
        soft speed and acceleration limits
        """
    @limit_weight.setter
    def limit_weight(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def neighbour_report_distance(self) -> float:
        """
        telemetry: distance within which a neighbour counts as avoided (m)
        """
    @neighbour_report_distance.setter
    def neighbour_report_distance(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def neighbour_safe_distance(self) -> float:
        """
        centre distance kept from neighbours (m)
        """
    @neighbour_safe_distance.setter
    def neighbour_safe_distance(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def neighbour_weight(self) -> float:
        """
        soft neighbour constraint
        """
    @neighbour_weight.setter
    def neighbour_weight(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def obstacle_margin(self) -> float:
        """
        kept beyond obstacle and vehicle radii (m)
        """
    @obstacle_margin.setter
    def obstacle_margin(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def obstacle_report_distance(self) -> float:
        """
        telemetry: clearance within which an obstacle counts as avoided (m)
        """
    @obstacle_report_distance.setter
    def obstacle_report_distance(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def obstacle_weight(self) -> float:
        """
        soft obstacle constraint (1/m^4)
        """
    @obstacle_weight.setter
    def obstacle_weight(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def position_weight(self) -> float:
        """
        on |p_k - pc_k|^2 (1/m^2)
        """
    @position_weight.setter
    def position_weight(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def prediction_step(self) -> float:
        """
        length of one prediction step (s)
        """
    @prediction_step.setter
    def prediction_step(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def sensing_range(self) -> float:
        """
        obstacles and neighbours farther are ignored (m)
        """
    @sensing_range.setter
    def sensing_range(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def v_max(self) -> float:
        """
        speed limit (m/s)
        """
    @v_max.setter
    def v_max(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def vehicle_radius(self) -> float:
        """
        the vehicle's radius (m)
        """
    @vehicle_radius.setter
    def vehicle_radius(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def velocity_weight(self) -> float:
        """
        on |v_k - vc_k|^2
        """
    @velocity_weight.setter
    def velocity_weight(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class PolicyParameters:
    """
    A policy saved from the learning environment (docs/controllers.md).
    """
    __hash__: typing.ClassVar[None] = None
    def __eq__(self, arg0: PolicyParameters) -> bool:
        ...
    def __init__(self, **kwargs) -> None:
        """
        Any field by name; the others keep their defaults.
        """
    def __repr__(self) -> str:
        ...
    def differences(self, other: PolicyParameters) -> list[str]:
        """
        The paths of the fields whose bits differ from other's.
        """
    def validate(self) -> str:
        """
        '' when valid, else 'field: value: expected ...'.
        """
    @property
    def a_max(self) -> float:
        """
        U's limit after the action, as the paper's (10) (m/s^2)
        """
    @a_max.setter
    def a_max(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def action(self) -> str:
        """
        what the policy's output is: U itself, or a residual on the paper's law's U
        """
    @action.setter
    def action(self, arg1: str) -> None:
        ...
    @property
    def action_axes(self) -> str:
        """
        the axes the policy commands (horizontal: z from the paper's law)
        """
    @action_axes.setter
    def action_axes(self, arg1: str) -> None:
        ...
    @property
    def action_bound(self) -> float:
        """
        the output's limit per axis (bound * tanh) (m/s^2)
        """
    @action_bound.setter
    def action_bound(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def hidden_units(self) -> int:
        """
        tanh units of the hidden layer (0: none)
        """
    @hidden_units.setter
    def hidden_units(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def observed_neighbours(self) -> int:
        """
        the nearest neighbours in the observation
        """
    @observed_neighbours.setter
    def observed_neighbours(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def observed_obstacles(self) -> int:
        """
        the nearest obstacles in the observation
        """
    @observed_obstacles.setter
    def observed_obstacles(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def sensing_range(self) -> float:
        """
        obstacles observed within this distance of their surface (m)
        """
    @sensing_range.setter
    def sensing_range(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def weights(self) -> tuple:
        """
        each layer's weights (outputs x inputs, row-major) then biases, layer by layer; none: all zero
        """
    @weights.setter
    def weights(self, arg1: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex]) -> None:
        ...
class SharedLibraryParameters:
    """
    A controller of your own built as a shared library against pigeon/controller_plugin.h.
    """
    __hash__: typing.ClassVar[None] = None
    def __eq__(self, arg0: SharedLibraryParameters) -> bool:
        ...
    def __init__(self, **kwargs) -> None:
        """
        Any field by name; the others keep their defaults.
        """
    def __repr__(self) -> str:
        ...
    def differences(self, other: SharedLibraryParameters) -> list[str]:
        """
        The paths of the fields whose bits differ from other's.
        """
    def validate(self) -> str:
        """
        '' when valid, else 'field: value: expected ...'.
        """
    @property
    def library(self) -> str:
        """
        the path of the controller's shared library
        """
    @library.setter
    def library(self, arg0: str) -> None:
        ...
    @property
    def parameters(self) -> str:
        """
        its parameters: a mapping in the scenario, handed to the library as a JSON object
        """
    @parameters.setter
    def parameters(self, arg0: str) -> None:
        ...
class SafetyParameters:
    """
    The barrier safety filter (docs/safety-filter.md).
    """
    __hash__: typing.ClassVar[None] = None
    def __eq__(self, arg0: SafetyParameters) -> bool:
        ...
    def __init__(self, **kwargs) -> None:
        """
        Any field by name; the others keep their defaults.
        """
    def __repr__(self) -> str:
        ...
    def differences(self, other: SafetyParameters) -> list[str]:
        """
        The paths of the fields whose bits differ from other's.
        """
    def validate(self) -> str:
        """
        '' when valid, else 'field: value: expected ...'.
        """
    @property
    def braking_share(self) -> float:
        """
        share of a_max the barrier counts on for braking, per vehicle
        """
    @braking_share.setter
    def braking_share(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def clearance(self) -> float:
        """
        kept from a vehicle's centre to an obstacle's surface (m)
        """
    @clearance.setter
    def clearance(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def gamma(self) -> float:
        """
        class-K gain of dh/dt >= -gamma h (1/s)
        """
    @gamma.setter
    def gamma(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def law_period(self) -> float:
        """
        the slot the filter runs in (s)
        """
    @law_period.setter
    def law_period(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_acceleration(self) -> float:
        """
        the box |u_k| <= a_max the output keeps (default: the controller's a_max) (m/s^2)
        """
    @max_acceleration.setter
    def max_acceleration(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def range(self) -> float:
        """
        neighbours and obstacle surfaces farther away are ignored (m)
        """
    @range.setter
    def range(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def separation(self) -> float:
        """
        kept between two vehicles, centre to centre (m)
        """
    @separation.setter
    def separation(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def silence_risk(self) -> float:
        """
        chance per report that a neighbour is silent longer than its margin counts on (at its link's loss)
        """
    @silence_risk.setter
    def silence_risk(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def silence_timeout(self) -> float:
        """
        silent this long past its next report, a neighbour is no longer counted on: avoided whole (s)
        """
    @silence_timeout.setter
    def silence_timeout(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def slack_penalty(self) -> float:
        """
        cost per m/s^2 of violating a relaxed barrier row
        """
    @slack_penalty.setter
    def slack_penalty(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def tracking_lag(self) -> float:
        """
        the cascade's lag behind U (63 % of a step) (s)
        """
    @tracking_lag.setter
    def tracking_lag(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class VehicleFault:
    """
    A vehicle that stops cooperating with the others' safety filters.
    """
    __hash__: typing.ClassVar[None] = None
    def __eq__(self, arg0: VehicleFault) -> bool:
        ...
    def __init__(self, **kwargs) -> None:
        """
        Any field by name; the others keep their defaults.
        """
    def __repr__(self) -> str:
        ...
    def differences(self, other: VehicleFault) -> list[str]:
        """
        The paths of the fields whose bits differ from other's.
        """
    def validate(self) -> str:
        """
        '' when valid, else 'field: value: expected ...'.
        """
    @property
    def kind(self) -> str:
        """
        its filter switched off (its controller alone), or frozen where braking stops it, avoiding no one
        """
    @kind.setter
    def kind(self, arg1: str) -> None:
        ...
    @property
    def reported(self) -> bool:
        """
        its messages say so (false: they still claim it filters, as a silent failure would)
        """
    @reported.setter
    def reported(self, arg0: bool) -> None:
        ...
    @property
    def start_time(self) -> float:
        """
        the fault begins here (s)
        """
    @start_time.setter
    def start_time(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def vehicle(self) -> int:
        """
        the vehicle's id (at most one fault per vehicle)
        """
    @vehicle.setter
    def vehicle(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
class QuadrotorParameters:
    """
    One quadrotor; defaults the paper's 1.45 kg, 350 mm vehicle.
    """
    __hash__: typing.ClassVar[None] = None
    def __eq__(self, arg0: QuadrotorParameters) -> bool:
        ...
    def __init__(self, **kwargs) -> None:
        """
        Any field by name; the others keep their defaults.
        """
    def __repr__(self) -> str:
        ...
    def arm_length(self) -> float:
        """
        m, centre to motor
        """
    def differences(self, other: QuadrotorParameters) -> list[str]:
        """
        The paths of the fields whose bits differ from other's.
        """
    def max_motor_thrust(self) -> float:
        """
        N per motor
        """
    def validate(self) -> str:
        """
        '' when valid, else 'field: value: expected ...'.
        """
    @property
    def body_radius(self) -> float:
        """
        the body with propellers, for collision metrics (m)
        """
    @body_radius.setter
    def body_radius(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def drag_torque_coefficient(self) -> float:
        """
        yaw torque = k_m w^2 (N m/(rad/s)^2)
        """
    @drag_torque_coefficient.setter
    def drag_torque_coefficient(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def inertia(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        diagonal of J (kg m^2)
        """
    @inertia.setter
    def inertia(self, arg1: typing.Any) -> None:
        ...
    @property
    def linear_drag(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        on the air-relative velocity (N/(m/s))
        """
    @linear_drag.setter
    def linear_drag(self, arg1: typing.Any) -> None:
        ...
    @property
    def mass(self) -> float:
        """
        mass (kg)
        """
    @mass.setter
    def mass(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_motor_speed(self) -> float:
        """
        fastest motor speed (above min_motor_speed, enough to lift the vehicle) (rad/s)
        """
    @max_motor_speed.setter
    def max_motor_speed(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def min_motor_speed(self) -> float:
        """
        slowest motor speed (rad/s)
        """
    @min_motor_speed.setter
    def min_motor_speed(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def motor_time_constant(self) -> float:
        """
        first-order lag of motor speed (s)
        """
    @motor_time_constant.setter
    def motor_time_constant(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def thrust_coefficient(self) -> float:
        """
        thrust = k_f w^2 (N/(rad/s)^2)
        """
    @thrust_coefficient.setter
    def thrust_coefficient(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def wheelbase(self) -> float:
        """
        motor to motor across the diagonal (m)
        """
    @wheelbase.setter
    def wheelbase(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class CascadeParameters:
    """
    The cascade below the law: attitude and rate loops, (11), estimator.
    """
    __hash__: typing.ClassVar[None] = None
    def __eq__(self, arg0: CascadeParameters) -> bool:
        ...
    def __init__(self, **kwargs) -> None:
        """
        Any field by name; the others keep their defaults.
        """
    def __repr__(self) -> str:
        ...
    def differences(self, other: CascadeParameters) -> list[str]:
        """
        The paths of the fields whose bits differ from other's.
        """
    def validate(self) -> str:
        """
        '' when valid, else 'field: value: expected ...'.
        """
    @property
    def attitude(self) -> AttitudeControllerParameters:
        """
        the 50 Hz attitude loop
        """
    @attitude.setter
    def attitude(self, arg0: AttitudeControllerParameters) -> None:
        ...
    @property
    def estimator(self) -> StateEstimatorParameters:
        """
        the onboard state estimate
        """
    @estimator.setter
    def estimator(self, arg0: StateEstimatorParameters) -> None:
        ...
    @property
    def max_tilt(self) -> float:
        """
        (11) bound of roll and pitch (rad)
        """
    @max_tilt.setter
    def max_tilt(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def rate(self) -> RateControllerParameters:
        """
        the 250 Hz body-rate loop
        """
    @rate.setter
    def rate(self, arg0: RateControllerParameters) -> None:
        ...
class AttitudeControllerParameters:
    """
    Gains of the 50 Hz attitude loop.
    """
    __hash__: typing.ClassVar[None] = None
    def __eq__(self, arg0: AttitudeControllerParameters) -> bool:
        ...
    def __init__(self, **kwargs) -> None:
        """
        Any field by name; the others keep their defaults.
        """
    def __repr__(self) -> str:
        ...
    def differences(self, other: AttitudeControllerParameters) -> list[str]:
        """
        The paths of the fields whose bits differ from other's.
        """
    def validate(self) -> str:
        """
        '' when valid, else 'field: value: expected ...'.
        """
    @property
    def integral(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        integral of the angle error (1/s^2)
        """
    @integral.setter
    def integral(self, arg1: typing.Any) -> None:
        ...
    @property
    def integrator_limit(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        bound of the integral term (rad/s)
        """
    @integrator_limit.setter
    def integrator_limit(self, arg1: typing.Any) -> None:
        ...
    @property
    def max_rate(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        rate setpoint limit (rad/s)
        """
    @max_rate.setter
    def max_rate(self, arg1: typing.Any) -> None:
        ...
    @property
    def proportional(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        angle error to rate setpoint (1/s)
        """
    @proportional.setter
    def proportional(self, arg1: typing.Any) -> None:
        ...
class RateControllerParameters:
    """
    Gains of the 250 Hz body-rate loop.
    """
    __hash__: typing.ClassVar[None] = None
    def __eq__(self, arg0: RateControllerParameters) -> bool:
        ...
    def __init__(self, **kwargs) -> None:
        """
        Any field by name; the others keep their defaults.
        """
    def __repr__(self) -> str:
        ...
    def differences(self, other: RateControllerParameters) -> list[str]:
        """
        The paths of the fields whose bits differ from other's.
        """
    def validate(self) -> str:
        """
        '' when valid, else 'field: value: expected ...'.
        """
    @property
    def derivative(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        on the measured rate's change (N m/(rad/s^2))
        """
    @derivative.setter
    def derivative(self, arg1: typing.Any) -> None:
        ...
    @property
    def integral(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        integral of the rate error (N m/rad)
        """
    @integral.setter
    def integral(self, arg1: typing.Any) -> None:
        ...
    @property
    def integrator_limit(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        bound of the integral term (N m)
        """
    @integrator_limit.setter
    def integrator_limit(self, arg1: typing.Any) -> None:
        ...
    @property
    def proportional(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        rate error to torque (N m/(rad/s))
        """
    @proportional.setter
    def proportional(self, arg1: typing.Any) -> None:
        ...
class StateEstimatorParameters:
    """
    The onboard Kalman filter of position and velocity.
    """
    __hash__: typing.ClassVar[None] = None
    def __eq__(self, arg0: StateEstimatorParameters) -> bool:
        ...
    def __init__(self, **kwargs) -> None:
        """
        Any field by name; the others keep their defaults.
        """
    def __repr__(self) -> str:
        ...
    def differences(self, other: StateEstimatorParameters) -> list[str]:
        """
        The paths of the fields whose bits differ from other's.
        """
    def validate(self) -> str:
        """
        '' when valid, else 'field: value: expected ...'.
        """
    @property
    def acceleration_stddev(self) -> float:
        """
        what the prediction misses (wind, motor lag), white (m/s^2)
        """
    @acceleration_stddev.setter
    def acceleration_stddev(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def kind(self) -> str:
        """
        what the law flies on: the filter, or the raw samples
        """
    @kind.setter
    def kind(self, arg1: str) -> None:
        ...
    @property
    def position_stddev(self) -> float:
        """
        of one position measurement (default: the sensors') (m)
        """
    @position_stddev.setter
    def position_stddev(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def velocity_stddev(self) -> float:
        """
        of one velocity measurement (default: the sensors') (m/s)
        """
    @velocity_stddev.setter
    def velocity_stddev(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class SensorNoiseParameters:
    """
    Standard deviations of the sensors' noise.
    """
    __hash__: typing.ClassVar[None] = None
    def __eq__(self, arg0: SensorNoiseParameters) -> bool:
        ...
    def __init__(self, **kwargs) -> None:
        """
        Any field by name; the others keep their defaults.
        """
    def __repr__(self) -> str:
        ...
    def differences(self, other: SensorNoiseParameters) -> list[str]:
        """
        The paths of the fields whose bits differ from other's.
        """
    def validate(self) -> str:
        """
        '' when valid, else 'field: value: expected ...'.
        """
    @property
    def attitude_stddev(self) -> float:
        """
        IMU-like attitude, per angle (rad)
        """
    @attitude_stddev.setter
    def attitude_stddev(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def enabled(self) -> bool:
        """
        false: the controllers get the true state
        """
    @enabled.setter
    def enabled(self, arg0: bool) -> None:
        ...
    @property
    def position_stddev(self) -> float:
        """
        RTK-like position, per axis (m)
        """
    @position_stddev.setter
    def position_stddev(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def rate_bias_random_walk(self) -> float:
        """
        random walk of the gyro bias (rad/s/sqrt(s))
        """
    @rate_bias_random_walk.setter
    def rate_bias_random_walk(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def rate_stddev(self) -> float:
        """
        IMU-like body rates, per axis (rad/s)
        """
    @rate_stddev.setter
    def rate_stddev(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def velocity_stddev(self) -> float:
        """
        RTK-like velocity, per axis (m/s)
        """
    @velocity_stddev.setter
    def velocity_stddev(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class WindParameters:
    """
    Steady wind plus Gauss-Markov gusts.
    """
    __hash__: typing.ClassVar[None] = None
    def __eq__(self, arg0: WindParameters) -> bool:
        ...
    def __init__(self, **kwargs) -> None:
        """
        Any field by name; the others keep their defaults.
        """
    def __repr__(self) -> str:
        ...
    def differences(self, other: WindParameters) -> list[str]:
        """
        The paths of the fields whose bits differ from other's.
        """
    def validate(self) -> str:
        """
        '' when valid, else 'field: value: expected ...'.
        """
    @property
    def gust_stddev(self) -> float:
        """
        stationary deviation of each axis's gusts (m/s)
        """
    @gust_stddev.setter
    def gust_stddev(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def gust_time_constant(self) -> float:
        """
        correlation time of the gusts (s)
        """
    @gust_time_constant.setter
    def gust_time_constant(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def steady(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        the steady wind (m/s)
        """
    @steady.setter
    def steady(self, arg1: typing.Any) -> None:
        ...
class NetworkParameters:
    """
    The lockstep simulator's WLAN: delay, i.i.d. and burst loss, range.
    """
    __hash__: typing.ClassVar[None] = None
    def __eq__(self, arg0: NetworkParameters) -> bool:
        ...
    def __init__(self, **kwargs) -> None:
        """
        Any field by name; the others keep their defaults.
        """
    def __repr__(self) -> str:
        ...
    def differences(self, other: NetworkParameters) -> list[str]:
        """
        The paths of the fields whose bits differ from other's.
        """
    def validate(self) -> str:
        """
        '' when valid, else 'field: value: expected ...'.
        """
    @property
    def burst_enter_probability(self) -> float:
        """
        per message, a link's good -> bad (Gilbert-Elliott)
        """
    @burst_enter_probability.setter
    def burst_enter_probability(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def burst_exit_probability(self) -> float:
        """
        per message, a link's bad -> good
        """
    @burst_exit_probability.setter
    def burst_exit_probability(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def burst_loss_probability(self) -> float:
        """
        loss probability while a link is bad
        """
    @burst_loss_probability.setter
    def burst_loss_probability(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def jitter(self) -> float:
        """
        standard deviation of the delay (never below 0) (s)
        """
    @jitter.setter
    def jitter(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def latency(self) -> float:
        """
        mean one-way delay (s)
        """
    @latency.setter
    def latency(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def loss_probability(self) -> float:
        """
        i.i.d. loss per message and link
        """
    @loss_probability.setter
    def loss_probability(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def range(self) -> float:
        """
        beyond it nothing arrives (null: unlimited) (m)
        """
    @range.setter
    def range(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class KinematicState:
    """
    Position (m) and velocity (m/s) of one vehicle, inertial frame.
    """
    @typing.overload
    def __init__(self) -> None:
        ...
    @typing.overload
    def __init__(self, position: typing.Any, velocity: typing.Any) -> None:
        ...
    @property
    def position(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        m, inertial frame
        """
    @position.setter
    def position(self, arg1: typing.Any) -> None:
        ...
    @property
    def velocity(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        m/s, inertial frame
        """
    @velocity.setter
    def velocity(self, arg1: typing.Any) -> None:
        ...
class NeighbourInput:
    """
    What vehicle i knows of neighbour j for one law step: its state and its formation reference.
    """
    @typing.overload
    def __init__(self) -> None:
        ...
    @typing.overload
    def __init__(self, state: KinematicState, formation_reference: KinematicState, is_consensus_neighbour: bool = True, is_fresh: bool = True) -> None:
        ...
    @property
    def formation_reference(self) -> KinematicState:
        """
        c_j: the neighbour's desired state
        """
    @formation_reference.setter
    def formation_reference(self, arg0: KinematicState) -> None:
        ...
    @property
    def is_consensus_neighbour(self) -> bool:
        """
        w_ij = 1: i hears j in the communication graph
        """
    @is_consensus_neighbour.setter
    def is_consensus_neighbour(self, arg0: bool) -> None:
        ...
    @property
    def is_fresh(self) -> bool:
        """
        stale neighbours leave the consensus sum, still avoided
        """
    @is_fresh.setter
    def is_fresh(self, arg0: bool) -> None:
        ...
    @property
    def state(self) -> KinematicState:
        """
        as last heard (or extrapolated), m and m/s
        """
    @state.setter
    def state(self, arg0: KinematicState) -> None:
        ...
class ObstacleInput:
    """
    An obstacle as the law sees it: id, centre (m), horizontal radius (m), velocity (m/s).
    """
    @typing.overload
    def __init__(self) -> None:
        ...
    @typing.overload
    def __init__(self, id: typing.SupportsInt | typing.SupportsIndex, centre: typing.Any, radius: typing.SupportsFloat | typing.SupportsIndex, velocity: typing.Any = None) -> None:
        ...
    @property
    def centre(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        m; only x, y are used
        """
    @centre.setter
    def centre(self, arg1: typing.Any) -> None:
        ...
    @property
    def id(self) -> int:
        """
        stable across calls, 0 <= id < kMaxTrackedObstacles
        """
    @id.setter
    def id(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def radius(self) -> float:
        """
        m, horizontal radius of the obstacle's body
        """
    @radius.setter
    def radius(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def velocity(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        m/s
        """
    @velocity.setter
    def velocity(self, arg1: typing.Any) -> None:
        ...
class LawOutput:
    """
    One law step's command U_i (m/s^2), its three terms and its telemetry.
    """
    def __init__(self) -> None:
        ...
    @property
    def acceleration(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        U_i after saturation, m/s^2
        """
    @acceleration.setter
    def acceleration(self, arg1: typing.Any) -> None:
        ...
    @property
    def acceleration_limited(self) -> bool:
        """
        True when U_i was scaled to a_max this step
        """
    @property
    def collision_active_count(self) -> int:
        """
        neighbours within R_c
        """
    @property
    def collision_term(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        -k2d sum_j u_c_ij of (10), m/s^2
        """
    @collision_term.setter
    def collision_term(self, arg1: typing.Any) -> None:
        ...
    @property
    def detected_obstacle_count(self) -> int:
        """
        in the sector (6) or still engaged
        """
    @property
    def flight_direction(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        horizontal unit vector the field of view (6) and the steering (7)-(9) were taken along
        """
    @property
    def formation_term(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        k1d u_f of (10), m/s^2
        """
    @formation_term.setter
    def formation_term(self, arg1: typing.Any) -> None:
        ...
    @property
    def input_rejected(self) -> bool:
        """
        this call's input was not finite; output is the last valid
        """
    @property
    def obstacle_along_track_term(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        -k3d k1o sum D f_f, along the flight direction
        """
    @obstacle_along_track_term.setter
    def obstacle_along_track_term(self, arg1: typing.Any) -> None:
        ...
    @property
    def obstacle_braking_term(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        -k3d k2o sum v_i, one per acting obstacle
        """
    @obstacle_braking_term.setter
    def obstacle_braking_term(self, arg1: typing.Any) -> None:
        ...
    @property
    def obstacle_lateral_term(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        -k3d k1o sum D f_l, the lateral push
        """
    @obstacle_lateral_term.setter
    def obstacle_lateral_term(self, arg1: typing.Any) -> None:
        ...
    @property
    def obstacle_term(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        -k3d sum_k u_o_ik of (10), m/s^2
        """
    @obstacle_term.setter
    def obstacle_term(self, arg1: typing.Any) -> None:
        ...
    @property
    def speed_limited(self) -> bool:
        """
        True when U_i was scaled to v_max this step
        """
class FormationAvoidanceLaw:
    """
    The paper's distributed law (4)-(10) for one vehicle, with its obstacle memory.
    """
    def __init__(self, parameters: LawParameters = ...) -> None:
        ...
    def reset(self, initial_flight_direction: typing.Any = (1.0, 0.0)) -> None:
        """
        Forgets the obstacle memory and the last command; the flight direction starts as this horizontal vector.
        """
    def update(self, own: KinematicState, own_reference: KinematicState, neighbours: collections.abc.Sequence[NeighbourInput] = [], obstacles: collections.abc.Sequence[ObstacleInput] = [], dt: typing.SupportsFloat | typing.SupportsIndex = 0.05, reference_acceleration: typing.Any = None) -> LawOutput:
        """
        One 20 Hz step of the law (4)-(10) for this vehicle.
        """
    @property
    def parameters(self) -> LawParameters:
        """
        LawParameters (a copy); assigning validates them, ValueError naming the field
        """
    @parameters.setter
    def parameters(self, arg1: LawParameters) -> None:
        ...
    @property
    def rejected_input_count(self) -> int:
        """
        steps whose input was not finite (the last valid command was held)
        """
class QuadrotorState:
    """
    Rigid-body state; attitude is the quaternion [w, x, y, z].
    """
    def __init__(self, **kwargs) -> None:
        """
        Any field by name; the others keep their defaults.
        """
    def __repr__(self) -> str:
        ...
    @property
    def attitude(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        body to inertial, [w, x, y, z]
        """
    @attitude.setter
    def attitude(self, arg1: typing.Any) -> None:
        ...
    @property
    def body_rates(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        rad/s, body frame (p, q, r)
        """
    @body_rates.setter
    def body_rates(self, arg1: typing.Any) -> None:
        ...
    @property
    def motor_speeds(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        rad/s
        """
    @motor_speeds.setter
    def motor_speeds(self, arg1: typing.Any) -> None:
        ...
    @property
    def position(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        m, inertial
        """
    @position.setter
    def position(self, arg1: typing.Any) -> None:
        ...
    @property
    def roll_pitch_yaw(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        ZYX Euler angles (rad) of the attitude
        """
    @property
    def velocity(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        m/s, inertial
        """
    @velocity.setter
    def velocity(self, arg1: typing.Any) -> None:
        ...
class QuadrotorPlant:
    """
    Rigid body of eq. (1)-(3) with four lagged motors, RK4.
    """
    def __init__(self, parameters: QuadrotorParameters = ...) -> None:
        ...
    def hover_motor_speed(self) -> float:
        """
        rad/s
        """
    def reset_to_hover(self, position: typing.Any, yaw: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> None:
        """
        At rest at position (m) with yaw (rad), motors at hover speed.
        """
    def run(self, motor_thrust_commands: typing.Any, wind_velocity: typing.Any = None, dt: typing.SupportsFloat | typing.SupportsIndex = 0.001, steps: typing.SupportsInt | typing.SupportsIndex = 1) -> None:
        """
        steps RK4 steps with constant commands and wind (GIL released).
        """
    def set_state(self, state: QuadrotorState) -> None:
        """
        Sets the state (a QuadrotorState).
        """
    def step(self, motor_thrust_commands: typing.Any, wind_velocity: typing.Any = None, dt: typing.SupportsFloat | typing.SupportsIndex = 0.001) -> None:
        """
        One RK4 step; motor thrust commands in N, wind in m/s.
        """
    @property
    def parameters(self) -> QuadrotorParameters:
        """
        a copy
        """
    @property
    def state(self) -> QuadrotorState:
        """
        a copy; assign to set it
        """
    @state.setter
    def state(self, arg1: QuadrotorState) -> None:
        ...
class MixerOutput:
    """
    Motor thrusts (N) and saturation flags per axis (roll, pitch, yaw).
    """
    def __init__(self, **kwargs) -> None:
        """
        Any field by name; the others keep their defaults.
        """
    def __repr__(self) -> str:
        ...
    @property
    def motor_thrusts(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        N, within [min, max] motor thrust
        """
    @motor_thrusts.setter
    def motor_thrusts(self, arg1: typing.Any) -> None:
        ...
    @property
    def saturated(self) -> bool:
        """
        True when a motor thrust was clipped to its limits
        """
    @saturated.setter
    def saturated(self, arg0: bool) -> None:
        ...
    @property
    def saturated_negative(self) -> tuple:
        """
        (roll, pitch, yaw): the demanded torque could not be met in the negative sense
        """
    @saturated_negative.setter
    def saturated_negative(self, arg1: typing.Any) -> None:
        ...
    @property
    def saturated_positive(self) -> tuple:
        """
        (roll, pitch, yaw): the demanded torque could not be met in the positive sense
        """
    @saturated_positive.setter
    def saturated_positive(self, arg1: typing.Any) -> None:
        ...
class MotorMixer:
    """
    X mixer; motors 0 front-right CCW, 1 rear-left CCW, 2 front-left CW, 3 rear-right CW.
    """
    def __init__(self, parameters: QuadrotorParameters = ...) -> None:
        ...
    def forces(self, motor_thrusts: typing.Any) -> tuple[float, numpy.typing.NDArray[numpy.float64]]:
        """
        (collective thrust N, body torque N m) of four motor thrusts.
        """
    def mix(self, collective_thrust: typing.SupportsFloat | typing.SupportsIndex, body_torque: typing.Any) -> MixerOutput:
        """
        MixerOutput for a collective thrust (N) and a body torque (N m): four motor thrusts (N), clipped
        """
class AttitudeSetpoint:
    """
    Roll, pitch, yaw (rad) and collective thrust (N).
    """
    def __init__(self, **kwargs) -> None:
        """
        Any field by name; the others keep their defaults.
        """
    def __repr__(self) -> str:
        ...
    @property
    def collective_thrust(self) -> float:
        """
        N
        """
    @collective_thrust.setter
    def collective_thrust(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def roll_pitch_yaw(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        rad
        """
    @roll_pitch_yaw.setter
    def roll_pitch_yaw(self, arg1: typing.Any) -> None:
        ...
class AttitudeController:
    """
    A PID loop of the cascade (PX4's shape): set_parameters, reset, update.
    """
    def __init__(self, parameters: AttitudeControllerParameters = ...) -> None:
        ...
    def reset(self) -> None:
        """
        Zeroes the integrator and the derivative's memory.
        """
    def set_parameters(self, parameters: AttitudeControllerParameters) -> None:
        """
        Validates and sets the gains; ValueError naming the field
        """
    def update(self, roll_pitch_yaw_setpoint: typing.Any, roll_pitch_yaw: typing.Any, dt: typing.SupportsFloat | typing.SupportsIndex) -> numpy.typing.NDArray[numpy.float64]:
        """
        Body-rate setpoint (rad/s).
        """
class RateController:
    """
    A PID loop of the cascade (PX4's shape): set_parameters, reset, update.
    """
    def __init__(self, parameters: RateControllerParameters = ...) -> None:
        ...
    def reset(self) -> None:
        """
        Zeroes the integrator and the derivative's memory.
        """
    def set_parameters(self, parameters: RateControllerParameters) -> None:
        """
        Validates and sets the gains; ValueError naming the field
        """
    def set_saturation_status(self, mixer_output: MixerOutput) -> None:
        """
        Tells the loop which axes the mixer saturated (its integrator then stops winding up).
        """
    def update(self, rate_setpoint: typing.Any, body_rates: typing.Any, dt: typing.SupportsFloat | typing.SupportsIndex) -> numpy.typing.NDArray[numpy.float64]:
        """
        Body torque (N m).
        """
class SensorSample:
    """
    What the vehicle measures: RTK kinematics, IMU attitude and rates.
    """
    def __init__(self, **kwargs) -> None:
        """
        Any field by name; the others keep their defaults.
        """
    def __repr__(self) -> str:
        ...
    @property
    def body_rates(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        rad/s
        """
    @body_rates.setter
    def body_rates(self, arg1: typing.Any) -> None:
        ...
    @property
    def kinematics(self) -> KinematicState:
        """
        KinematicState as measured: position m, velocity m/s
        """
    @kinematics.setter
    def kinematics(self, arg0: KinematicState) -> None:
        ...
    @property
    def roll_pitch_yaw(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        rad
        """
    @roll_pitch_yaw.setter
    def roll_pitch_yaw(self, arg1: typing.Any) -> None:
        ...
class SensorModel:
    """
    Seeded, deterministic sensor noise.
    """
    def __init__(self, parameters: SensorNoiseParameters, seed: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def sample(self, truth: QuadrotorState, dt: typing.SupportsFloat | typing.SupportsIndex) -> SensorSample:
        """
        SensorSample of a QuadrotorState with noise, dt (s) after the last one.
        """
class WindModel:
    """
    Seeded, deterministic wind.
    """
    def __init__(self, parameters: WindParameters, seed: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def step(self, dt: typing.SupportsFloat | typing.SupportsIndex) -> numpy.typing.NDArray[numpy.float64]:
        """
        Advances by dt; wind velocity (m/s).
        """
class VehicleCascade:
    """
    Eq. (11), attitude loop (50 Hz), rate loop and mixer (250 Hz).
    """
    def __init__(self, vehicle: QuadrotorParameters, cascade: CascadeParameters = ...) -> None:
        ...
    def reset(self, yaw_hold: typing.SupportsFloat | typing.SupportsIndex) -> None:
        """
        Resets every loop; yaw_hold (rad) is the yaw held by (11).
        """
    def set_acceleration_command(self, acceleration: typing.Any) -> None:
        """
        Sets U_i (m/s^2), the law's command, for the next attitude steps.
        """
    def update_attitude(self, sensors: SensorSample, dt: typing.SupportsFloat | typing.SupportsIndex) -> None:
        """
        One 50 Hz step: (11) then the attitude loop, dt in s.
        """
    def update_rate(self, sensors: SensorSample, dt: typing.SupportsFloat | typing.SupportsIndex) -> numpy.typing.NDArray[numpy.float64]:
        """
        Four motor thrust commands (N).
        """
    def update_state_estimate(self, sensors: SensorSample, dt: typing.SupportsFloat | typing.SupportsIndex) -> KinematicState:
        """
        The onboard state estimate after this sample.
        """
    @property
    def attitude_setpoint(self) -> AttitudeSetpoint:
        """
        the last AttitudeSetpoint of (11): roll, pitch, yaw (rad), thrust (N)
        """
    @property
    def last_mixer_output(self) -> MixerOutput:
        """
        the last MixerOutput: motor thrusts (N) and saturation
        """
    @property
    def rate_setpoint(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        rad/s, body frame, from the attitude loop
        """
    @property
    def state_estimate(self) -> KinematicState:
        """
        the onboard estimate (position m, velocity m/s) the law flies on
        """
class ObstacleField:
    """
    The obstacles of a run, moved over time, with FCL clearances to them.
    """
    def __init__(self, descriptions: collections.abc.Sequence[ObstacleDescription] = []) -> None:
        """
        Raises ValueError naming the obstacle and field when a description is invalid.
        """
    def __len__(self) -> int:
        ...
    def centre(self, index: typing.SupportsInt | typing.SupportsIndex) -> typing.Any:
        """
        Current centre, m.
        """
    def clearance(self, index: typing.SupportsInt | typing.SupportsIndex, point: typing.Any) -> float:
        """
        FCL distance from point to the obstacle's surface, m; < 0 inside.
        """
    def description(self, index: typing.SupportsInt | typing.SupportsIndex) -> typing.Any:
        """
        The ObstacleDescription it was made from; IndexError outside 0..count-1.
        """
    def horizontal_radius(self, index: typing.SupportsInt | typing.SupportsIndex) -> typing.Any:
        """
        Radius of the horizontal footprint, m (circumscribed for boxes).
        """
    def law_inputs(self) -> list[ObstacleInput]:
        """
        The obstacles as the law sees them now (a list of ObstacleInput).
        """
    def minimum_clearance(self, point: typing.Any) -> tuple[float, int]:
        """
        (distance, index) of the nearest obstacle surface; (inf, -1) with none.
        """
    def update(self, time: typing.SupportsFloat | typing.SupportsIndex) -> None:
        """
        Moves every obstacle to its pose at time (s).
        """
    def velocity(self, index: typing.SupportsInt | typing.SupportsIndex) -> typing.Any:
        """
        Current velocity, m/s.
        """
    @property
    def count(self) -> int:
        """
        number of obstacles
        """
class NetworkCounters:
    """
    What the network model did with the messages offered, counted per message and link.
    """
    def __init__(self) -> None:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def delivered(self) -> int:
        """
        message-link pairs delivered
        """
    @property
    def lost(self) -> int:
        """
        i.i.d. or burst loss
        """
    @property
    def out_of_range(self) -> int:
        """
        message-link pairs dropped beyond range (m)
        """
    @property
    def overflowed(self) -> int:
        """
        more in flight than preallocated
        """
    @property
    def sent(self) -> int:
        """
        message-link pairs offered
        """
class NeighbourMessage:
    """
    A neighbour-state message on the simulated radio.
    """
    @typing.overload
    def __init__(self) -> None:
        ...
    @typing.overload
    def __init__(self, sender: typing.SupportsInt | typing.SupportsIndex, sequence: typing.SupportsInt | typing.SupportsIndex = 0, send_time: typing.SupportsFloat | typing.SupportsIndex = 0.0, position: typing.Any = [0.0, 0.0, 0.0], velocity: typing.Any = [0.0, 0.0, 0.0]) -> None:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def send_time(self) -> float:
        """
        s, simulated time of sending
        """
    @send_time.setter
    def send_time(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def sender(self) -> int:
        """
        the sending vehicle's index
        """
    @sender.setter
    def sender(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def sequence(self) -> int:
        """
        the sender's message number, +1 per message
        """
    @sequence.setter
    def sequence(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def state(self) -> KinematicState:
        """
        the sender's state estimate (m, m/s) at send_time
        """
    @state.setter
    def state(self, arg0: KinematicState) -> None:
        ...
class NetworkModel:
    """
    The lockstep radio: latency, jitter, i.i.d. and burst loss, range; seeded.
    """
    def __init__(self, parameters: NetworkParameters, vehicle_count: typing.SupportsInt | typing.SupportsIndex, seed: typing.SupportsInt | typing.SupportsIndex, max_in_flight_per_link: typing.SupportsInt | typing.SupportsIndex = 8) -> None:
        """
        Raises ValueError naming the field when the parameters are invalid.
        """
    def broadcast(self, message: NeighbourMessage, positions: typing.Any, now: typing.SupportsFloat | typing.SupportsIndex) -> None:
        """
        Offers message to every other vehicle; positions is the (N, 3) array of true positions (m), or None when the range is infinite.
        """
    def deliver(self, now: typing.SupportsFloat | typing.SupportsIndex) -> list[tuple[int, NeighbourMessage]]:
        """
        [(receiver, message)] due at or before now, per receiver in order of delivery time.
        """
    @property
    def counters(self) -> NetworkCounters:
        """
        NetworkCounters so far
        """
    @property
    def vehicle_count(self) -> int:
        """
        vehicles on the network
        """
class ArtificialPotentialField:
    """
    The modified APF baseline in the law's slot (docs/experiments.md).
    """
    def __init__(self, parameters: ArtificialPotentialFieldParameters = ...) -> None:
        ...
    def reset(self) -> None:
        """
        Forgets the last command.
        """
    def update(self, own: KinematicState, own_reference: KinematicState, neighbours: collections.abc.Sequence[NeighbourInput] = [], obstacles: collections.abc.Sequence[ObstacleInput] = [], dt: typing.SupportsFloat | typing.SupportsIndex = 0.05, reference_acceleration: typing.Any = None) -> LawOutput:
        """
        One 20 Hz step for this vehicle.
        """
    @property
    def parameters(self) -> ArtificialPotentialFieldParameters:
        """
        ArtificialPotentialFieldParameters (a copy); assigning validates them
        """
    @parameters.setter
    def parameters(self, arg1: ArtificialPotentialFieldParameters) -> None:
        ...
    @property
    def rejected_input_count(self) -> int:
        """
        steps whose input was not finite (the last valid command was held)
        """
class ModelPredictiveController:
    """
    The nonlinear MPC baseline in the law's slot (docs/experiments.md).
    """
    def __init__(self, parameters: ModelPredictiveParameters = ...) -> None:
        ...
    def reset(self) -> None:
        """
        Forgets the warm start and the last command.
        """
    def update(self, own: KinematicState, own_reference: KinematicState, neighbours: collections.abc.Sequence[NeighbourInput] = [], obstacles: collections.abc.Sequence[ObstacleInput] = [], dt: typing.SupportsFloat | typing.SupportsIndex = 0.05, reference_acceleration: typing.Any = None) -> LawOutput:
        """
        One 20 Hz step for this vehicle.
        """
    @property
    def last_cost(self) -> float:
        """
        the last plan's cost, dimensionless
        """
    @property
    def parameters(self) -> ModelPredictiveParameters:
        """
        ModelPredictiveParameters (a copy)
        """
    @property
    def planned_accelerations(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        the last plan's accelerations, horizon_steps x 3, m/s^2
        """
    @property
    def planned_positions(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        the last plan's predicted positions, horizon_steps x 3, m
        """
    @property
    def rejected_input_count(self) -> int:
        """
        steps whose input was not finite (the last valid command was held)
        """
class FormationReference:
    """
    c_i(t): each vehicle's desired state over time.
    """
    def __init__(self, arg0: FormationDescription) -> None:
        ...
    def centre(self, time: typing.SupportsFloat | typing.SupportsIndex) -> numpy.typing.NDArray[numpy.float64]:
        """
        the formation's centre at time (s), m
        """
    def reference(self, vehicle: typing.SupportsInt | typing.SupportsIndex, time: typing.SupportsFloat | typing.SupportsIndex) -> KinematicState:
        """
        KinematicState c_i(time): position m, velocity m/s; time in s
        """
    def reference_acceleration(self, vehicle: typing.SupportsInt | typing.SupportsIndex, time: typing.SupportsFloat | typing.SupportsIndex) -> numpy.typing.NDArray[numpy.float64]:
        """
        d/dt of the reference velocity at time (s), m/s^2
        """
class LockstepSimulator:
    """
    N vehicles, their loops and the network on one simulated clock, deterministic for a seed.
    """
    def __init__(self, config: SimulationConfig) -> None:
        ...
    def advance(self, steps: typing.SupportsInt | typing.SupportsIndex) -> None:
        """
        As many physics steps as `steps` calls of step() (the same result), without recording.
        """
    def last_law_output(self, vehicle: typing.SupportsInt | typing.SupportsIndex) -> LawOutput:
        """
        LawOutput of its last law step
        """
    def run(self, progress: typing.Any = None, progress_interval: typing.SupportsFloat | typing.SupportsIndex = 1.0) -> dict:
        """
        Runs to config.duration; returns the record as a dict of numpy arrays.
        """
    def step(self) -> None:
        """
        One physics step with every loop due in it.
        """
    def vehicle_state(self, vehicle: typing.SupportsInt | typing.SupportsIndex) -> QuadrotorState:
        """
        QuadrotorState of a vehicle (ground truth)
        """
    @property
    def step_count(self) -> int:
        """
        physics steps taken
        """
    @property
    def time(self) -> float:
        """
        simulated time, s
        """
class SteppedFlight:
    """
    The lockstep simulator driven from one law tick to the next by a controller outside the core (controller kind python): open_law_tick(), law_inputs(), set_commands(U), advance(); finish() returns run()'s record.
    """
    def __init__(self, config: SimulationConfig, record: bool = True) -> None:
        ...
    def advance(self) -> None:
        """
        To the next law tick (or the end), the GIL released.
        """
    def finish(self) -> dict:
        """
        The record, as LockstepSimulator.run() returns it.
        """
    def ground_truth(self) -> dict:
        """
        The plant's positions (m) and velocities (m/s), each vehicle's distance to its nearest other (m), the obstacle clearances (m) and the filter's last corrections (m/s^2) and commands (m/s^2).
        """
    def law_inputs(self) -> dict:
        """
        The open tick's LawInputs of every vehicle as arrays (m, m/s, m/s^2, s; docs/controllers.md).
        """
    def law_proposals(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        The paper's law's U of every vehicle for the open tick's inputs, (N, 3) m/s^2
        """
    def open_law_tick(self) -> bool:
        """
        At a law tick: the sensors read, the neighbour states exchanged, every vehicle's law inputs prepared; False once the flight's duration is reached.
        """
    def policy_observations(self, parameters: PolicyParameters) -> numpy.typing.NDArray[numpy.float64]:
        """
        Every vehicle's observation of the open tick (N, observation_size), as a policy in the law's slot sees it
        """
    def set_commands(self, accelerations: typing.Any) -> None:
        """
        U of the open tick for every vehicle, (N, 3) m/s^2; a non-finite row is rejected (the last U held)
        """
    def slot_positions(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        c_i of every vehicle at the open tick, (N, 3) m
        """
    @property
    def done(self) -> bool:
        """
        the flight's duration is reached
        """
    @property
    def time(self) -> float:
        """
        simulated time, s
        """
    @property
    def vehicle_count(self) -> int:
        """
        vehicles flying
        """
class AuthenticationKeys:
    """
    Keys loaded from a key directory; the bytes stay inside (no repr shows them).
    """
    def __repr__(self) -> str:
        ...
    @property
    def has_station_secret_key(self) -> bool:
        """
        True when the station's signing key was loaded (the launcher's keys, not a vehicle's)
        """
class MetricsAccumulator:
    """
    record_metrics() of a record fed block by block, in time order: its memory is O(N) plus two numbers per sample.
    """
    def __init__(self, vehicle_count: typing.SupportsInt | typing.SupportsIndex, vehicle_radius: typing.SupportsFloat | typing.SupportsIndex = 0.25, formation_threshold: typing.SupportsFloat | typing.SupportsIndex = 0.2, hold_time: typing.SupportsFloat | typing.SupportsIndex = 1.0, final_window: typing.SupportsFloat | typing.SupportsIndex = 1.0) -> None:
        ...
    def add(self, times: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], positions: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], velocities: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], reference_positions: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], obstacle_clearances: typing.Annotated[numpy.typing.ArrayLike, numpy.float64] | None = None, detected_obstacles: typing.Annotated[numpy.typing.ArrayLike, numpy.int32] | None = None, collision_active: typing.Annotated[numpy.typing.ArrayLike, numpy.int32] | None = None) -> None:
        """
        Adds a block of samples shaped as record_metrics' arguments (after those added before).
        """
    def finish(self) -> dict:
        """
        record_metrics()'s dict of every sample added; ValueError when none was.
        """
    @property
    def sample_count(self) -> int:
        """
        The samples added so far.
        """
def attitude_from_acceleration(acceleration: typing.Any, yaw: typing.SupportsFloat | typing.SupportsIndex, mass: typing.SupportsFloat | typing.SupportsIndex, max_tilt: typing.SupportsFloat | typing.SupportsIndex) -> AttitudeSetpoint:
    """
    Eq. (11): attitude and thrust for the acceleration command U, yaw held, tilt limited.
    """
def collision_repulsion(own: KinematicState, other: KinematicState, parameters: LawParameters = ...) -> numpy.typing.NDArray[numpy.float64]:
    """
    u_c_ij of eq. (5), before the -k2d weight of (10).
    """
def euler_angles_from_quaternion(attitude: typing.Any) -> numpy.typing.NDArray[numpy.float64]:
    """
    Roll, pitch, yaw (ZYX, as R in eq. (2)) of a quaternion [w, x, y, z].
    """
def is_authenticated_channel(channel: str) -> bool:
    """
    True for the channels whose messages carry an authentication tag (docs/security.md).
    """
def load_authentication_keys(directory: str, with_station_secret: bool) -> AuthenticationKeys:
    """
    swarm.key and station.pub (and station.key) of directory; ValueError naming the file when missing, of the wrong size or readable by group or others.
    """
def obstacle_in_field_of_view(own_xy: typing.Any, flight_direction: typing.Any, obstacle_xy: typing.Any, obstacle_radius: typing.SupportsFloat | typing.SupportsIndex = 0.0, parameters: LawParameters = ...) -> bool:
    """
    Detection condition (6).
    """
def parameter_schema() -> dict:
    """
    The declaration of SimulationConfig and of every struct in it, as data: per field its name, kind, unit, bounds, description, default, scenario path and choices; groups with their fields.
    """
def policy_commands(parameters: PolicyParameters, actions: typing.Any, law_accelerations: typing.Any) -> numpy.typing.NDArray[numpy.float64]:
    """
    U (N, 3) m/s^2 from a policy's actions (N, 2 or 3) and the paper's law's U (N, 3), as the core's policy controller makes it (residual or acceleration, the axes, a_max)
    """
def policy_observation_bounds(parameters: PolicyParameters) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]]:
    """
    (low, high) of each entry of a policy's observation (docs/controllers.md)
    """
def quaternion_from_euler_angles(roll_pitch_yaw: typing.Any) -> numpy.typing.NDArray[numpy.float64]:
    """
    Quaternion [w, x, y, z] of ZYX Euler angles.
    """
def record_metrics(times: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], positions: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], velocities: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], reference_positions: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], obstacle_clearances: typing.Annotated[numpy.typing.ArrayLike, numpy.float64] | None = None, detected_obstacles: typing.Annotated[numpy.typing.ArrayLike, numpy.int32] | None = None, collision_active: typing.Annotated[numpy.typing.ArrayLike, numpy.int32] | None = None, vehicle_radius: typing.SupportsFloat | typing.SupportsIndex = 0.25, formation_threshold: typing.SupportsFloat | typing.SupportsIndex = 0.2, hold_time: typing.SupportsFloat | typing.SupportsIndex = 1.0, final_window: typing.SupportsFloat | typing.SupportsIndex = 1.0) -> dict:
    """
    The metrics of a record (times (T,) s; positions, velocities, reference_positions (T, N, 3); obstacle_clearances (T, N) m or None; the law's telemetry (T, M) or None), pairs found through a range index: a dict of min_inter_vehicle_distance_m, min_obstacle_clearance_m, vehicle_vehicle_collisions, vehicle_obstacle_collisions, formation_error_m (T,), final_formation_error_m, avoided, recovered, recovery_time_s (None if not recovered), max_speed_mps, success, first_vehicle_contact and first_obstacle_contact ({sample, vehicle, other} or None).
    """
def simulation_config_from_json(text: str) -> SimulationConfig:
    """
    config.json text to a SimulationConfig (ValueError naming the field).
    """
def simulation_config_to_json(config: SimulationConfig) -> str:
    """
    The runtime's config.json text of config: every field, by its C++ name.
    """
def tag_message(keys: AuthenticationKeys, channel: str, data: bytes) -> bytes:
    """
    The encoded message with its tag written: swarm tag, or the station's signature on COMMAND.
    """
def validate_runtime_config(config: SimulationConfig) -> str:
    """
    validate(config) plus the runtime's limits; '' when valid.
    """
def verify_message(keys: AuthenticationKeys, channel: str, data: bytes) -> str:
    """
    'authentic', 'unauthenticated' or 'bad tag' (no freshness check).
    """
def write_new_authentication_keys(directory: str) -> None:
    """
    A fresh swarm key and station key pair into directory (0600); ValueError if keys are there.
    """
def write_vehicle_key_set(keys: AuthenticationKeys, directory: str) -> None:
    """
    swarm.key and station.pub only, into directory (0700, files 0600).
    """
CASCADE_TRACKING_LAG: float = 0.13
MAX_TRACKED_OBSTACLES: int = 256
RUNTIME_MAX_VEHICLES: int = 1024
