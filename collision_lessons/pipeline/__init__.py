"""The render pipeline behind ``collision-lessons``: plan, render, publish.

Nothing here imports Manim at module level: planning (what is up to date and why) reads files and
hashes them, so a render with nothing to do finishes in well under a second. Manim is imported
only by :mod:`collision_lessons.pipeline.worker`, the process that draws frames.

Modules
-------
``project``   the project's configuration, its lessons file (read raw), qualities, output layout
``deps``      which definitions of which project modules a lesson's render depends on
``statements`` a module as top-level statements: what each binds, refers to and imports
``record``    what a render touched that the source cannot show (in the worker)
``plan``      the inputs of every lesson and quality, their hashes, what is up to date and why
``manifest``  ``media/manifest.json`` and atomic JSON writes
``render``    the main process: plan, then the engine (local pool, or a Dask cluster:
              :mod:`collision_lessons.cluster`)
``publish``   the commit (temp folder then atomic move) and manifest entry, for both engines
``pool``      the worker processes seen from the main process, and Ctrl-C held back in a commit
``worker``    one worker process: renders lessons with ``manim.tempconfig``, one after another
``captions``  ``.srt`` -> ``.vtt``
``poster``    the poster frame
``webready``  faststart remux and the H.264 / yuv420p / moov checks
``page``      ``media/index.html``
``lock``      the lock on ``media/``
``progress``  rich on a terminal, plain lines in CI
``system``    LaTeX, dvisvgm and fonts, checked before anything renders
"""
