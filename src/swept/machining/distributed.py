"""The tree of unions of :mod:`swept.machining.removal` as dask tasks: chunks of moves
built and united on the workers, then their solids united in groups, level by level (the
same tree as the one reduced in process, so the same solid).

``scheduler`` is a dask.distributed address (``tcp://host:8786``; also ``SWEPT_SCHEDULER``)
for a cluster; without one a LocalCluster of ``workers`` processes runs on this machine.
Only (vertices, faces) arrays travel between tasks: manifold3d solids do not pickle.
"""

from __future__ import annotations

import logging
import os
from collections.abc import Sequence

from swept.machining.cutter import Cutter
from swept.machining.gcode import Segment
from swept.machining.removal import GROUP, Arrays, Progress, chunk_solid, chunks, united

SCHEDULER_VARIABLE = "SWEPT_SCHEDULER"


def united_on_dask(
    cutter: Cutter,
    moves: Sequence[Segment],
    tolerance: float,
    progress: Progress | None = None,
    workers: int | None = None,
    scheduler: str | None = None,
) -> Arrays:
    """The union of the moves' regions, computed by dask workers."""
    from dask.distributed import Client, LocalCluster, as_completed

    address = scheduler or os.environ.get(SCHEDULER_VARIABLE)
    cluster = None
    if address is None:
        cluster = LocalCluster(
            n_workers=workers or os.cpu_count() or 1,
            threads_per_worker=1,
            processes=True,
            dashboard_address=None,
            silence_logs=logging.ERROR,
        )
    try:
        with Client(address or cluster, set_as_default=False) as client:
            parts = chunks(moves)
            level = client.map(
                chunk_solid, [cutter] * len(parts), parts, [tolerance] * len(parts), pure=False
            )
            del parts
            # The whole tree at once: a union runs when its group is in, and dask frees a
            # solid once the union above it has it (only the top future is held here).
            pending = as_completed(level, loop=client.loop)
            while len(level) > 1:
                level = [
                    client.submit(united, level[i : i + GROUP], tolerance, pure=False)
                    for i in range(0, len(level), GROUP)
                ]
                pending.update(level)
            total = pending.count()
            for done, _ in enumerate(pending):
                if progress:
                    progress("moves", done, total)
            return level[0].result()
    finally:
        if cluster is not None:
            cluster.close()
