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


"""What the tests across hosts wait for in a robot's log: its planner's goal for a team size."""

from region_tracking.tools.host_team import LoggedProcess


def plans_for(proc: LoggedProcess, count: int, start: int = 0, timeout: float = 60.0):
    """Wait for a goal of proc's planner planned for count robots (from line start on)."""
    return proc.wait_for(rf'goal \(.*; {count} robot\(s\)', timeout, start)
