"""A SwarmFrame as Foxglove's well-known messages in their JSON encoding: foxglove.SceneUpdate
(vehicles with their R_c rings, formation slots, obstacles as their shapes with their R_o rings,
neighbour links), foxglove.FrameTransforms (world -> vehicle_<i>) and pigeonlcm.SwarmMetrics
(separation, clearance and formation error, which plot directly). The JSON Schemas below describe
the fields we write, under Foxglove's schema names so that its 3D panel recognises them."""

from __future__ import annotations

import math
from typing import Any, Dict, List, Sequence, Tuple

import numpy as np

from pigeonlcm.analysis.metrics import formation_error, pairwise_distances
from pigeonlcm.viewers.swarm_frames import NO_OBSTACLE_CLEARANCE, SceneSettings, SwarmFrame, separation_matrix

SCENE_TOPIC = "/swarm/scene"
TRANSFORMS_TOPIC = "/swarm/tf"
METRICS_TOPIC = "/swarm/metrics"
WORLD_FRAME = "world"
RING_POINTS = 48
PALETTE = (
    (0.12, 0.47, 0.71),
    (1.0, 0.5, 0.05),
    (0.17, 0.63, 0.17),
    (0.84, 0.15, 0.16),
    (0.58, 0.4, 0.74),
    (0.55, 0.34, 0.29),
    (0.89, 0.47, 0.76),
    (0.5, 0.5, 0.5),
    (0.74, 0.74, 0.13),
    (0.09, 0.75, 0.81),
)
OBSTACLE_COLOUR = (0.45, 0.45, 0.5, 0.8)
DETECTED_COLOUR = (0.9, 0.2, 0.1, 0.9)


# ------------------------------------------------------------------------------------------- schemas


def _object(title: str, properties: Dict[str, Any], description: str = "") -> Dict[str, Any]:
    schema = {"title": title, "type": "object", "properties": properties, "required": list(properties)}
    if description:
        schema["description"] = description
    return schema


def _numbers(*names: str) -> Dict[str, Any]:
    return {name: {"type": "number"} for name in names}


TIME = _object("time", {"sec": {"type": "integer", "minimum": 0}, "nsec": {"type": "integer", "minimum": 0}})
DURATION = _object("duration", {"sec": {"type": "integer"}, "nsec": {"type": "integer", "minimum": 0}})
VECTOR3 = _object("foxglove.Vector3", _numbers("x", "y", "z"))
POINT3 = _object("foxglove.Point3", _numbers("x", "y", "z"))
QUATERNION = _object("foxglove.Quaternion", _numbers("x", "y", "z", "w"))
COLOR = _object("foxglove.Color", _numbers("r", "g", "b", "a"))
POSE = _object("foxglove.Pose", {"position": VECTOR3, "orientation": QUATERNION})


def _array(items: Dict[str, Any]) -> Dict[str, Any]:
    return {"type": "array", "items": items}


SCENE_ENTITY = _object(
    "foxglove.SceneEntity",
    {
        "timestamp": TIME,
        "frame_id": {"type": "string"},
        "id": {"type": "string"},
        "lifetime": DURATION,
        "frame_locked": {"type": "boolean"},
        "metadata": _array(_object("foxglove.KeyValuePair", {"key": {"type": "string"}, "value": {"type": "string"}})),
        "spheres": _array(_object("foxglove.SpherePrimitive", {"pose": POSE, "size": VECTOR3, "color": COLOR})),
        "cubes": _array(_object("foxglove.CubePrimitive", {"pose": POSE, "size": VECTOR3, "color": COLOR})),
        "cylinders": _array(
            _object(
                "foxglove.CylinderPrimitive",
                {
                    "pose": POSE,
                    "size": VECTOR3,
                    "bottom_scale": {"type": "number"},
                    "top_scale": {"type": "number"},
                    "color": COLOR,
                },
            )
        ),
        "lines": _array(
            _object(
                "foxglove.LinePrimitive",
                {
                    "type": {"type": "integer", "enum": [0, 1, 2], "description": "0 strip, 1 loop, 2 list"},
                    "pose": POSE,
                    "thickness": {"type": "number"},
                    "scale_invariant": {"type": "boolean"},
                    "points": _array(POINT3),
                    "color": COLOR,
                    "colors": _array(COLOR),
                    "indices": _array({"type": "integer", "minimum": 0}),
                },
            )
        ),
        "texts": _array(
            _object(
                "foxglove.TextPrimitive",
                {
                    "pose": POSE,
                    "billboard": {"type": "boolean"},
                    "font_size": {"type": "number"},
                    "scale_invariant": {"type": "boolean"},
                    "color": COLOR,
                    "text": {"type": "string"},
                },
            )
        ),
    },
)
SCENE_UPDATE_SCHEMA = _object(
    "foxglove.SceneUpdate",
    {
        "deletions": _array(
            _object(
                "foxglove.SceneEntityDeletion",
                {"timestamp": TIME, "type": {"type": "integer"}, "id": {"type": "string"}},
            )
        ),
        "entities": _array(SCENE_ENTITY),
    },
    "The swarm in 3-D: vehicles with their R_c rings, formation slots, obstacles with their R_o rings, links",
)
FRAME_TRANSFORMS_SCHEMA = _object(
    "foxglove.FrameTransforms",
    {
        "transforms": _array(
            _object(
                "foxglove.FrameTransform",
                {
                    "timestamp": TIME,
                    "parent_frame_id": {"type": "string"},
                    "child_frame_id": {"type": "string"},
                    "translation": VECTOR3,
                    "rotation": QUATERNION,
                },
            )
        )
    },
    "world -> vehicle_<i>: each vehicle's true pose (GROUND_TRUTH)",
)
SWARM_METRICS_SCHEMA = _object(
    "pigeonlcm.SwarmMetrics",
    {
        "timestamp": TIME,
        "flight_time": {"type": "number", "description": "s, the plant's flight clock"},
        "vehicle_count": {"type": "integer", "minimum": 0},
        "min_separation": {"type": "number", "description": "m, the closest pair of vehicle centres (-1: one vehicle)"},
        "min_clearance": {
            "type": "number",
            "description": "m, the smallest centre-to-surface distance to an obstacle (-1: no obstacles)",
        },
        "formation_error": {"type": "number", "description": "m, RMS shape error (analysis/metrics.py)"},
        "separation": _array({"type": "number", "description": "m, vehicle i to its nearest neighbour"}),
        "clearance": _array({"type": "number", "description": "m, vehicle i to the nearest obstacle surface"}),
        "slot_error": _array({"type": "number", "description": "m, |p_i - c_i|"}),
    },
    "Per ground-truth sample: the figures the paper's plots show",
)
WELL_KNOWN_SCHEMAS = {
    SCENE_TOPIC: SCENE_UPDATE_SCHEMA,
    TRANSFORMS_TOPIC: FRAME_TRANSFORMS_SCHEMA,
    METRICS_TOPIC: SWARM_METRICS_SCHEMA,
}


# ------------------------------------------------------------------------------------------ messages


def foxglove_time(time_ns: int) -> Dict[str, int]:
    time_ns = max(int(time_ns), 0)
    return {"sec": time_ns // 1_000_000_000, "nsec": time_ns % 1_000_000_000}


def _vector(values: Sequence[float]) -> Dict[str, float]:
    return {"x": float(values[0]), "y": float(values[1]), "z": float(values[2])}


def _colour(rgba: Sequence[float]) -> Dict[str, float]:
    return {"r": float(rgba[0]), "g": float(rgba[1]), "b": float(rgba[2]), "a": float(rgba[3])}


def quaternion_from_roll_pitch_yaw(roll: float, pitch: float, yaw: float) -> Dict[str, float]:
    """ZYX Euler angles (ground_truth_t.roll_pitch_yaw) as a unit quaternion."""
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return {
        "x": sr * cp * cy - cr * sp * sy,
        "y": cr * sp * cy + sr * cp * sy,
        "z": cr * cp * sy - sr * sp * cy,
        "w": cr * cp * cy + sr * sp * sy,
    }


IDENTITY = {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0}


def _pose(position: Sequence[float]) -> Dict[str, Any]:
    return {"position": _vector(position), "orientation": IDENTITY}


def _ring(centre: Sequence[float], radius: float, rgba: Sequence[float]) -> Dict[str, Any]:
    angles = np.linspace(0.0, 2 * math.pi, RING_POINTS, endpoint=False)
    points = [
        {"x": float(centre[0] + radius * c), "y": float(centre[1] + radius * s), "z": float(centre[2])}
        for c, s in zip(np.cos(angles), np.sin(angles))
    ]
    return {
        "type": 1,
        "pose": _pose((0.0, 0.0, 0.0)),
        "thickness": 0.03,
        "scale_invariant": False,
        "points": points,
        "color": _colour(rgba),
        "colors": [],
        "indices": [],
    }


def vehicle_colour(vehicle: int, alpha: float = 1.0) -> Tuple[float, float, float, float]:
    return PALETTE[vehicle % len(PALETTE)] + (alpha,)


def _entity(entity_id: str, stamp: Dict[str, int], **primitives: List[Dict[str, Any]]) -> Dict[str, Any]:
    entity: Dict[str, Any] = {
        "timestamp": stamp,
        "frame_id": WORLD_FRAME,
        "id": entity_id,
        "lifetime": {"sec": 0, "nsec": 0},
        "frame_locked": False,
        "metadata": [],
    }
    for kind in ("spheres", "cubes", "cylinders", "lines", "texts"):
        entity[kind] = primitives.get(kind, [])
    return entity


def scene_update(frame: SwarmFrame, settings: SceneSettings) -> Dict[str, Any]:
    stamp = foxglove_time(frame.log_time_ns)
    entities = []
    diameter = 2 * settings.vehicle_radius
    for vehicle, position in enumerate(frame.positions):
        ring_colour = (0.9, 0.5, 0.1, 0.9) if vehicle in frame.detecting_vehicles else vehicle_colour(vehicle, 0.6)
        label = {
            "pose": _pose((position[0], position[1], position[2] + 0.5)),
            "billboard": True,
            "font_size": 14.0,
            "scale_invariant": True,
            "color": _colour((1.0, 1.0, 1.0, 1.0)),
            "text": str(vehicle),
        }
        body = {"pose": _pose(position), "size": _vector((diameter,) * 3), "color": _colour(vehicle_colour(vehicle))}
        entities.append(
            _entity(
                f"vehicle/{vehicle}",
                stamp,
                spheres=[body],
                lines=[_ring(position, settings.collision_radius, ring_colour)],
                texts=[label],
            )
        )
        slot = {
            "pose": _pose(frame.references[vehicle]),
            "size": _vector((diameter,) * 3),
            "color": _colour(vehicle_colour(vehicle, 0.25)),
        }
        entities.append(_entity(f"slot/{vehicle}", stamp, spheres=[slot]))
    for obstacle in frame.obstacles:
        colour = DETECTED_COLOUR if obstacle.identifier in frame.detected_obstacles else OBSTACLE_COLOUR
        primitives: Dict[str, List[Dict[str, Any]]] = {}
        if obstacle.shape == "cylinder":
            centre = (obstacle.centre[0], obstacle.centre[1], obstacle.height / 2)
            size = (2 * obstacle.radius, 2 * obstacle.radius, obstacle.height)
            primitives["cylinders"] = [
                {
                    "pose": _pose(centre),
                    "size": _vector(size),
                    "bottom_scale": 1.0,
                    "top_scale": 1.0,
                    "color": _colour(colour),
                }
            ]
        elif obstacle.shape == "box":
            size = tuple(2 * value for value in obstacle.half_extents)
            primitives["cubes"] = [{"pose": _pose(obstacle.centre), "size": _vector(size), "color": _colour(colour)}]
        else:
            primitives["spheres"] = [
                {"pose": _pose(obstacle.centre), "size": _vector((2 * obstacle.radius,) * 3), "color": _colour(colour)}
            ]
        ring_centre = (
            obstacle.centre[0],
            obstacle.centre[1],
            float(np.mean(frame.positions[:, 2])) if frame.vehicle_count else 0.0,
        )
        primitives["lines"] = [
            _ring(ring_centre, obstacle.footprint_radius + settings.avoidance_radius, colour[:3] + (0.5,))
        ]
        entities.append(_entity(f"obstacle/{obstacle.identifier}", stamp, **primitives))
    link_points = []
    for sender, receiver in frame.links:
        if sender < frame.vehicle_count and receiver < frame.vehicle_count:
            link_points += [_vector(frame.positions[sender]), _vector(frame.positions[receiver])]
    links = {
        "type": 2,
        "pose": _pose((0.0, 0.0, 0.0)),
        "thickness": 0.02,
        "scale_invariant": False,
        "points": link_points,
        "color": _colour((0.3, 0.8, 0.3, 0.6)),
        "colors": [],
        "indices": [],
    }
    entities.append(_entity("links", stamp, lines=[links]))
    return {"deletions": [], "entities": entities}


def frame_transforms(frame: SwarmFrame) -> Dict[str, Any]:
    stamp = foxglove_time(frame.log_time_ns)
    return {
        "transforms": [
            {
                "timestamp": stamp,
                "parent_frame_id": WORLD_FRAME,
                "child_frame_id": f"vehicle_{vehicle}",
                "translation": _vector(position),
                "rotation": quaternion_from_roll_pitch_yaw(*(float(angle) for angle in frame.roll_pitch_yaw[vehicle])),
            }
            for vehicle, position in enumerate(frame.positions)
        ]
    }


def swarm_metrics(frame: SwarmFrame) -> Dict[str, Any]:
    positions = frame.positions
    count = frame.vehicle_count
    nearest = [-1.0] * count
    minimum_separation = -1.0
    if count >= 2:
        nearest = [float(value) for value in separation_matrix(positions).min(axis=1)]
        minimum_separation = float(pairwise_distances(positions[None]).min())
    clearances = [float(value) if value < NO_OBSTACLE_CLEARANCE else -1.0 for value in frame.clearances]
    real_clearances = [value for value, raw in zip(clearances, frame.clearances) if raw < NO_OBSTACLE_CLEARANCE]
    error = float(formation_error(positions[None], frame.references[None])[0]) if count else 0.0
    return {
        "timestamp": foxglove_time(frame.log_time_ns),
        "flight_time": float(frame.flight_time),
        "vehicle_count": count,
        "min_separation": minimum_separation,
        "min_clearance": min(real_clearances) if real_clearances else -1.0,
        "formation_error": error,
        "separation": nearest,
        "clearance": clearances,
        "slot_error": [float(value) for value in np.linalg.norm(positions - frame.references, axis=1)],
    }


def well_known_messages(frame: SwarmFrame, settings: SceneSettings) -> List[Tuple[str, Dict[str, Any]]]:
    """(topic, message) of every well-known channel for one frame."""
    return [
        (SCENE_TOPIC, scene_update(frame, settings)),
        (TRANSFORMS_TOPIC, frame_transforms(frame)),
        (METRICS_TOPIC, swarm_metrics(frame)),
    ]
