"""The kit the lessons draw with.

Manim-free (what ``collision-lessons list`` and ``render --dry-run`` read):

- :mod:`scenes.kit.params`: what a lesson's parameters are: checked values, and what the
  lesson promises ``verify`` (the runs it draws, the apexes of a bouncing ball);
- :mod:`scenes.kit.lessons`: the lessons file, and the scenes found in the scene files;
- :mod:`scenes.kit.numbers`: the one rule for writing numbers on screen.

Manim (imported by the scenes when they render):

- :mod:`scenes.kit.theme`: palette, fonts, sizes, track, floor, balls;
- :mod:`scenes.kit.timeline`: the lesson's scene: the frame-exact timeline and captions;
- :mod:`scenes.kit.motion`: bodies that move as ``collision_core`` says, and the frame track;
- :mod:`scenes.kit.two_ball`: a collision of two balls (or a ball and a wall) on the track.

Nothing is imported here, so that reading the parameters never imports Manim.
"""
