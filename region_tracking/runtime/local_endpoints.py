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
A process whose own DDS readers and writers do not match (Fast DDS ``ignore_local_endpoints``).

In a process that composes nodes, what they hand each other through the same-process
transport (runtime/same_process.py) would otherwise also come back through DDS, to be taken
and dropped. Fast DDS's participant property ``fastdds.ignore_local_endpoints`` keeps a
participant's writers from matching its own readers; the graph (``ros2 topic info``,
``count_publishers``) and every other process are unchanged. rmw_fastrtps reads it from the
default participant profile of the XML file that ``FASTRTPS_DEFAULT_PROFILES_FILE`` names,
when the process's participant is made (with its first node).

- :func:`reason_not_to_ask` says why the process should not set the property itself: another
  RMW, a profile file of the user's (theirs rules: the team multicast profile,
  tools/team_multicast_profile.py, carries the property too), or :data:`OFF_ENV` ``=1``.
- :func:`asked` is the context in which the first node is made: a private profile file
  (``mkstemp``, mode 0600) named by the environment variable, both gone when it ends, the
  environment as it was even if making the node raised.
- :func:`endpoints_match` tells, on the made participant, whether the property is in effect:
  a hidden publisher/subscription pair and the publisher's matched count (Fast DDS matches a
  participant's own endpoints at once). That fact, not the configuration, picks the
  transport's mode.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from typing import Iterator, Mapping, Optional

from rclpy.node import Node
from std_msgs.msg import Empty

#: Environment variable: 1 keeps Fast DDS's default (a process's endpoints match).
OFF_ENV = 'REGION_TRACKING_MATCH_LOCAL_ENDPOINTS'
#: The environment variable rmw_fastrtps (Fast DDS 2.14) reads XML profiles from.
PROFILES_ENV = 'FASTRTPS_DEFAULT_PROFILES_FILE'
#: Fast DDS 3's name for it: set by the user, it is theirs too.
PROFILES_ENV_3 = 'FASTDDS_DEFAULT_PROFILES_FILE'
#: The participant property, as XML inside a participant profile's <rtps>.
PROPERTY_XML = """        <propertiesPolicy>
          <properties>
            <property>
              <name>fastdds.ignore_local_endpoints</name>
              <value>true</value>
            </property>
          </properties>
        </propertiesPolicy>
"""
PROFILE_XML = f"""<?xml version="1.0" encoding="UTF-8" ?>
<!-- region_tracking: this process's own DDS readers and writers do not match. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <participant profile_name="region_tracking_process" is_default_profile="true">
      <rtps>
{PROPERTY_XML}      </rtps>
    </participant>
  </profiles>
</dds>
"""
#: The hidden topic of the probe pair (relative: in the node's namespace).
PROBE_TOPIC = '_local_endpoints_probe'


def reason_not_to_ask(rmw: str, environ: Optional[Mapping[str, str]] = None) -> Optional[str]:
    """Return why this process should not set the property itself, or None when it should."""
    env = os.environ if environ is None else environ
    if env.get(OFF_ENV, '').strip() == '1':
        return f'{OFF_ENV}=1'
    if rmw != 'rmw_fastrtps_cpp':
        return f'the RMW is {rmw}'
    for name in (PROFILES_ENV, PROFILES_ENV_3):
        if env.get(name, '').strip():
            return f'{name} names a profile of your own'
    return None


@contextlib.contextmanager
def asked(ask: bool, xml: str = PROFILE_XML) -> Iterator[None]:
    """
    While the block makes the process's participant, ask Fast DDS for the property.

    xml: the profile file's text (radio mode's also carries its team participant's settings,
    runtime/team_participant.py).
    """
    if not ask:
        yield
        return
    before = os.environ.get(PROFILES_ENV)
    descriptor, path = tempfile.mkstemp(prefix='region_tracking-', suffix='.xml')
    try:
        with os.fdopen(descriptor, 'w', encoding='utf-8') as out:
            out.write(xml)
        os.environ[PROFILES_ENV] = path
        yield
    finally:
        if before is None:
            os.environ.pop(PROFILES_ENV, None)
        else:
            os.environ[PROFILES_ENV] = before
        with contextlib.suppress(OSError):
            os.unlink(path)


def endpoints_match(node: Node) -> bool:
    """Return True if node's participant matches its own readers with its own writers."""
    publisher = node.create_publisher(Empty, PROBE_TOPIC, 1)
    subscription = node.create_subscription(Empty, PROBE_TOPIC, lambda msg: None, 1)
    try:
        return publisher.get_subscription_count() > 0
    finally:
        node.destroy_subscription(subscription)
        node.destroy_publisher(publisher)
