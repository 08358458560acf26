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
Cooperative multi-robot target tracking with the Region-based Approach.

Importing the package before numpy makes OpenBLAS single-threaded (OPENBLAS_NUM_THREADS=1,
unless the environment sets it): the nodes and experiments multiply matrices of a few rows,
where a BLAS thread pool gains nothing, and its threads busy-wait after every call and at
import (~0.08 s CPU per process start, ~9 % of a simulated team's CPU on 2 cores).
"""

import os

os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')
