"""``collision-lessons``: render every lesson, re-render only what changed, check the videos.

The command line (:mod:`collision_lessons.cli`) over plain functions:

- :mod:`collision_lessons.pipeline`: the plan (what is up to date and why), the render workers,
  the published outputs (MP4, captions, poster, manifest, the course page);
- :mod:`collision_lessons.track`: the frame track each render writes beside its video;
- :mod:`collision_lessons.verify`: ``verify``, which reads the videos' pixels and checks them
  against the frame track and the physics.

The lessons themselves (``scenes/``) and the physics (``collision_core``) are the project this
tool renders; nothing here is imported by them.
"""
