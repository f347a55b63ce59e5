"""Array and list properties of the bindings either change the value or raise: a getter hands out a
copy, so an element write into it (`params.inertia[0] = x`) used to change the copy and drop the
write without a word. Now arrays are read-only and lists are tuples; assigning the whole field works."""

import numpy as np
import pytest

from pigeonlcm import _core


def array_properties():
    """(object, name) for every read/write array property of the plain structs of _core."""
    found = []
    for name in dir(_core):
        klass = getattr(_core, name)
        if not isinstance(klass, type) or name.startswith("_"):
            continue
        try:
            instance = klass()
        except TypeError:
            continue  # needs constructor arguments: not a plain struct
        for field, attribute in vars(klass).items():
            if isinstance(attribute, property) and attribute.fset is not None:
                if isinstance(getattr(instance, field), np.ndarray):
                    found.append((instance, field))
    return found


def test_every_struct_array_property_is_found():
    names = {f"{type(instance).__name__}.{field}" for instance, field in array_properties()}
    # The field the issue was found with, and one of each kind of getter (vector, quaternion, list).
    assert {"QuadrotorParameters.inertia", "QuadrotorState.attitude", "SimulationConfig.initial_positions"} <= names
    assert len(names) >= 30, sorted(names)


@pytest.mark.parametrize(
    "instance, field", array_properties(), ids=lambda value: value if isinstance(value, str) else ""
)
def test_an_element_write_raises_and_a_whole_assignment_changes_the_value(instance, field):
    before = np.array(getattr(instance, field))
    with pytest.raises(ValueError, match="read-only"):
        getattr(instance, field)[0] = 0.5
    assert np.array_equal(getattr(instance, field), before)
    if before.size == 0:
        return
    changed = before.copy()
    changed.flat[0] = before.flat[0] + 0.25
    if field == "attitude":
        changed = np.array([0.0, 1.0, 0.0, 0.0])  # a unit quaternion
    setattr(instance, field, changed)
    assert np.array_equal(getattr(instance, field), changed)


def test_inertia_is_changed_by_assigning_it_whole():
    parameters = _core.QuadrotorParameters()
    inertia = parameters.inertia.copy()
    inertia[0] = 0.05
    parameters.inertia = inertia
    assert parameters.inertia[0] == 0.05


@pytest.mark.parametrize("field, value", [("initial_yaws", [0.1, 0.2]), ("edges", [(0, 1), (1, 0)])])
def test_list_fields_are_tuples_that_refuse_element_writes(field, value):
    config = _core.SimulationConfig()
    setattr(config, field, value)
    assert getattr(config, field) == tuple(tuple(v) if isinstance(v, tuple) else v for v in value)
    with pytest.raises(TypeError):
        getattr(config, field)[0] = value[1]
    with pytest.raises(AttributeError):
        getattr(config, field).append(value[0])


def test_obstacles_are_replaced_whole():
    config = _core.SimulationConfig()
    obstacle = _core.ObstacleDescription()
    obstacle.radius = 0.75
    config.obstacles = [obstacle]
    assert len(config.obstacles) == 1 and config.obstacles[0].radius == 0.75
    with pytest.raises(TypeError):
        config.obstacles[0] = _core.ObstacleDescription()
