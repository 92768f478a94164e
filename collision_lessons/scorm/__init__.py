"""SCORM 1.2 packages of the rendered lessons (``collision-lessons package``).

``manifest.py`` writes ``imsmanifest.xml``, ``packages.py`` plans and writes the zips (only
those whose inputs changed), ``cli.py`` is the command; ``schemas/`` holds the SCORM 1.2 schema
files every package carries. What the lesson page reports to the LMS is in the player script,
``collision_lessons/pipeline/lesson-player.js``; docs/SCORM.md explains both to a course team.
"""
