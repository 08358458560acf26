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
The QoS profiles of every topic of the package, per REP 2003.

Sensor drivers (the RMP driver, the sim's sensors) publish with the default profile
(reliable, volatile), so a default-QoS subscriber (many tools, Nav2) gets the data; consumers
subscribe with the sensor-data profile (best effort matches a reliable publisher too); maps
are reliable and transient local; commands, goals and team topics are reliable.
"""

from rclpy.qos import (qos_profile_sensor_data, QoSDurabilityPolicy, QoSHistoryPolicy,
                       QoSProfile, QoSReliabilityPolicy)

#: Subscribing to sensor streams (gps/fix, imu/data, odom, scan, detections): best effort.
SENSOR_QOS = qos_profile_sensor_data
#: Publishing sensor streams (drivers, sim sensors): the default profile, reliable, depth 10.
DRIVER_QOS = QoSProfile(
    history=QoSHistoryPolicy.KEEP_LAST, depth=10,
    reliability=QoSReliabilityPolicy.RELIABLE, durability=QoSDurabilityPolicy.VOLATILE)
#: Commands, goals and team topics: reliable, small depth, volatile.
RELIABLE_QOS = QoSProfile(
    history=QoSHistoryPolicy.KEEP_LAST, depth=10,
    reliability=QoSReliabilityPolicy.RELIABLE, durability=QoSDurabilityPolicy.VOLATILE)
#: Latched-style topics (maps for late-joining viewers): reliable, transient local, depth 1.
LATCHED_QOS = QoSProfile(
    history=QoSHistoryPolicy.KEEP_LAST, depth=1,
    reliability=QoSReliabilityPolicy.RELIABLE, durability=QoSDurabilityPolicy.TRANSIENT_LOCAL)
#: Maps (planner/urgency, planner/utility): REP 2003's map profile, the latched one.
MAP_QOS = LATCHED_QOS
