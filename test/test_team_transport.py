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

"""The team-topics multicast profile and the hosts harness's rate parsing (no DDS, no root)."""

from xml.etree import ElementTree

import pytest
from region_tracking.tools import hosts as hostlib
from region_tracking.tools.team_multicast_profile import profile_xml, user_multicast_port


def test_team_profile_names_every_team_reader():
    text = profile_xml(['robot1', 'scout'], 7)
    root = ElementTree.fromstring(text)            # well-formed, Fast DDS's namespace
    assert root.tag == '{http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles}dds'
    for topic in ('/robot1/team/pose', '/robot1/team/targets', '/scout/team/pose',
                  '/scout/team/targets'):
        assert f'<data_reader profile_name="{topic}">' in text
    assert text.count(f'<port>{7400 + 250 * 7 + 1}</port>') == 4
    namespace = '{http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles}'
    participant = root.find(f'{namespace}profiles/{namespace}participant')
    assert participant.get('is_default_profile') == 'true'
    names = [p.findtext(f'{namespace}name') for p in participant.iter(f'{namespace}property')]
    assert names == ['fastdds.ignore_local_endpoints']
    assert user_multicast_port(0) == 7401
    with pytest.raises(ValueError):
        user_multicast_port(233)
    assert hostlib.parse_rate('256kbit') == 256e3 and hostlib.parse_rate('1mbit') == 1e6
    with pytest.raises(ValueError):
        hostlib.parse_rate('fast')
