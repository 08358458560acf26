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
TF per REP 105 without tf2_ros: tf2_msgs/TFMessage on /tf and /tf_static.

tf2_ros is not on PyPI, but broadcasting needs only the message: /tf with tf2_ros's
broadcaster QoS (reliable, volatile, depth 100) and /tf_static with its static one
(reliable, transient local, depth 1, every static transform of the node in one message).
Where tf2_msgs cannot be imported (a venv from PyPI wheels alone) the broadcasters do
nothing and the process says so once. Frame names come from
:mod:`region_tracking.core.frames`; the frame maths (map -> odom) from core/geometry.py.
"""

from __future__ import annotations

from typing import Iterable, Optional

from geometry_msgs.msg import TransformStamped
from rclpy.node import Node
from rclpy.qos import QoSDurabilityPolicy, QoSHistoryPolicy, QoSProfile, QoSReliabilityPolicy
from region_tracking.core.geometry import Pose2D, quaternion_from_yaw

try:
    from tf2_msgs.msg import TFMessage
except ImportError:  # a venv from PyPI alone: no tf2_msgs wheel
    TFMessage = None

#: tf2_ros TransformBroadcaster's QoS.
TF_QOS = QoSProfile(history=QoSHistoryPolicy.KEEP_LAST, depth=100,
                    reliability=QoSReliabilityPolicy.RELIABLE,
                    durability=QoSDurabilityPolicy.VOLATILE)
#: tf2_ros StaticTransformBroadcaster's QoS (latched).
TF_STATIC_QOS = QoSProfile(history=QoSHistoryPolicy.KEEP_LAST, depth=1,
                           reliability=QoSReliabilityPolicy.RELIABLE,
                           durability=QoSDurabilityPolicy.TRANSIENT_LOCAL)

#: tf2_ros StaticTransformListener's QoS: latched, deep enough for every robot's mounts.
TF_STATIC_LISTENER_QOS = QoSProfile(history=QoSHistoryPolicy.KEEP_LAST, depth=100,
                                    reliability=QoSReliabilityPolicy.RELIABLE,
                                    durability=QoSDurabilityPolicy.TRANSIENT_LOCAL)

_told = False


def available(node: Optional[Node] = None) -> bool:
    """Return True when tf2_msgs imports; else say so once per process (on node's logger)."""
    global _told
    if TFMessage is None and node is not None and not _told:
        _told = True
        node.get_logger().warning(
            'tf2_msgs cannot be imported (no ROS install, no ros2-cli kit): running without '
            'TF on /tf and /tf_static; odometry and poses are published as usual')
    return TFMessage is not None


def transform(parent: str, child: str, stamp, pose: Pose2D) -> TransformStamped:
    """Return the TransformStamped parent -> child for a planar pose of child in parent."""
    msg = TransformStamped()
    msg.header.stamp = stamp
    msg.header.frame_id = parent
    msg.child_frame_id = child
    msg.transform.translation.x = float(pose.x)
    msg.transform.translation.y = float(pose.y)
    (msg.transform.rotation.x, msg.transform.rotation.y, msg.transform.rotation.z,
     msg.transform.rotation.w) = quaternion_from_yaw(float(pose.yaw))
    return msg


class TfBroadcaster:
    """Publish transforms on /tf (a no-op without tf2_msgs)."""

    def __init__(self, node: Node) -> None:
        """Create the /tf publisher on node when tf2_msgs is there."""
        self._pub = (node.create_publisher(TFMessage, '/tf', TF_QOS)
                     if available(node) else None)

    @property
    def enabled(self) -> bool:
        """Return True when transforms are really published."""
        return self._pub is not None

    def send(self, transforms: Iterable[TransformStamped]) -> None:
        """Publish transforms in one TFMessage."""
        if self._pub is not None:
            self._pub.publish(TFMessage(transforms=list(transforms)))


class StaticTfBroadcaster:
    """Publish static transforms on /tf_static, latched; each send adds to the node's set."""

    def __init__(self, node: Node) -> None:
        """Create the /tf_static publisher on node when tf2_msgs is there."""
        self._pub = (node.create_publisher(TFMessage, '/tf_static', TF_STATIC_QOS)
                     if available(node) else None)
        self._sent: dict = {}

    def send(self, transforms: Iterable[TransformStamped]) -> None:
        """Add (or replace, by child frame) transforms and publish the whole set."""
        for item in transforms:
            self._sent[item.child_frame_id] = item
        if self._pub is not None:
            self._pub.publish(TFMessage(transforms=list(self._sent.values())))

    def remove(self, child_frames: Iterable[str]) -> None:
        """Drop transforms by child frame (a robot leaving the sim) and publish the rest."""
        for child in child_frames:
            self._sent.pop(child, None)
        if self._pub is not None:
            self._pub.publish(TFMessage(transforms=list(self._sent.values())))
