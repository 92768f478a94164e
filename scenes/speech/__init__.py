"""What the lessons say and sound like, without Manim: the words, the voice and the mix.

- :mod:`scenes.speech.spoken`: the one rule for saying a caption (units, signs, subscripts,
  roots and arrows in words); a character it cannot say is an error;
- :mod:`scenes.speech.voice`: Piper made deterministic, and the speech cache;
- :mod:`scenes.speech.soundtrack`: spoken cues and collision clicks on the video's timeline, and
  their mix.

Imports run one way: the drawing kit (:mod:`scenes.kit`) and the render pipeline
(:mod:`collision_lessons.pipeline`) import this package; it imports neither them nor Manim, so
the pipeline's sound step and the benchmarks use it without a scene.
"""
