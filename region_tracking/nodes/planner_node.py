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
The `planner` node: the Region-based planner of one robot, in that robot's namespace.

Subscribes to its own `odometry/filtered` (nav_msgs/Odometry, frame map) and to every
`/<name>/team/pose` (geometry_msgs/PoseWithCovarianceStamped) and `/<name>/team/targets`
(geometry_msgs/PoseArray) it finds in the ROS graph (checked every `discovery_period` s);
its own namespace's team topics are itself. Publishes `goal_pose` (geometry_msgs/PoseStamped,
frame map) when new team information arrives (a robot's team/targets changed, its own
included), at most `max_replan_rate` times a second, and at least at `update_rate`; and
`planner/urgency`, `planner/utility` (nav_msgs/OccupancyGrid, 0..100 scaled to the field's
maximum) at `map_rate`. All the algorithm is in region_tracking.core.planner; this file is
plumbing.

Reports are stamped on receipt with this node's clock (robots' clocks need not agree); a
teammate silent for longer than `peer_timeout` is forgotten. Malformed messages (non-finite
values, a frame other than map, positions outside `bounds`) are dropped with a throttled
warning. Without a fresh own pose the node publishes no goal.
"""

from __future__ import annotations

import dataclasses
import math
import re
from typing import Optional

from geometry_msgs.msg import PoseArray, PoseStamped, PoseWithCovarianceStamped
from nav_msgs.msg import OccupancyGrid, Odometry
import numpy as np
from rclpy.subscription import Subscription
from rclpy.timer import Timer
from region_tracking.core.frames import FrameConfig
from region_tracking.core.node_configs import PlannerNodeConfig
from region_tracking.core.occupancy import OccupancyMap
from region_tracking.core.planner import Plan, PlannerConfig, RegionPlanner
from region_tracking.core.team import TeamState, valid_covariance
from region_tracking.ros import convert
from region_tracking.ros.guarded_node import GuardedNode
from region_tracking.ros.parameters import (add_combination_check, declare_parameters, param_specs,
                                            ParameterError)
from region_tracking.ros.qos import MAP_QOS, RELIABLE_QOS, SENSOR_QOS
from region_tracking.ros.throttle import ThrottledWarnings
from region_tracking.runtime.spin import run_node
from region_tracking.sim.radio import parse_radio, Radio, RadioParams

POSE_TYPE = 'geometry_msgs/msg/PoseWithCovarianceStamped'
TARGETS_TYPE = 'geometry_msgs/msg/PoseArray'
#: Repeats of one warning (same key) are logged at most this often, s (wall time).
WARN_PERIOD = 5.0
#: News may start this many plans at once before max_replan_rate spaces them (token bucket).
REPLAN_BURST = 2
_TEAM_TOPIC = re.compile(r'^(.*)/team/(pose|targets)$')


#: The parameters: the algorithm's (PlannerConfig, with every strategy's) and the node's own.
PARAMS = param_specs(PlannerConfig, PlannerNodeConfig, RadioParams, FrameConfig)

_CONFIG_FIELDS = {f.name for f in dataclasses.fields(PlannerConfig)}


class PlannerNode(GuardedNode):
    """Thin rclpy wrapper around RegionPlanner and TeamState (see the module docstring)."""

    def __init__(self, **kwargs) -> None:
        """Declare parameters, build the planner, subscribe to own odometry, start timers."""
        super().__init__('planner', **kwargs)
        self.params = declare_parameters(self, PARAMS, on_change=self._on_params)
        add_combination_check(self, self.params, lambda values: self._config(values).validate())
        config = self._config(self.params)
        try:
            config.validate()
        except ValueError as error:
            raise ParameterError(str(error)) from error
        self.planner = RegionPlanner(config)
        #: The last accepted map (nav_msgs/OccupancyGrid on `map`), or None: open space.
        self.occupancy: Optional[OccupancyMap] = None
        self.team = self._team(config)
        ns = self.get_namespace()
        self.self_name = ns if ns else '/'
        self.frame = self.params['map_frame']
        self.goal_pub = self.create_publisher(PoseStamped, 'goal_pose', RELIABLE_QOS)
        self.urgency_pub = self.create_publisher(OccupancyGrid, 'planner/urgency', MAP_QOS)
        self.utility_pub = self.create_publisher(OccupancyGrid, 'planner/utility', MAP_QOS)
        self.create_subscription(Odometry, 'odometry/filtered', self._on_odometry, SENSOR_QOS)
        self.create_subscription(OccupancyGrid, 'map', self._on_map, MAP_QOS)
        self.team_subs: dict[str, Subscription] = {}
        self.heard: set[str] = set()
        self._warn = ThrottledWarnings(self.get_logger(), WARN_PERIOD)
        self.last_plan: Optional[Plan] = None
        self.last_reason: Optional[tuple] = None
        #: Each robot's last target set that was news, and the replan token bucket.
        self._known_targets: dict[str, np.ndarray] = {}
        self._tokens, self._tokens_at = float(REPLAN_BURST), -math.inf
        self.plan_timer: Optional[Timer] = None
        self.map_timer: Optional[Timer] = None
        self.replan_timer: Optional[Timer] = None
        self._start_timers()
        self.discovery_timer = self.create_timer(self.params['discovery_period'],
                                                 self._discover)
        self.radio = self._radio(self.params['radio'])
        self.get_logger().info(
            f'planner of {self.self_name}: strategy {config.strategy}, models '
            f'{config.robot_model}/{config.target_model}/{config.region_model}, bounds '
            f'{list(config.bounds)} at {config.grid_resolution} m')

    # Parameters ----------------------------------------------------------------------------
    @staticmethod
    def _config(values: dict) -> PlannerConfig:
        kwargs = {k: v for k, v in values.items() if k in _CONFIG_FIELDS}
        kwargs['bounds'] = tuple(float(v) for v in kwargs['bounds'])
        return PlannerConfig(**kwargs)

    @staticmethod
    def _team(config: PlannerConfig) -> TeamState:
        return TeamState(config.peer_timeout, config.merge_radius, config.comm_range,
                         bounds=config.bounds)

    def _on_params(self, changed: dict) -> None:
        config = self._config(self.params)
        self.planner = RegionPlanner(config)
        self.planner.set_map(self.occupancy)
        team = self._team(config)
        team.entries = self.team.entries
        self.team = team
        if {'update_rate', 'map_rate', 'max_replan_rate'} & set(changed):
            self._start_timers()
        if 'discovery_period' in changed:
            self.discovery_timer.cancel()
            self.destroy_timer(self.discovery_timer)
            self.discovery_timer = self.create_timer(changed['discovery_period'],
                                                     self._discover)
        self.last_reason = None
        self.get_logger().info(f'parameters changed: {changed}')

    def _start_timers(self) -> None:
        for timer in (self.plan_timer, self.map_timer, self.replan_timer):
            if timer is not None:
                timer.cancel()
                self.destroy_timer(timer)
        self.plan_timer = self.create_timer(1.0 / self.params['update_rate'], self._tick)
        # News sooner than 1 / max_replan_rate after the last plan waits on this (stopped)
        # timer, which plans once when it fires.
        replan = self.params['max_replan_rate']
        self.replan_timer = None
        if replan > 0:
            self.replan_timer = self.create_timer(1.0 / replan, self._on_replan_timer)
            self.replan_timer.cancel()
        rate = self.params['map_rate']
        self.map_timer = self.create_timer(1.0 / rate, self._publish_maps) if rate > 0 else None

    # Inputs --------------------------------------------------------------------------------
    def _on_map(self, msg: OccupancyGrid) -> None:
        """Plan on the map from now on (a malformed or wrong-frame map is dropped)."""
        if msg.header.frame_id != self.frame:
            self._warn(f'dropped map: frame {msg.header.frame_id!r}, expected {self.frame!r}')
            return
        try:
            occupancy = convert.occupancy_from_msg(msg)
        except ValueError as error:
            self._warn(f'dropped map: {error}')
            return
        self.occupancy = occupancy
        self.planner.set_map(occupancy)
        free = int((~occupancy.occupied).sum())
        self.get_logger().info(f'map {msg.info.width} x {msg.info.height} at '
                               f'{msg.info.resolution:g} m: planning around '
                               f'{occupancy.occupied.size - free} occupied cells')

    def _now(self) -> float:
        return convert.clock_seconds(self.get_clock())

    def _pose_in(self, name: str, frame: str, pose, covariance, source: str) -> None:
        if frame != self.frame:
            self._warn(f'dropped {source} of {name}: frame {frame!r}, expected {self.frame!r}')
            return
        p, q = pose.position, pose.orientation
        values = (p.x, p.y, q.x, q.y, q.z, q.w)
        if not all(math.isfinite(v) for v in values):
            self._warn(f'dropped {source} of {name}: non-finite pose')
            return
        xy_cov = convert.xy_covariance(covariance)
        if not np.isfinite(xy_cov).all():
            self._warn(f'dropped {source} of {name}: non-finite covariance')
            return
        cov: Optional[np.ndarray] = xy_cov
        if not xy_cov.any():
            cov = None          # an all-zero covariance means "not given" (REP 145 style)
        elif not valid_covariance(xy_cov):
            self._warn(f'dropped {source} of {name}: xy covariance is not symmetric positive '
                       f'semi-definite')
            return
        if not self.team.update_pose(name, convert.pose_2d(pose), cov, self._now()):
            self._warn(f'dropped {source} of {name}: pose ({p.x:.2f}, {p.y:.2f}) outside bounds '
                       f'{list(self.planner.config.bounds)}', key=f'{source} {name} bounds')

    def _on_odometry(self, msg: Odometry) -> None:
        self._pose_in(self.self_name, msg.header.frame_id, msg.pose.pose, msg.pose.covariance,
                      'odometry/filtered')

    # Simulation-only radio (sim/radio.py): teammates' messages wait, get lost or cut off ---
    def _radio(self, text: str):
        if not text.strip():
            return None
        try:
            config = parse_radio(text)
        except ValueError as error:
            raise ParameterError(f"parameter 'radio' {error}") from error
        self._radio_start = self._now()
        self.create_timer(0.05, self._radio_deliver)
        self.get_logger().warning(f'simulated radio on team messages: {config}')
        return Radio(config, seed=sum(self.self_name.encode()))

    def _radio_holds(self, name: str, handler, msg) -> bool:
        """Pass a teammate's message through the radio; True if it is not handled now."""
        if self.radio is None or name == self.self_name:
            return False
        self.radio.send(name.strip('/'), self.self_name.strip('/'),
                        self._now() - self._radio_start, (name, handler, msg))
        return True

    def _radio_deliver(self) -> None:
        for _, _, (name, handler, msg) in self.radio.receive(
                self.self_name.strip('/'), self._now() - self._radio_start):
            handler(name, msg, delivered=True)

    def _on_team_pose(self, name: str, msg: PoseWithCovarianceStamped,
                      delivered: bool = False) -> None:
        if not delivered and self._radio_holds(name, self._on_team_pose, msg):
            return
        self._note_teammate(name)
        self._pose_in(name, msg.header.frame_id, msg.pose.pose, msg.pose.covariance,
                      'team/pose')

    def _on_team_targets(self, name: str, msg: PoseArray, delivered: bool = False) -> None:
        if not delivered and self._radio_holds(name, self._on_team_targets, msg):
            return
        self._note_teammate(name)
        if msg.header.frame_id != self.frame:
            self._warn(f'dropped team/targets of {name}: frame {msg.header.frame_id!r}, '
                       f'expected {self.frame!r}')
            return
        xy = np.array([[p.position.x, p.position.y] for p in msg.poses], dtype=float)
        if not self.team.update_targets(name, xy.reshape(-1, 2), self._now()):
            self._warn(f'dropped team/targets of {name}: non-finite target position')
            return
        if self.team.last_dropped:
            self._warn(f'dropped {self.team.last_dropped} target(s) of {name} outside bounds',
                       key=f'targets {name} bounds')
        if self._is_news(name, xy.reshape(-1, 2)):
            self._on_news()

    def _is_news(self, name: str, xy: np.ndarray) -> bool:
        """
        Return True when name's targets differ from the last set that was news for it.

        A different count, or any target half a grid cell or more from where it was: a
        smaller shift (a moving target between two reports, localisation noise) cannot
        move the goal by a cell, and update_rate replans anyway.
        """
        known = self._known_targets.get(name)
        if known is not None and known.shape == xy.shape and (
                xy.size == 0 or np.abs(xy - known).max()
                < 0.5 * self.planner.config.grid_resolution):
            return False
        self._known_targets[name] = xy.copy()
        return True

    def _take_token(self) -> bool:
        """Refill the bucket (max_replan_rate per s, up to REPLAN_BURST); take one if there."""
        now = self._now()
        elapsed = max(0.0, now - self._tokens_at)
        self._tokens = min(float(REPLAN_BURST),
                           self._tokens + elapsed * self.params['max_replan_rate'])
        self._tokens_at = now
        if self._tokens >= 1.0:
            self._tokens -= 1.0
            return True
        return False

    def _on_news(self) -> None:
        """Plan now on new team information, or as soon as max_replan_rate allows."""
        if self.replan_timer is None:
            return                          # max_replan_rate 0: plan at update_rate only
        if self._take_token():
            self._tick()
        elif self.replan_timer.is_canceled():
            self.replan_timer.reset()       # fires once, 1 / max_replan_rate from now

    def _on_replan_timer(self) -> None:
        if self.replan_timer is not None:
            self.replan_timer.cancel()
        if not self._take_token():
            self._tokens = 0.0              # it waited 1 / max_replan_rate: spend the refill
        self._tick()

    def _note_teammate(self, name: str) -> None:
        if name not in self.heard:
            self.heard.add(name)
            if name != self.self_name:
                self.get_logger().info(f'teammate {name} heard')

    # Discovery -----------------------------------------------------------------------------
    def _discover(self) -> None:
        try:
            topics = self.get_topic_names_and_types()
        except Exception as error:  # noqa: B902 - a graph query failing must not kill us
            self._warn(f'graph query failed: {error}')
            return
        for topic, types in topics:
            match = _TEAM_TOPIC.match(topic)
            if not match or topic in self.team_subs:
                continue
            name, kind = match.group(1) or '/', match.group(2)
            wanted = POSE_TYPE if kind == 'pose' else TARGETS_TYPE
            if wanted not in types:
                self._warn(f'ignored {topic}: type {types}, expected {wanted}')
                continue
            if self.count_publishers(topic) == 0:
                continue
            if kind == 'pose':
                sub = self.create_subscription(
                    PoseWithCovarianceStamped, topic,
                    lambda msg, n=name: self._on_team_pose(n, msg), RELIABLE_QOS)
            else:
                sub = self.create_subscription(
                    PoseArray, topic, lambda msg, n=name: self._on_team_targets(n, msg),
                    RELIABLE_QOS)
            self.team_subs[topic] = sub
            if name == self.self_name:  # our own broadcast: a fallback for our own pose
                self.get_logger().info(f'subscribed to our own {topic}')
            else:
                self.get_logger().info(f'discovered teammate {name}: subscribed to {topic}')
        for topic in list(self.team_subs):
            if self.count_publishers(topic) == 0:
                self.destroy_subscription(self.team_subs.pop(topic))
                self.get_logger().info(f'{topic} has no publisher any more: unsubscribed')

    # Outputs -------------------------------------------------------------------------------
    def _tick(self) -> None:
        now = self._now()
        if self.plan_timer is not None:
            self.plan_timer.reset()         # update_rate is the least rate, counted from here
        for name in self.team.expire(now):
            self.heard.discard(name)
            self._known_targets.pop(name, None)     # no per-peer state outlives the peer
            self.get_logger().info(f'forgot {name}: silent for more than '
                                   f'{self.planner.config.peer_timeout} s')
        try:
            plan = self.planner.plan(self.self_name, self.team, now)
        except LookupError:
            self._warn('no fresh own pose (odometry/filtered or team/pose): no goal')
            return
        except Exception as error:  # noqa: B902 - never die in a callback; never publish junk
            self._warn(f'planning failed, no goal: {error!r}', key='plan failed')
            return
        goal = plan.goal
        if not goal.is_finite():
            self._warn(f'planner produced a non-finite goal {goal}: not published')
            return
        self.last_plan = plan
        msg = PoseStamped()
        msg.header.stamp = self.get_clock().now().to_msg()
        msg.header.frame_id = self.frame
        convert.set_pose(msg.pose, goal.x, goal.y, goal.yaw)
        self.goal_pub.publish(msg)
        summary = (plan.strategy, plan.reason, plan.robots, plan.targets)
        if summary != self.last_reason:
            self.last_reason = summary
            self.get_logger().info(
                f'goal ({goal.x:.2f}, {goal.y:.2f}) [{plan.strategy}: {plan.reason}; '
                f'{plan.robots} robot(s), {plan.targets} target(s)]')

    def _grid_msg(self, field: np.ndarray) -> OccupancyGrid:
        top = float(np.max(field)) if field.size else 0.0
        if math.isfinite(top) and top > 0.0:
            scaled = np.clip(np.rint(100.0 * field / top), 0, 100).astype(np.int8)
        else:
            scaled = np.zeros(field.shape, dtype=np.int8)
        return convert.grid_msg(self.planner.grid, scaled, self.frame,
                                self.get_clock().now().to_msg())

    def _publish_maps(self) -> None:
        plan = self.last_plan
        if (plan is None or plan.urgency is None or plan.utility is None
                or plan.urgency.shape != self.planner.grid.shape):
            return
        self.urgency_pub.publish(self._grid_msg(plan.urgency))
        self.utility_pub.publish(self._grid_msg(plan.utility))


def main(args=None):
    """Run the planner node."""
    return run_node(PlannerNode, args)


if __name__ == '__main__':
    raise SystemExit(main())
