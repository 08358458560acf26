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

"""The radio-mode report (core/team_report.py) and its link budget (core/team_link.py)."""

import math
import struct

import numpy as np
import pytest
from region_tracking.core import team_link, team_report
from region_tracking.core.team_report import decode, encode, Report

POSE = (12.5, -3.25, 1.0, 0.04, 0.001, 0.05, 0.01)


def report(targets=((1.0, 2.0), (3.5, 4.5)), pose=POSE, name='/robot1'):
    return Report(name, 1766224860, 123456789, pose, np.array(targets, dtype=float))


def test_round_trip_keeps_what_the_planner_uses():
    back = decode(encode(report()))
    assert back.name == '/robot1' and (back.sec, back.nanosec) == (1766224860, 123456789)
    assert back.pose == pytest.approx(POSE, rel=1e-6)
    np.testing.assert_allclose(back.targets, [[1.0, 2.0], [3.5, 4.5]], rtol=1e-6)
    assert back.stamp == pytest.approx(1766224860.123456789)


def test_no_pose_and_no_targets():
    back = decode(encode(report(targets=np.zeros((0, 2)), pose=None, name='/team_a/r7')))
    assert back.pose is None and back.targets.shape == (0, 2) and back.name == '/team_a/r7'


def test_size_is_48_plus_8_a_target():
    for k in (0, 1, 5, 50):
        data = encode(report(targets=np.ones((k, 2))))
        assert len(data) == 48 + 8 * k == team_report.payload_bytes('/robot1', True, k)
    # the flat-mode messages it stands for: 388 + (about 60 + 56 k) bytes of DATA
    assert len(encode(report(targets=np.ones((3, 2))))) < 0.2 * (388 + 60 + 56 * 3)


def test_frame_bytes_counts_dds_and_the_radio():
    assert team_report.frame_bytes(48, unicast=False) == 114 + 48
    assert team_report.frame_bytes(48, unicast=True) == 114 + 16 + 48
    assert team_report.frame_bytes(49) == team_report.frame_bytes(52)    # CDR padding


@pytest.mark.parametrize('bad, reason', [
    (b'', 'too short'),
    (b'\x02\x01\x07/robot1', 'version'),
    (b'\x01\x80\x07/robot1', 'flags'),
    (b'\x01\x01\x07robot1/', 'namespace'),
    (b'\x01\x01\x02\xff\xfe', 'UTF-8'),
    (b'\x01\x01\x07/robot1\x00\x00', 'too short'),
])
def test_garbage_is_refused_with_a_reason(bad, reason):
    with pytest.raises(ValueError, match=reason):
        decode(bad)


def test_wrong_lengths_and_non_finite_values_are_refused():
    data = encode(report())
    with pytest.raises(ValueError, match='expected'):
        decode(data + b'\x00')
    with pytest.raises(ValueError, match='expected'):
        decode(data[:-1])
    nan = bytearray(data)
    struct.pack_into('<f', nan, 3 + 7 + 8, math.nan)        # pose x
    with pytest.raises(ValueError, match='non-finite'):
        decode(bytes(nan))
    nanosec = bytearray(data)
    struct.pack_into('<I', nanosec, 3 + 7 + 4, 10**9)
    with pytest.raises(ValueError, match='nanosec'):
        decode(bytes(nanosec))


def test_encode_refuses_what_cannot_be_packed():
    for bad in (report(name='robot1'), report(name='/' + 'r' * 63),
                report(pose=(math.inf,) + POSE[1:]), report(targets=[[1e39, 0.0]]),
                report(pose=POSE[:3])):
        with pytest.raises(ValueError):
            encode(bad)


def test_random_bytes_never_raise_anything_but_value_error():
    rng = np.random.default_rng(1)
    good = encode(report())
    for _ in range(2000):
        data = bytearray(good)
        for i in rng.integers(0, len(data), size=rng.integers(1, 4)):
            data[i] = rng.integers(0, 256)
        cut = bytes(data[:rng.integers(0, len(data) + 1)])
        try:
            back = decode(cut)
        except ValueError:
            continue
        assert np.all(np.isfinite(back.targets))


def test_unlimited_link_sends_everything_at_the_top_rate():
    plan = team_link.plan('/robot1', 30, copies=8, unicast=True, budget=math.inf,
                          max_rate=2.0, min_rate=1.0)
    assert plan == team_link.LinkPlan(0.5, 30, False) and plan.rate == 2.0


def test_full_link_lowers_the_rate_then_drops_targets():
    cost3 = team_link.report_cost('/robot1', 3, 8, True)
    # room for 1.5 full reports a second: the rate goes down, every target stays
    plan = team_link.plan('/robot1', 3, 8, True, budget=1.5 * cost3, max_rate=2.0,
                          min_rate=1.0)
    assert plan.max_targets == 3 and plan.rate == pytest.approx(1.5) and not plan.degraded
    # room for less than one full report a second: the targets give way, the floor holds
    budget = team_link.report_cost('/robot1', 20, 8, True) * 1.0 - 1.0
    plan = team_link.plan('/robot1', 50, 8, True, budget=budget, max_rate=2.0, min_rate=1.0)
    assert plan.max_targets == 19 and plan.rate >= 1.0 and not plan.degraded
    assert team_link.report_cost('/robot1', 19, 8, True) <= budget
    # not even the pose fits at the floor: it still goes, slower, and says so
    pose_only = team_link.report_cost('/robot1', 0, 8, True)
    plan = team_link.plan('/robot1', 5, 8, True, budget=0.5 * pose_only, max_rate=2.0,
                          min_rate=1.0)
    assert plan.max_targets == 0 and plan.rate == pytest.approx(0.5) and plan.degraded


def test_discovery_first_on_a_limited_link():
    budget = 10.0 * team_link.report_cost('/robot1', 3, 8, True)
    free = team_link.plan('/robot1', 3, 8, True, budget, max_rate=2.0, min_rate=1.0)
    held = team_link.plan('/robot1', 3, 8, True, budget, max_rate=2.0, min_rate=1.0,
                          hold=True)
    assert free.rate == 2.0 and held.rate == 1.0 and held.max_targets == 3
    unlimited = team_link.plan('/robot1', 3, 8, True, math.inf, 2.0, 1.0, hold=True)
    assert unlimited.rate == 2.0


def test_multicast_costs_one_copy():
    assert team_link.copies_for(-1, unicast=False, teammates=11) == 1
    assert team_link.copies_for(-1, unicast=True, teammates=11) == 11
    assert team_link.copies_for(-1, unicast=True, teammates=0) == 1
    assert team_link.copies_for(3, unicast=False, teammates=11) == 3
    assert team_link.report_cost('/robot1', 2, 11, True) == 11 * team_link.report_cost(
        '/robot1', 2, 1, True)


def test_budget_bytes():
    assert team_link.budget_bytes(0.0, 0.5) == math.inf
    assert team_link.budget_bytes(256000.0, 0.5) == 16000.0


def test_nearest_targets_go_first():
    targets = np.array([[10.0, 0.0], [1.0, 0.0], [5.0, 0.0], [1.0, 0.0]])
    ordered = team_link.targets_by_priority(targets, (0.0, 0.0))
    np.testing.assert_array_equal(ordered[:, 0], [1.0, 1.0, 5.0, 10.0])
    np.testing.assert_array_equal(team_link.targets_by_priority(targets, None), targets)


def test_pacer_replaces_instead_of_queueing():
    pacer = team_link.Pacer()
    assert pacer.wait(10.0, 0.5) == 0.0
    pacer.sent(10.0)
    assert pacer.wait(10.2, 0.5) == pytest.approx(0.3)
    assert pacer.wait(10.6, 0.5) == 0.0


def test_config_ranges():
    team_link.TeamLinkConfig().validate()
    with pytest.raises(ValueError, match='min_report_rate'):
        team_link.TeamLinkConfig(min_report_rate=3.0, max_report_rate=2.0).validate()
    with pytest.raises(ValueError):
        team_link.TeamLinkConfig(link_share=0.0).validate()
    team_link.TeamLinkConfig(report_copies=-1).validate()
