"""Rendering on a Dask cluster: ``collision-lessons render --scheduler tls://HOST:8786``.

The local render (:mod:`collision_lessons.pipeline.render`) is the default and needs no Dask.
With a scheduler, each (lesson, quality) render is one Dask task; the machine that runs the
command keeps the lock on ``media/``, the plan, the manifest and the page, and publishes what
the tasks send back exactly as a local render does (:mod:`collision_lessons.pipeline.publish`).

Modules
-------
``settings``     the scheduler's address and TLS files, checked (no Dask imported)
``fingerprint``  what a worker's code and tools are, and how they differ from the client's
``task``         the task a Dask worker runs: check, render in a worker process, send back
``engine``       the client's side: submit, follow the cluster's events, refuse, publish

Every machine needs the same set-up (``tools/bootstrap.sh`` from the same commit): a worker
whose project code or tools differ from the client's is refused, and its videos never
published. See docs/CLUSTER.md.
"""
