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
The team topics by multicast: a Fast DDS XML profile, one send per report for all teammates.

Fast DDS sends a sample to every matched reader's unicast locator: with N robots each report
of team/pose and team/targets leaves a robot N - 1 times, and the radio load of the team
grows with N squared. A DataReader that announces a multicast locator shared with other
readers gets the sample once, by multicast, as a radio broadcasts it. rmw_fastrtps_cpp gives
every DataReader the XML profile named after its topic's fully qualified ROS name (when
``FASTRTPS_DEFAULT_PROFILES_FILE`` names the file), so this profile lists
``/<robot>/team/pose`` and ``/<robot>/team/targets`` of every robot name the team may have,
each with the multicast locator 239.255.0.1 at the RTPS user multicast port of the domain
(7401 + 250 domain). QoS stays as the nodes ask (the XML sets no QoS policy); a reader of a
team topic not in the file (a robot name not listed) falls back to unicast, and nothing
else breaks. Readers of other topics keep unicast (the sim's sensors, /clock, maps).

The file's default participant profile also carries ``fastdds.ignore_local_endpoints``
(runtime/local_endpoints.py): a robot process with it hands its nodes' messages to each
other in-process, as without the file. So does every other process that reads the file: a
process of yours that subscribes to its own publications must not use this file.

    python -m region_tracking.tools.team_multicast_profile [--robots 9 | --names a b ...]
        [--domain 0] [-o team_profile.xml]

writes the file; each robot then runs with ``FASTRTPS_DEFAULT_PROFILES_FILE`` set to it.
Only for a radio that carries multicast: with multicast dropped (static peers), leave it out.
"""

from __future__ import annotations

import argparse
import os
import sys
from typing import Optional, Sequence
from xml.sax.saxutils import quoteattr

from region_tracking.runtime.local_endpoints import PROPERTY_XML

#: The team topics of every robot (README topic contract), relative to its namespace.
TEAM_TOPICS = ('team/pose', 'team/targets')
GROUP = '239.255.0.1'


def user_multicast_port(domain: int) -> int:
    """Return the RTPS user-traffic multicast port of domain (PB + DG * domain + d2)."""
    if not 0 <= domain <= 232:
        raise ValueError(f'ROS_DOMAIN_ID must be 0..232, got {domain}')
    return 7400 + 250 * domain + 1


def profile_xml(names: Sequence[str], domain: int, group: str = GROUP) -> str:
    """Return the XML profile text for the team topics of robots names on domain."""
    port = user_multicast_port(domain)
    lines = ['<?xml version="1.0" encoding="UTF-8" ?>',
             '<!-- region_tracking team topics by multicast '
             '(python -m region_tracking.tools.team_multicast_profile) -->',
             '<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">',
             '  <profiles>']
    for name in names:
        for topic in TEAM_TOPICS:
            lines += [f'    <data_reader profile_name={quoteattr(f"/{name}/{topic}")}>',
                      '      <multicastLocatorList>',
                      f'        <locator><udpv4><address>{group}</address>'
                      f'<port>{port}</port></udpv4></locator>',
                      '      </multicastLocatorList>',
                      '    </data_reader>']
    lines += ['    <participant profile_name="region_tracking_team" is_default_profile="true">',
              '      <rtps>', PROPERTY_XML.rstrip('\n'), '      </rtps>', '    </participant>',
              '  </profiles>', '</dds>', '']
    return '\n'.join(lines)


def write_profile(path: str, names: Sequence[str], domain: int) -> str:
    """Write the profile of :func:`profile_xml` to path; return the absolute path."""
    with open(path, 'w', encoding='utf-8') as out:
        out.write(profile_xml(names, domain))
    return os.path.abspath(path)


def main(argv: Optional[list[str]] = None) -> int:
    """Write the team profile for the names (or robot1..robotN) and domain given."""
    parser = argparse.ArgumentParser(prog='team_transport',
                                     description=__doc__.strip().splitlines()[0])
    parser.add_argument('--robots', type=int, default=9, help='names robot1..robotN')
    parser.add_argument('--names', nargs='+', help='robot names (instead of --robots)')
    parser.add_argument('--domain', type=int,
                        default=int(os.environ.get('ROS_DOMAIN_ID', '0') or 0))
    parser.add_argument('-o', '--output', default='team_profile.xml')
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    names = args.names or [f'robot{i}' for i in range(1, args.robots + 1)]
    try:
        path = write_profile(args.output, names, args.domain)
    except ValueError as error:
        parser.error(str(error))
    print(f'export FASTRTPS_DEFAULT_PROFILES_FILE={path}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
