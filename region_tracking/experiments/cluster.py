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
Sweeps on a dask.distributed cluster: the same jobs as the local process pool, elsewhere.

``experiment run|fig3 --scheduler ADDRESS`` hands every run of the sweep to the scheduler at
ADDRESS (``tcp://host:8786``, or anything dask's Client accepts); ``--scheduler local``
starts a LocalCluster of ``--workers`` single-threaded worker processes on this machine, to
try it. A run is a pure function of its job (scenario, strategy, range, run, seed), so the
rows are those of the local pool, whatever worker ran them; the sweep's own logic (range-free
reuse, identical-range waves, the order of the rows) stays in this process.

Pointing it at a cluster (docs/performance.md, "Sweeps on a cluster"): start ``dask
scheduler`` on one machine and ``dask worker tcp://SCHEDULER:8786 --nthreads 1 --nworkers N``
on each machine that should work. The scheduler and every worker need this package and its
Python dependencies importable (the scheduler unpacks the task graph, whose functions are this
package's): the same version, pip installed or on PYTHONPATH, numpy and scipy at the pinned
versions for bit-identical results. dask and distributed are pinned in requirements-ros.txt.
"""

from __future__ import annotations

from typing import Callable, Iterable, Iterator, Optional

#: The scheduler address that starts a LocalCluster instead of connecting.
LOCAL = 'local'


class DaskPool:
    """A dask.distributed client with the part of multiprocessing.Pool a sweep uses."""

    def __init__(self, address: str, workers: Optional[int] = None) -> None:
        """Connect to the scheduler at address, or start a LocalCluster of workers ('local')."""
        from dask.distributed import Client, LocalCluster
        self.cluster = None
        if address == LOCAL:
            self.cluster = LocalCluster(n_workers=max(1, workers or 1), threads_per_worker=1,
                                        processes=True, dashboard_address=None)
            self.client = Client(self.cluster)
        else:
            self.client = Client(address)

    @property
    def workers(self) -> int:
        """Return the number of worker threads the scheduler has now."""
        info = self.client.scheduler_info()
        return sum(w.get('nthreads', 1) for w in info.get('workers', {}).values())

    def imap_unordered(self, function: Callable, jobs: Iterable) -> Iterator:
        """Yield function(job) for every job, in the order they finish."""
        from dask.distributed import as_completed
        futures = self.client.map(function, list(jobs), pure=False)
        for future in as_completed(futures):
            yield future.result()

    def close(self) -> None:
        """Disconnect (and stop the LocalCluster this pool started)."""
        self.client.close()
        if self.cluster is not None:
            self.cluster.close()

    def join(self) -> None:
        """Nothing to wait for once close() returned (multiprocessing.Pool's interface)."""
