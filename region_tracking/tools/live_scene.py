# Copyright 2026 The region_tracking Authors
#
# Licensed under the Apache License, Version 2.0 (the "License");
# you may not use this file except in compliance with the License.
# You may obtain a copy of the License at
#
#     http://www.apache.org/licenses/LICENSE-2.0
#
# Unless required by applicable law or agreed to in writing, software
# distributed under the License is distributed on an "AS IS" BASIS,
# WITHOUT WARRANTIES OR CONDITIONS OF ANY KIND, either express or implied.
# See the License for the specific language governing permissions and
# limitations under the License.

"""
What the live view draws: the team's state as plain data, and Foxglove messages built from it.

No rclpy here (tools/live_view.py feeds it from the ROS topics), so the scene can be built and
checked without ROS. `TeamView` holds, per robot, its pose, its path so far, its goal and the
targets it reports, plus the sim's true targets and robots; `scene_update` draws all of it in
the `map` frame as one foxglove.SceneUpdate (robots with heading arrow, sensing disc and name;
true targets grey, reported targets in the reporting robot's colour; goals, paths, the world
bounds); `frame_transforms` gives map -> <robot>/base_link for every robot with a pose; the
other builders convert one ROS-shaped message's plain content to its Foxglove counterpart.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field
import math
from typing import Iterable, Optional, Sequence

from foxglove.messages import (ArrowPrimitive, Color, CylinderPrimitive, FrameTransform,
                               FrameTransforms, Grid, LaserScan, LinePrimitive,
                               LinePrimitiveLineType, LocationFix, PackedElementField,
                               PackedElementFieldNumericType, Point3, Pose, PoseInFrame,
                               PosesInFrame, Quaternion, SceneEntity, SceneEntityDeletion,
                               SceneEntityDeletionType, SceneUpdate, SpherePrimitive,
                               TextPrimitive, Timestamp, Vector2, Vector3)
import numpy as np
from region_tracking.core.geometry import Pose2D, quaternion_from_yaw

MAP_FRAME = 'map'
#: Robot colours (RGB 0..1), assigned in the order robots appear (tab10).
PALETTE = ((0.12, 0.47, 0.71), (1.00, 0.50, 0.05), (0.17, 0.63, 0.17), (0.84, 0.15, 0.16),
           (0.58, 0.40, 0.74), (0.55, 0.34, 0.29), (0.89, 0.47, 0.76), (0.74, 0.74, 0.13),
           (0.09, 0.75, 0.81), (0.50, 0.50, 0.50))
TRUE_TARGET_RGBA = (0.85, 0.85, 0.85, 0.9)
TRUE_ROBOT_RGBA = (0.2, 0.2, 0.2, 0.6)
BOUNDS_RGBA = (0.6, 0.6, 0.6, 1.0)


def robot_frame(robot: str, frame: str = 'base_link') -> str:
    """
    Return robot's frame with its namespace as prefix ('robot1/base_link').

    A name that already holds a '/' is taken as it is (REP 105 names as core/frames.py
    resolves them).
    """
    robot = robot.strip('/')
    frame = frame.strip('/') or 'base_link'
    return frame if '/' in frame or not robot else f'{robot}/{frame}'


def timestamp(nanoseconds: int) -> Timestamp:
    """Return a foxglove Timestamp from integer nanoseconds."""
    nanoseconds = max(int(nanoseconds), 0)
    return Timestamp(nanoseconds // 1_000_000_000, nanoseconds % 1_000_000_000)


def _color(rgb: Sequence[float], alpha: float = 1.0) -> Color:
    return Color(r=float(rgb[0]), g=float(rgb[1]), b=float(rgb[2]),
                 a=float(rgb[3]) if len(rgb) > 3 else float(alpha))


def _pose(x: float, y: float, z: float = 0.0, yaw: float = 0.0) -> Pose:
    qx, qy, qz, qw = quaternion_from_yaw(yaw)
    return Pose(position=Vector3(x=float(x), y=float(y), z=float(z)),
                orientation=Quaternion(x=qx, y=qy, z=qz, w=qw))


def _finite(*values: float) -> bool:
    return all(math.isfinite(v) for v in values)


@dataclass
class RobotView:
    """What the live view knows of one robot (map frame, metres, radians)."""

    name: str
    color: tuple[float, float, float]
    pose: Optional[Pose2D] = None
    goal: Optional[tuple[float, float]] = None
    targets: list[tuple[float, float]] = field(default_factory=list)
    path: deque = field(default_factory=deque)
    sensor_frames: set = field(default_factory=set)

    def set_pose(self, pose: Pose2D, path_spacing: float, path_length: int) -> None:
        """Take a new pose; extend the path when it moved path_spacing from its last point."""
        if not pose.is_finite():
            return
        self.pose = pose
        if not self.path or math.hypot(pose.x - self.path[-1][0],
                                       pose.y - self.path[-1][1]) >= path_spacing:
            self.path.append((pose.x, pose.y))
            while len(self.path) > path_length:
                self.path.popleft()

    def set_goal(self, x: float, y: float) -> None:
        """Take the robot's current goal (non-finite goals are dropped)."""
        if _finite(x, y):
            self.goal = (float(x), float(y))

    def set_targets(self, points: Iterable[Sequence[float]]) -> None:
        """Take the targets the robot reports now (non-finite points are dropped)."""
        self.targets = [(float(p[0]), float(p[1])) for p in points if _finite(p[0], p[1])]


@dataclass
class TeamView:
    """The team as the live view draws it."""

    bounds: Optional[tuple[float, float, float, float]] = (0.0, 0.0, 50.0, 50.0)
    sensing_range: float = 8.0
    robot_radius: float = 0.35
    path_spacing: float = 0.25
    path_length: int = 600
    robots: dict[str, RobotView] = field(default_factory=dict)
    true_targets: list[tuple[float, float]] = field(default_factory=list)
    true_robots: list[tuple[float, float, float]] = field(default_factory=list)
    #: TF from /tf and /tf_static where it is available: child -> (parent, xyz, xyzw, stamp).
    tf: dict = field(default_factory=dict)
    _next_color: int = 0

    def set_transform(self, parent: str, child: str, translation: Sequence[float],
                      rotation: Sequence[float], stamp_ns: int) -> None:
        """Take one transform of the team's TF tree (the latest per child frame is kept)."""
        values = tuple(float(v) for v in translation) + tuple(float(v) for v in rotation)
        if parent and child and parent != child and _finite(*values):
            self.tf[child.strip('/')] = (parent.strip('/'), values[:3], values[3:],
                                         int(stamp_ns))

    def robot(self, name: str) -> RobotView:
        """Return the view of robot `name`, created (with the next colour) if new."""
        view = self.robots.get(name)
        if view is None:
            view = RobotView(name, PALETTE[self._next_color % len(PALETTE)])
            self._next_color += 1
            self.robots[name] = view
        return view

    def set_pose(self, name: str, x: float, y: float, yaw: float) -> None:
        """Take robot `name`'s pose estimate."""
        self.robot(name).set_pose(Pose2D(float(x), float(y), float(yaw)),
                                  self.path_spacing, self.path_length)

    def set_true_targets(self, points: Iterable[Sequence[float]]) -> None:
        """Take the sim's ground-truth target positions."""
        self.true_targets = [(float(p[0]), float(p[1])) for p in points if _finite(p[0], p[1])]

    def set_true_robots(self, poses: Iterable[Sequence[float]]) -> None:
        """Take the sim's ground-truth robot poses (x, y, yaw)."""
        self.true_robots = [(float(p[0]), float(p[1]), float(p[2])) for p in poses
                            if _finite(p[0], p[1], p[2])]

    def reported_targets(self, merge_radius: float = 1.0) -> int:
        """Return how many distinct targets the team reports (within merge_radius: one)."""
        kept: list[tuple[float, float]] = []
        for view in self.robots.values():
            for x, y in view.targets:
                if all(math.hypot(x - a, y - b) > merge_radius for a, b in kept):
                    kept.append((x, y))
        return len(kept)


def _robot_entity(view: RobotView, team: TeamView, stamp: Timestamp) -> Optional[SceneEntity]:
    if view.pose is None:
        return None
    p, rgb = view.pose, view.color
    radius = team.robot_radius
    return SceneEntity(
        timestamp=stamp, frame_id=MAP_FRAME, id=f'robot/{view.name}',
        cylinders=[
            CylinderPrimitive(pose=_pose(p.x, p.y, 0.25, p.yaw),
                              size=Vector3(x=2 * radius, y=2 * radius, z=0.5),
                              bottom_scale=1.0, top_scale=1.0, color=_color(rgb)),
            CylinderPrimitive(pose=_pose(p.x, p.y, 0.01),
                              size=Vector3(x=2 * team.sensing_range, y=2 * team.sensing_range,
                                           z=0.02),
                              bottom_scale=1.0, top_scale=1.0, color=_color(rgb, 0.12))],
        arrows=[ArrowPrimitive(pose=_pose(p.x, p.y, 0.55, p.yaw), shaft_length=0.8,
                               shaft_diameter=0.12, head_length=0.35, head_diameter=0.3,
                               color=_color(rgb))],
        texts=[TextPrimitive(pose=_pose(p.x, p.y, 1.2), billboard=True, font_size=14.0,
                             scale_invariant=True, color=_color((1.0, 1.0, 1.0)),
                             text=view.name)])


def _line(points: Sequence[tuple[float, float]], rgba: Sequence[float], thickness: float,
          z: float = 0.05, kind: LinePrimitiveLineType = LinePrimitiveLineType.LineStrip
          ) -> LinePrimitive:
    return LinePrimitive(type=kind, pose=_pose(0.0, 0.0), thickness=thickness,
                         scale_invariant=False, color=_color(rgba),
                         points=[Point3(x=x, y=y, z=z) for x, y in points])


def _spheres(points: Sequence[tuple[float, float]], rgba: Sequence[float], size: float,
             z: float) -> list[SpherePrimitive]:
    return [SpherePrimitive(pose=_pose(x, y, z), size=Vector3(x=size, y=size, z=size),
                            color=_color(rgba)) for x, y in points]


def scene_entities(team: TeamView, stamp_ns: int) -> list[SceneEntity]:
    """Return every entity of the picture (map frame), robots in the order they appeared."""
    stamp = timestamp(stamp_ns)
    entities = []
    if team.bounds is not None:
        x0, y0, x1, y1 = team.bounds
        entities.append(SceneEntity(
            timestamp=stamp, frame_id=MAP_FRAME, id='world/bounds',
            lines=[_line([(x0, y0), (x1, y0), (x1, y1), (x0, y1)], BOUNDS_RGBA, 0.1,
                         kind=LinePrimitiveLineType.LineLoop)]))
    if team.true_targets:
        entities.append(SceneEntity(timestamp=stamp, frame_id=MAP_FRAME, id='sim/targets',
                                    spheres=_spheres(team.true_targets, TRUE_TARGET_RGBA,
                                                     0.8, 0.4)))
    if team.true_robots:
        entities.append(SceneEntity(
            timestamp=stamp, frame_id=MAP_FRAME, id='sim/robots',
            spheres=_spheres([(x, y) for x, y, _ in team.true_robots], TRUE_ROBOT_RGBA,
                             0.25, 0.8)))
    for view in team.robots.values():
        body = _robot_entity(view, team, stamp)
        if body is not None:
            entities.append(body)
        if view.targets:
            entities.append(SceneEntity(timestamp=stamp, frame_id=MAP_FRAME,
                                        id=f'targets/{view.name}',
                                        spheres=_spheres(view.targets, view.color, 0.45, 1.0)))
        if view.goal is not None:
            lines = []
            if view.pose is not None:
                lines.append(_line([(view.pose.x, view.pose.y), view.goal], view.color + (0.5,),
                                   0.05, z=0.1))
            entities.append(SceneEntity(
                timestamp=stamp, frame_id=MAP_FRAME, id=f'goal/{view.name}', lines=lines,
                cylinders=[CylinderPrimitive(pose=_pose(view.goal[0], view.goal[1], 0.5),
                                             size=Vector3(x=0.3, y=0.3, z=1.0),
                                             bottom_scale=1.0, top_scale=0.0,
                                             color=_color(view.color, 0.9))]))
        if len(view.path) >= 2:
            entities.append(SceneEntity(timestamp=stamp, frame_id=MAP_FRAME,
                                        id=f'path/{view.name}',
                                        lines=[_line(list(view.path), view.color + (0.8,),
                                                     0.08)]))
    return entities


def scene_update(team: TeamView, stamp_ns: int) -> SceneUpdate:
    """Return the whole picture as one SceneUpdate that replaces the previous one."""
    return SceneUpdate(deletions=[SceneEntityDeletion(timestamp=timestamp(stamp_ns),
                                                      type=SceneEntityDeletionType.All)],
                       entities=scene_entities(team, stamp_ns))


def _transform(parent: str, child: str, translation: Sequence[float],
               rotation: Sequence[float], stamp_ns: int) -> FrameTransform:
    return FrameTransform(timestamp=timestamp(stamp_ns), parent_frame_id=parent,
                          child_frame_id=child,
                          translation=Vector3(x=translation[0], y=translation[1],
                                              z=translation[2]),
                          rotation=Quaternion(x=rotation[0], y=rotation[1], z=rotation[2],
                                              w=rotation[3]))


def frame_transforms(team: TeamView, stamp_ns: int) -> FrameTransforms:
    """
    Return the frame tree that places everything under map.

    The team's own TF (team.tf, the latest transform per frame) where there is one; for a
    robot whose base_link is not in it, map -> <robot>/base_link from its pose estimate, and
    an identity <robot>/base_link -> <frame> for each sensor frame its scans name that TF
    does not give (a venv without tf2_msgs; the simulated scanner sits at the centre).
    """
    transforms = [_transform(parent, child, xyz, xyzw, stamp)
                  for child, (parent, xyz, xyzw, stamp) in team.tf.items()]
    for view in team.robots.values():
        base = robot_frame(view.name)
        if view.pose is not None and base not in team.tf:
            transforms.append(_transform(MAP_FRAME, base, (view.pose.x, view.pose.y, 0.0),
                                         quaternion_from_yaw(view.pose.yaw), stamp_ns))
        for frame in sorted(view.sensor_frames - {base} - set(team.tf)):
            transforms.append(_transform(base, frame, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0),
                                         stamp_ns))
    return FrameTransforms(transforms=transforms)


def grid_message(width: int, height: int, resolution: float, origin: Pose2D,
                 data: bytes | Sequence[int], frame_id: str, stamp_ns: int,
                 field_name: str = 'value') -> Grid:
    """
    Return a nav_msgs/OccupancyGrid's content (int8 cells, -1 unknown) as a Grid.

    Cells become one uint8 field (unknown -> 0); the row order is the same in both
    (row-major from the origin corner).
    """
    cells = np.frombuffer(bytes(data), dtype=np.int8) if isinstance(data, (bytes, bytearray)) \
        else np.asarray(data, dtype=np.int16)
    if cells.size != width * height:
        raise ValueError(f'grid data has {cells.size} cells, expected {width} x {height}')
    values = np.clip(cells, 0, 100).astype(np.uint8)
    return Grid(timestamp=timestamp(stamp_ns), frame_id=frame_id,
                pose=_pose(origin.x, origin.y, 0.0, origin.yaw), column_count=int(width),
                cell_size=Vector2(x=float(resolution), y=float(resolution)),
                row_stride=int(width), cell_stride=1,
                fields=[PackedElementField(name=field_name, offset=0,
                                           type=PackedElementFieldNumericType.Uint8)],
                data=values.tobytes())


def laser_scan(ranges: Sequence[float], angle_min: float, angle_max: float,
               frame_id: str, stamp_ns: int, intensities: Sequence[float] = ()) -> LaserScan:
    """Return a sensor_msgs/LaserScan's content as a foxglove LaserScan (same frame)."""
    return LaserScan(timestamp=timestamp(stamp_ns), frame_id=frame_id, pose=_pose(0.0, 0.0),
                     start_angle=float(angle_min), end_angle=float(angle_max),
                     ranges=[float(r) for r in ranges],
                     intensities=[float(v) for v in intensities])


def poses_in_frame(poses: Iterable[Sequence[float]], frame_id: str,
                   stamp_ns: int) -> PosesInFrame:
    """Return (x, y[, yaw]) poses as a PosesInFrame."""
    return PosesInFrame(timestamp=timestamp(stamp_ns), frame_id=frame_id,
                        poses=[_pose(p[0], p[1], 0.0, p[2] if len(p) > 2 else 0.0)
                               for p in poses])


def pose_in_frame(x: float, y: float, yaw: float, frame_id: str, stamp_ns: int) -> PoseInFrame:
    """Return one planar pose as a PoseInFrame."""
    return PoseInFrame(timestamp=timestamp(stamp_ns), frame_id=frame_id,
                       pose=_pose(x, y, 0.0, yaw))


def location_fix(latitude: float, longitude: float, altitude: float,
                 covariance: Sequence[float], covariance_type: int, frame_id: str,
                 stamp_ns: int, rgb: Optional[Sequence[float]] = None) -> LocationFix:
    """Return a sensor_msgs/NavSatFix's content as a LocationFix (for the Map panel)."""
    from foxglove.messages import LocationFixPositionCovarianceType as Kind
    kinds = {0: Kind.Unknown, 1: Kind.Approximated, 2: Kind.DiagonalKnown, 3: Kind.Known}
    return LocationFix(timestamp=timestamp(stamp_ns), frame_id=frame_id,
                       latitude=float(latitude), longitude=float(longitude),
                       altitude=float(altitude),
                       position_covariance=[float(c) for c in covariance],
                       position_covariance_type=kinds.get(int(covariance_type), Kind.Unknown),
                       color=_color(rgb) if rgb is not None else None)


#: JSON schema of the live view's Observation time series (one record per scene update).
OBSERVATION_SCHEMA = {
    'type': 'object',
    'title': 'region_tracking.Observation',
    'properties': {
        'time': {'type': 'number', 'description': 'ROS time (s; sim time in the sim)'},
        'robots': {'type': 'integer', 'description': 'robots with a pose'},
        'reported_targets': {'type': 'integer',
                             'description': 'distinct targets the team reports'},
        'observation': {'type': ['number', 'null'],
                        'description': "sim's running Observation since its start (%)"},
        'observed': {'type': ['integer', 'null'],
                     'description': "true targets within some robot's sensing range"},
        'targets': {'type': ['integer', 'null'], 'description': 'true targets'},
    },
}


def observation_record(team: TeamView, time_s: float, observation: Optional[float],
                       observed: Optional[int]) -> dict:
    """Return one record of the Observation time series (plain JSON-able data)."""
    return {'time': float(time_s),
            'robots': sum(1 for v in team.robots.values() if v.pose is not None),
            'reported_targets': team.reported_targets(),
            'observation': observation, 'observed': observed,
            'targets': len(team.true_targets) if observation is not None else None}
