"""Old import path ``cablespan.distributed``: see :mod:`cablespan.sweeps.dask_executor`.

``run(robot, spec, scheduler, ...)`` is :func:`cablespan.sweeps.run` with ``scheduler``;
``DEFAULT_CHUNK_SIZE`` is :data:`cablespan.sweeps.CLUSTER_CHUNK_SIZE`.
"""

from .sweeps import CLUSTER_CHUNK_SIZE as DEFAULT_CHUNK_SIZE
from .sweeps import DEFAULT_RETRIES, DaskExecutor, connect, execute, import_distributed

__all__ = ["DEFAULT_CHUNK_SIZE", "DEFAULT_RETRIES", "connect", "import_distributed", "run"]


def run(
    robot, spec, scheduler, *, out=None, force=False, workers=None, progress=None, retries=None
):
    """Run a sweep's chunks as tasks on a Dask cluster (see :func:`cablespan.sweeps.run`)."""
    executor = DaskExecutor(scheduler, workers=workers, retries=retries)
    return execute(robot, spec, executor, out=out, force=force, progress=progress)
