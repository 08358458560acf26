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
The `team_link` node: radio mode's one way between a robot's own graph and its team.

In radio mode the robot's nodes run on a robot-local graph (runtime/team_participant.py);
this node is the only thing of the robot on the team's domain, through a team participant
of its own (a second context, one node, nothing else announced):

- **out**: the robot's own ``team/pose`` and ``team/targets`` (from its tracker_adapter, on
  the local graph) become one report (core/team_report.py, 48 + 8 bytes a target) on
  ``/team/reports`` (std_msgs/UInt8MultiArray; best effort, keep last 1), at most
  ``max_report_rate`` a second and within the link budget (core/team_link.py): a full link
  lowers the rate, then drops the farthest targets; a report not due yet is replaced by the
  next one, never queued. With ``named_topics`` the same messages, as they are, also go on
  ``/<robot>/team/pose`` and ``/<robot>/team/targets`` of the team domain (reliable, keep
  last 1) while something there subscribes (a base station's ``ros2 topic echo``,
  ``live_view``, ``record``).
- **in**: each teammate's report becomes ``/<teammate>/team/pose``
  (PoseWithCovarianceStamped: x, y, yaw, the x/y covariance block and the yaw variance) and
  ``/<teammate>/team/targets`` (PoseArray, x and y) on the local graph, where the planner
  finds them by name as in the flat mode. Garbled or foreign reports are dropped with a
  throttled warning.

A teammate's topics appear on the local graph as soon as its team_link is in the team's
graph, before its first report, so the planner has subscribed by the time reports come; they
stay when it goes quiet (the planner forgets a silent teammate after its peer_timeout), so a
robot back in range is heard with its first report. The robot process (``robot --radio``)
makes the team participant first, so it discovers the team while the other nodes are built,
and hands this node the robot's own topics in-process; ``ros2 launch ... radio:=true`` runs
it as a process of its own (:func:`main`).
"""

from __future__ import annotations

import math
import sys
import time
from typing import Callable, Optional

from geometry_msgs.msg import PoseArray, PoseWithCovarianceStamped
import numpy as np
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from region_tracking.core import team_link, team_report
from region_tracking.core.frames import FrameConfig
from region_tracking.core.team_link import TeamLinkConfig
from region_tracking.ros import convert
from region_tracking.ros.guarded_node import GuardedNode
from region_tracking.ros.parameters import (add_combination_check, declare_parameters,
                                            param_specs, ParameterError, validate_config)
from region_tracking.ros.qos import RELIABLE_QOS
from region_tracking.ros.throttle import ThrottledWarnings
from region_tracking.runtime import team_participant
from std_msgs.msg import UInt8MultiArray

REPORTS_TOPIC = team_participant.REPORTS_TOPIC
#: Repeats of one warning are logged at most this often, s.
WARN_PERIOD = 5.0
#: An own pose older than this (steady s) when the targets come is not put in the report.
POSE_FRESH = 1.0
#: A teammate whose last report is older than this counts no more in the unicast copies, s.
TEAMMATE_TIMEOUT = 10.0
#: How often a report that waits for the link is looked at, s.
FLUSH_PERIOD = 0.05
#: How often the team graph is looked at for teammates' team_link nodes, s.
GRAPH_PERIOD = 0.25
#: On a limited link, reports go at min_report_rate this long after this robot started or
#: the team graph gained a team_link (discovery first: core/team_link.py, rule 5), s.
DISCOVERY_HOLD = 10.0

PARAMS = param_specs(TeamLinkConfig, FrameConfig)


def wire_qos(reliable: bool, depth: int = 1) -> QoSProfile:
    """Return the QoS of /team/reports: keep last depth, best effort (or reliable)."""
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=depth,
                      reliability=(ReliabilityPolicy.RELIABLE if reliable
                                   else ReliabilityPolicy.BEST_EFFORT),
                      durability=DurabilityPolicy.VOLATILE)


#: Readers of the shared topic keep more than one: the samples of every teammate share its
#: one instance (a keyless topic), and two that arrive together must both be taken.
READER_DEPTH = 32
#: /<robot>/team/* on the team domain, for base stations: any reader matches, no backlog.
NAMED_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1,
                       reliability=ReliabilityPolicy.RELIABLE,
                       durability=DurabilityPolicy.VOLATILE)


def pose_values(msg: PoseWithCovarianceStamped) -> tuple:
    """Return (x, y, yaw, cov_xx, cov_xy, cov_yy, cov_yawyaw) of a team/pose message."""
    position, cov = msg.pose.pose.position, msg.pose.covariance
    return (position.x, position.y, convert.checked_yaw(msg.pose.pose), cov[0], cov[1],
            cov[7], cov[35])


def pose_message(report: team_report.Report, frame: str) -> PoseWithCovarianceStamped:
    """Return the team/pose message of a teammate's report (which has a pose)."""
    assert report.pose is not None
    x, y, yaw, cxx, cxy, cyy, cyaw = report.pose
    msg = PoseWithCovarianceStamped()
    msg.header.stamp.sec, msg.header.stamp.nanosec = report.sec, report.nanosec
    msg.header.frame_id = frame
    convert.set_pose(msg.pose.pose, x, y, yaw)
    cov = [0.0] * 36
    cov[0], cov[1], cov[6], cov[7], cov[35] = cxx, cxy, cxy, cyy, cyaw
    msg.pose.covariance = cov
    return msg


def targets_message(report: team_report.Report, frame: str) -> PoseArray:
    """Return the team/targets message of a teammate's report."""
    msg = PoseArray()
    msg.header.stamp.sec, msg.header.stamp.nanosec = report.sec, report.nanosec
    msg.header.frame_id = frame
    msg.poses = [convert.pose_msg(float(x), float(y), 0.0) for x, y in report.targets]
    return msg


class TeamEndpoints:
    """
    The team link's endpoints on the team participant, made right after its node.

    Made then (``open_team(..., TeamEndpoints)``), they are in the participant's graph
    before any teammate has discovered it, so teammates learn of them with the participant:
    every endpoint made later is one more ros_discovery_info update to every teammate (a
    reliable DATA with its heartbeats and acknowledgements: a third of a join's discovery
    bytes on Fast DDS, docs/deployment.md). The defaults are config/team_link.yaml's; a
    TeamLinkNode whose parameters differ makes its own (:meth:`fits`).
    """

    def __init__(self, node: Node, reliable: bool = False, named_topics: bool = True) -> None:
        self.node = node
        self.reliable, self.named_topics = reliable, named_topics
        self._on_report: Optional[Callable[[UInt8MultiArray], None]] = None
        self.reports = node.create_publisher(UInt8MultiArray, REPORTS_TOPIC, wire_qos(reliable))
        self.subscription = node.create_subscription(
            UInt8MultiArray, REPORTS_TOPIC, self._deliver, wire_qos(reliable, READER_DEPTH))
        self.named_pose = self.named_targets = None
        if named_topics:
            self.named_pose = node.create_publisher(PoseWithCovarianceStamped, 'team/pose',
                                                    NAMED_QOS)
            self.named_targets = node.create_publisher(PoseArray, 'team/targets', NAMED_QOS)

    def fits(self, reliable: bool, named_topics: bool) -> bool:
        """Return True if these endpoints have the QoS and topics of these parameters."""
        return (self.reliable, self.named_topics) == (reliable, named_topics)

    def deliver_to(self, on_report: Callable[[UInt8MultiArray], None]) -> None:
        """Hand every report from now on to on_report (until then they are dropped)."""
        self._on_report = on_report

    def _deliver(self, msg: UInt8MultiArray) -> None:
        if self._on_report is not None:
            self._on_report(msg)

    def destroy(self) -> None:
        """Destroy the endpoints (parameters that ask for others)."""
        for publisher in (self.reports, self.named_pose, self.named_targets):
            if publisher is not None:
                self.node.destroy_publisher(publisher)
        self.node.destroy_subscription(self.subscription)


class _Mirror:
    """One teammate on the local graph: its two topics, published by this node."""

    def __init__(self, node: 'TeamLinkNode', name: str) -> None:
        self.pose = node.create_publisher(PoseWithCovarianceStamped, f'{name}/team/pose',
                                          RELIABLE_QOS)
        self.targets = node.create_publisher(PoseArray, f'{name}/team/targets', RELIABLE_QOS)
        self.heard = -math.inf


class TeamLinkNode(GuardedNode):
    """The local end of the team link, with the team participant it is given (docstring)."""

    def __init__(self, team: team_participant.TeamParticipant, **kwargs) -> None:
        super().__init__('team_link', **kwargs)
        self._warn = ThrottledWarnings(self.get_logger(), WARN_PERIOD)
        self.params = declare_parameters(self, PARAMS)
        add_combination_check(self, self.params, validate_config(TeamLinkConfig))
        self.frame = self.params['map_frame']
        self.name = self.get_namespace()
        if not team_report.valid_name(self.name):
            raise ParameterError(f'team_link: the robot namespace {self.name!r} cannot name '
                                 f'a report (a namespace such as /robot1, at most '
                                 f'{team_report.MAX_NAME} bytes)')
        if team.node.get_namespace() != self.name:
            raise ParameterError(f'team_link: the team participant is of '
                                 f'{team.node.get_namespace()}, this node of {self.name}')
        self.team = team
        self.network = team.network
        #: Reports go by multicast (one copy) unless the radio drops it or the RMW cannot.
        self.unicast = not (self.network.multicast
                            and team_participant.data_multicast(team.rmw))
        self.steady = Clock(clock_type=ClockType.STEADY_TIME)
        reliable = bool(self.params['reliable'])
        node = team.node
        transport = kwargs.get('same_process')
        if transport is not None:   # its own reports must not come back: not a lost pair
            transport.exempt(node)
        named_topics = bool(self.params['named_topics'])
        endpoints = team.endpoints
        if not (isinstance(endpoints, TeamEndpoints) and endpoints.fits(reliable, named_topics)):
            if isinstance(endpoints, TeamEndpoints):
                endpoints.destroy()
            endpoints = team.endpoints = TeamEndpoints(node, reliable, named_topics)
        endpoints.deliver_to(self._on_report)
        self.report_pub = endpoints.reports
        self.named_pose, self.named_targets = endpoints.named_pose, endpoints.named_targets
        self.mirrors: dict[str, _Mirror] = {}
        self._own_pose: Optional[PoseWithCovarianceStamped] = None
        self._own_pose_at = -math.inf
        self._pending: Optional[tuple] = None           # (targets msg, pose msg or None)
        self.pacer = team_link.Pacer()
        self.sent = 0
        self.degraded = False
        self._flush_timer = self.create_timer(FLUSH_PERIOD, self._flush, clock=self.steady)
        self._flush_timer.cancel()
        self._team_links: frozenset = frozenset()
        self._hold_until = time.monotonic() + DISCOVERY_HOLD
        self.create_timer(GRAPH_PERIOD, self._watch_team, clock=self.steady)
        # the robot's own team topics: from its tracker_adapter (same-process in `robot`)
        self.create_subscription(PoseWithCovarianceStamped, 'team/pose', self._on_own_pose,
                                 RELIABLE_QOS)
        self.create_subscription(PoseArray, 'team/targets', self._on_own_targets, RELIABLE_QOS)
        self.get_logger().info(
            f'team link of {self.name}: team domain {self.network.domain} '
            f'({self.network.discovery_range}'
            + (f', static peers {";".join(self.network.static_peers)}'
               if self.network.static_peers else '')
            + f'), reports by {"unicast" if self.unicast else "multicast"} on {REPORTS_TOPIC}'
            f' at most {self.params["max_report_rate"]:g} Hz'
            + (f' within {self.params["link_rate"]:g} bit/s x {self.params["link_share"]:g}'
               if self.params['link_rate'] > 0 else '')
            + f"; this robot's own graph on domain {self.context.get_domain_id()}")

    def nodes(self) -> list[Node]:
        """Return the nodes an executor must spin for the link: this one and the team node."""
        return [self, self.team.node]

    def _watch_team(self) -> None:
        """Mirror every team_link of the team graph before its first report comes."""
        try:
            found = self.team.node.get_node_names_and_namespaces()
        except Exception as error:  # noqa: B902 - a graph query failing must not kill us
            self._warn(f'team graph query failed: {error}')
            return
        links = frozenset(namespace for node_name, namespace in found
                          if node_name == 'team_link' and namespace != self.name)
        if links - self._team_links:            # a teammate joined or came back
            self._hold_until = time.monotonic() + DISCOVERY_HOLD
        self._team_links = links
        for namespace in links:
            self._mirror(namespace)

    def _mirror(self, name: str) -> Optional[_Mirror]:
        """Return the mirror of teammate name, made if new (None: too many teammates)."""
        mirror = self.mirrors.get(name)
        if mirror is None:
            if not team_report.valid_name(name):
                return None
            if len(self.mirrors) >= self.params['max_teammates']:
                self._warn(f'teammate {name} not passed on: already {len(self.mirrors)} '
                           'teammates (max_teammates)')
                return None
            mirror = self.mirrors[name] = _Mirror(self, name)
            self.get_logger().info(f'teammate {name} on the team link: its team/pose and '
                                   "team/targets are on this robot's graph now")
        return mirror

    # out -----------------------------------------------------------------------------------
    def _on_own_pose(self, msg: PoseWithCovarianceStamped) -> None:
        if msg.header.frame_id != self.frame:
            self._warn(f'own team/pose in frame {msg.header.frame_id!r}, not {self.frame!r}: '
                       'not reported')
            return
        self._own_pose, self._own_pose_at = msg, time.monotonic()
        if self.named_pose is not None and self.named_pose.get_subscription_count() > 0:
            self.named_pose.publish(msg)

    def _on_own_targets(self, msg: PoseArray) -> None:
        if msg.header.frame_id != self.frame:
            self._warn(f'own team/targets in frame {msg.header.frame_id!r}, not '
                       f'{self.frame!r}: not reported')
            return
        if self.named_targets is not None and self.named_targets.get_subscription_count() > 0:
            self.named_targets.publish(msg)
        pose = self._own_pose if time.monotonic() - self._own_pose_at <= POSE_FRESH else None
        self._pending = (msg, pose)
        self._flush()

    def _plan(self, targets: int) -> team_link.LinkPlan:
        teammates = sum(1 for m in self.mirrors.values()
                        if time.monotonic() - m.heard <= TEAMMATE_TIMEOUT)
        copies = team_link.copies_for(self.params['report_copies'], self.unicast, teammates)
        return team_link.plan(self.name, targets, copies, self.unicast,
                              team_link.budget_bytes(self.params['link_rate'],
                                                     self.params['link_share']),
                              self.params['max_report_rate'], self.params['min_report_rate'],
                              hold=time.monotonic() < self._hold_until)

    def _flush(self) -> None:
        """Send the waiting report if the link allows it now; else look again shortly."""
        if self._pending is None:
            self._flush_timer.cancel()
            return
        targets_msg, pose_msg = self._pending
        plan = self._plan(len(targets_msg.poses))
        now = time.monotonic()
        if self.pacer.wait(now, plan.interval) > 0.0:
            if self._flush_timer.is_canceled():
                self._flush_timer.reset()
            return
        self._flush_timer.cancel()
        self._pending = None
        self._send(targets_msg, pose_msg, plan)
        self.pacer.sent(now)

    def _send(self, targets_msg: PoseArray, pose_msg: Optional[PoseWithCovarianceStamped],
              plan: team_link.LinkPlan) -> None:
        if plan.degraded != self.degraded:
            self.degraded = plan.degraded
            if plan.degraded:
                self.get_logger().warning(
                    f'the link is full: even a report without targets does not fit '
                    f'{self.params["min_report_rate"]:g} times a second; reporting at '
                    f'{plan.rate:.2f} Hz')
        xy = np.array([[p.position.x, p.position.y] for p in targets_msg.poses],
                      dtype=float).reshape(-1, 2)
        pose = None
        if pose_msg is not None:
            try:
                pose = pose_values(pose_msg)
            except ValueError as error:
                self._warn(f'own team/pose not reported: {error}')
        own = None if pose is None else pose[:2]
        if plan.max_targets < len(xy):
            self._warn(f'link full: {len(xy) - plan.max_targets} farthest of {len(xy)} '
                       'targets left out of the report')
        xy = team_link.targets_by_priority(xy, own)[:plan.max_targets]
        stamp = targets_msg.header.stamp
        try:
            data = team_report.encode(team_report.Report(self.name, stamp.sec, stamp.nanosec,
                                                         pose, xy))
        except ValueError as error:
            self._warn(f'report not sent: {error}')
            return
        self.report_pub.publish(UInt8MultiArray(data=data))
        self.sent += 1

    # in ------------------------------------------------------------------------------------
    def _on_report(self, msg: UInt8MultiArray) -> None:
        try:
            report = team_report.decode(bytes(msg.data))
        except ValueError as error:
            self._warn(f'{REPORTS_TOPIC}: dropped a message that is not a team report '
                       f'({error})')
            return
        if report.name == self.name:
            return              # our own (an RMW that delivers a participant's own samples)
        mirror = self._mirror(report.name)
        if mirror is None:
            return
        mirror.heard = time.monotonic()
        if report.pose is not None:
            mirror.pose.publish(pose_message(report, self.frame))
        mirror.targets.publish(targets_message(report, self.frame))


def main(args=None) -> int:
    """
    Run the team link as a process of its own (``ros2 launch ... radio:=true`` does).

        team_link [--local-domain N] [--local-peers A;B] --ros-args -r __ns:=/robot1

    The environment is the team's network, as for ``robot --radio``.
    """
    import argparse
    import rclpy
    from region_tracking.nodes.robot import ros_arguments
    from region_tracking.runtime.exit import finish
    from region_tracking.runtime.spin import spin_nodes
    from region_tracking.runtime.stop import init
    from region_tracking.runtime.teardown import teardown
    argv = sys.argv if args is None else ['team_link'] + list(args)
    parser = argparse.ArgumentParser(prog='team_link',
                                     description=__doc__.strip().splitlines()[0])
    team_participant.add_local_arguments(parser)
    options = parser.parse_args(rclpy.utilities.remove_ros_args(argv)[1:])
    try:
        radio = team_participant.RadioProcess(options.local_domain, options.local_peers)
    except ValueError as error:
        print(f'[FATAL] team_link: {error}', file=sys.stderr)
        return 2
    with radio.local_environment():
        stop = init(argv)
    team = None
    link: Optional[TeamLinkNode] = None
    try:
        # one node of its own graph, no same-process pairs: the robot's endpoints may match
        with team_participant.first_participants(radio, 'a process of its own'):
            team = radio.open_team(team_participant.namespace_of(ros_arguments(argv)),
                                   GuardedNode, TeamEndpoints)
            link = TeamLinkNode(team)
    except (ParameterError, ValueError) as error:
        print(f'[FATAL] {error}', file=sys.stderr)
        teardown(([link] if link else []) + ([team.node] if team else []))
        if team is not None:
            team.close()
        return 2
    except BaseException:
        teardown(([link] if link else []) + ([team.node] if team else []))
        if team is not None:
            team.close()
        raise
    try:
        spin_nodes(link.nodes(), stop)
    finally:
        team.close()
    return finish(0, args, stop)


if __name__ == '__main__':
    sys.exit(main())
