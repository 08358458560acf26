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
Test probe for the planner: play teammates, own odometry, or set the planner's parameters.

    python test/processes/probe_planner.py team SPEC_JSON
    python test/processes/probe_planner.py set NODE PARAMS_JSON

SPEC_JSON: {"rate": 5, "robots": [{"name": "/r1", "pose": [x, y], "cov": 0.25,
"frame": "map", "targets": [[x, y], ...], "targets_frame": "map", "odometry": false,
"start": 0.0, "stop": null, "clock_offset": 0.0}, ...]}. Each robot's publishers are created
at `start` s and destroyed at `stop` s after the probe starts (so they join and leave the ROS
graph); with "odometry": true the robot publishes <name>/odometry/filtered instead of its team
topics; clock_offset (s) shifts the robot's stamps (its clock ahead > 0, behind < 0).
NaN is written as NaN in the JSON. `team` prints 'probe: start NAME' / 'probe: stop NAME'.

`set` sets parameters on NODE (e.g. /r3/planner) and prints 'set NAME ok' or
'set NAME refused: REASON' for each, then exits 0.
"""

import json
import sys
import time

from geometry_msgs.msg import Pose, PoseArray, PoseWithCovarianceStamped
from nav_msgs.msg import Odometry
from rcl_interfaces.srv import SetParameters
import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.parameter import Parameter
from rclpy.qos import QoSProfile, QoSReliabilityPolicy
from rclpy.time import Time

RELIABLE = QoSProfile(depth=10, reliability=QoSReliabilityPolicy.RELIABLE)


class Robot:
    """One played robot: its publishers exist between start and stop."""

    def __init__(self, spec: dict) -> None:
        self.spec = spec
        self.name = spec['name'].rstrip('/')
        self.publishers = []

    def open(self, node) -> None:  # noqa: A003 - mirrors the spec's words
        """Create the publishers."""
        if self.spec.get('odometry'):
            self.publishers = [node.create_publisher(Odometry, f'{self.name}/odometry/filtered',
                                                     RELIABLE)]
        else:
            self.publishers = [
                node.create_publisher(PoseWithCovarianceStamped, f'{self.name}/team/pose',
                                      RELIABLE),
                node.create_publisher(PoseArray, f'{self.name}/team/targets', RELIABLE)]

    def close(self, node) -> None:
        """Destroy the publishers."""
        for publisher in self.publishers:
            node.destroy_publisher(publisher)
        self.publishers = []

    def publish(self, node) -> None:
        """Publish one pose (and target list) message."""
        spec = self.spec
        # "clock_offset": s this robot's clock is ahead (> 0) or behind (< 0) the others'
        offset_ns = int(float(spec.get('clock_offset', 0.0)) * 1e9)
        stamp = Time(nanoseconds=max(0, node.get_clock().now().nanoseconds + offset_ns)).to_msg()
        x, y = spec['pose']
        cov = [0.0] * 36
        cov[0] = cov[7] = float(spec.get('cov', 0.25))
        if spec.get('odometry'):
            msg = Odometry()
            msg.header.stamp, msg.header.frame_id = stamp, spec.get('frame', 'map')
            msg.child_frame_id = 'base_link'
            msg.pose.pose.position.x, msg.pose.pose.position.y = float(x), float(y)
            msg.pose.pose.orientation.w = 1.0
            msg.pose.covariance = cov
            self.publishers[0].publish(msg)
            return
        msg = PoseWithCovarianceStamped()
        msg.header.stamp, msg.header.frame_id = stamp, spec.get('frame', 'map')
        msg.pose.pose.position.x, msg.pose.pose.position.y = float(x), float(y)
        msg.pose.pose.orientation.w = 1.0
        msg.pose.covariance = cov
        self.publishers[0].publish(msg)
        targets = PoseArray()
        targets.header.stamp = stamp
        targets.header.frame_id = spec.get('targets_frame', 'map')
        for tx, ty in spec.get('targets', []):
            pose = Pose()
            pose.position.x, pose.position.y = float(tx), float(ty)
            pose.orientation.w = 1.0
            targets.poses.append(pose)
        self.publishers[1].publish(targets)


def play_team(spec: dict) -> None:
    """Publish the robots of spec at spec['rate'] until interrupted."""
    node = rclpy.create_node('planner_probe', start_parameter_services=False)
    robots = [Robot(r) for r in spec['robots']]
    began = time.monotonic()

    def tick():
        elapsed = time.monotonic() - began
        for robot in robots:
            start, stop = robot.spec.get('start', 0.0), robot.spec.get('stop')
            active = elapsed >= start and (stop is None or elapsed < stop)
            if active and not robot.publishers:
                robot.open(node)
                print(f'probe: start {robot.name}', flush=True)
            elif not active and robot.publishers:
                robot.close(node)
                print(f'probe: stop {robot.name}', flush=True)
            if robot.publishers:
                robot.publish(node)

    node.create_timer(1.0 / float(spec.get('rate', 5.0)), tick)
    try:
        rclpy.spin(node)
    finally:
        node.destroy_node()


def set_params(target: str, values: dict) -> None:
    """Set values on node target through its set_parameters service; print the outcome."""
    node = rclpy.create_node('planner_probe_set', start_parameter_services=False)
    client = node.create_client(SetParameters, f'{target}/set_parameters')
    if not client.wait_for_service(timeout_sec=60.0):
        print(f'no service {target}/set_parameters', flush=True)
        raise SystemExit(1)
    request = SetParameters.Request()
    names = list(values)
    request.parameters = [Parameter(n, value=values[n]).to_parameter_msg() for n in names]
    future = client.call_async(request)
    rclpy.spin_until_future_complete(node, future, timeout_sec=60.0)
    if future.result() is None:
        print('set_parameters timed out', flush=True)
        raise SystemExit(1)
    for name, result in zip(names, future.result().results):
        if result.successful:
            print(f'set {name} ok', flush=True)
        else:
            print(f'set {name} refused: {result.reason}', flush=True)
    node.destroy_node()


def main() -> int:
    """Run one sub-command."""
    argv = rclpy.utilities.remove_ros_args(sys.argv)
    rclpy.init(args=sys.argv)
    try:
        if argv[1] == 'team':
            play_team(json.loads(argv[2]))
        elif argv[1] == 'set':
            set_params(argv[2], json.loads(argv[3]))
        else:
            raise SystemExit(f'unknown sub-command {argv[1]!r}')
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
