"""``TimelineScene``: a lesson's scene with a frame-exact timeline and captions.

* The lesson: given explicitly (``Scene(lesson=...)``, as the pipeline does), else chosen by
  :func:`scenes.kit.lessons.lesson_for_scene` (``$COLLISION_LESSON``, else the first lesson of
  this scene). The scene builds its own parameter dataclass (``type(self).Params``) from the
  lesson's values, so a bad value fails with the loader's message, before the first frame; the
  scene's physics is computed in :meth:`TimelineScene.prepare`, also before the first frame.
* Time: every ``play`` and ``wait`` lasts a whole number of frames, counted in ``self.frames``,
  so the video's length is known exactly from the scene's own timeline
  (``self.video_duration``). These are the two places where Manim's own semantics are changed.
* Captions: :meth:`TimelineScene.say` adds a subcaption paced for reading and never lets two
  captions overlap; Manim writes them as an ``.srt`` beside the MP4.
* Narration (``Scene(narration={"model", "config", "cache"})``, as the pipeline does unless
  ``render --no-narration``): every caption is also spoken, in the words of
  :mod:`scenes.speech.spoken` (or a scene's own ``spoken=`` text). When the scene reaches a
  caption, its spoken text is checked (a character the rule cannot say fails the lesson there,
  naming the caption, before the caption's first frame) and synthesised (:mod:`scenes.speech.voice`,
  cached); the caption then lasts as long as its speech plus :data:`NARRATION_PAUSE_S`, with
  one cue per sentence timed to that sentence's speech, and the picture waits for the voice.
  The scene is built once, so a caption that cannot be said fails where the scene reaches it
  (the pipeline publishes only finished renders, so nothing half-made is shown). The scene
  ends with a :class:`scenes.speech.soundtrack.Soundtrack` in ``self.soundtrack`` (None when
  silent).
* Layout: after every ``play`` and ``wait`` the frame's texts and formulas are checked
  (:mod:`scenes.kit.layout`: inside the usable frame, clear of each other and of the drawn
  bodies); a frame that breaks it fails the lesson there, naming both texts and the time, as an
  unsayable caption does. An overlap that is meant is declared where it is made
  (:meth:`TimelineScene.allow_overlap`).
* Narrating: :meth:`TimelineScene.narrate` plays animations while the voice says a caption,
  then holds the picture until the voice is done: the one call a lesson's story is told with.
* Set-up: the constructor takes what the pipeline passes (``lesson``, ``narration``), checks
  the lesson and its parameters and chooses the renderer; everything a render starts from is
  made in :meth:`TimelineScene.setup`, which Manim calls before ``construct`` (subclasses
  extend ``setup`` and call ``super().setup()``), then the scene's :meth:`prepare`.

Motion and the frame track are added by :class:`scenes.kit.motion.LessonScene`.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar, cast

from manim import (
    DOWN,
    LEFT,
    RIGHT,
    UP,
    Animation,
    FadeIn,
    FadeOut,
    ManimColor,
    Mobject,
    Scene,
    Text,
    VGroup,
    Wait,
    config,
)
from manim.camera.camera import Camera
from manim.constants import RendererType
from manim.mobject.opengl.opengl_mobject import OpenGLMobject
from manim.mobject.text.tex_mobject import SingleStringMathTex

from scenes.kit import layout, theme
from scenes.kit.lessons import Lesson, check_with_core, lesson_for_scene, make_params
from scenes.kit.params import LessonError
from scenes.kit.skipping import SkippingRenderer
from scenes.speech.soundtrack import NarratedLine, Soundtrack, SpokenCue
from scenes.speech.spoken import Unsayable, sentences, spoken_form
from scenes.speech.voice import Narrator, VoiceSettings, narrator

__all__ = [
    "CAPTION_LEAD_S",
    "CAPTION_MIN_S",
    "NARRATION_PAUSE_S",
    "QUESTION_COLUMN_GAP",
    "QUESTION_LINE_GAP",
    "READING_WORDS_PER_SECOND",
    "THINK_S",
    "DeclaredOverlap",
    "TimelineScene",
    "question_panel",
]

#: Reading pace of the captions: Class XI learners, often in their second language.
READING_WORDS_PER_SECOND = 2.8
#: Time to find the caption before reading it.
CAPTION_LEAD_S = 0.5
#: A caption stays at least this long.
CAPTION_MIN_S = 2.0
#: Narrated: the picture holds this long after a caption's speech ends, before the next one.
NARRATION_PAUSE_S = 0.6
#: After a question is asked, the picture holds this long for the learner to think.
THINK_S = 4.0
#: Between the lines of a question (its prompt's and its choices').
QUESTION_LINE_GAP = 0.18
#: Between a question's choices set side by side, and between its prompt and choices
#: standing side by side.
QUESTION_COLUMN_GAP = 0.6


def question_panel(prompt: str, choices: Sequence[str], *, width: float,
                   height: float) -> VGroup:
    """A question's prompt and its choices ("•  ...") laid out to fit ``width`` x ``height``
    scene units: the first of these that fits, at ``theme.BODY`` and then at
    ``theme.SMALL`` (never smaller), is taken:

    * the prompt over the choices set side by side on one line;
    * the prompt beside (left of) the choices stacked, wrapped to the width they leave;
    * the prompt over the choices stacked.

    When none fits, the least tall of them at ``theme.SMALL`` (the prompt over the choices
    stacked, shrunk to ``width``, if none is narrow enough): the layout check then names what
    leaves the band or is drawn too small, at the time it is asked, as for any other text."""
    if width <= 0 or height <= 0:
        raise ValueError(f"question_panel: width={width} and height={height} must both be "
                         "positive scene units; give the band the question is asked in")
    at_small: list[VGroup] = []  # the layouts drawn at the last size tried, theme.SMALL
    for size in (theme.BODY, theme.SMALL):
        candidates = [layout(prompt, choices, size, width)
                      for layout in (_choices_in_a_row, _choices_beside, _choices_stacked)]
        at_small = [panel for panel in candidates if panel is not None]
        fitting = [panel for panel in at_small if panel.height <= height]
        if fitting:
            return fitting[0]
    if at_small:
        return min(at_small, key=lambda panel: panel.height)
    column = _column(choices, theme.SMALL)
    panel = _over(theme.wrapped(prompt, theme.SMALL, theme.HIGHLIGHT, width), column)
    theme.fit_width(panel, width)
    return panel


def _bullets(choices: Sequence[str], size: int) -> list[Text]:
    return [theme.text(f"•  {text}", size) for text in choices]


def _column(choices: Sequence[str], size: int) -> VGroup:
    """The choices stacked, left-aligned."""
    return VGroup(*_bullets(choices, size)).arrange(DOWN, aligned_edge=LEFT,
                                                    buff=QUESTION_LINE_GAP)


def _choices_in_a_row(prompt: str, choices: Sequence[str], size: int,
                      width: float) -> VGroup | None:
    row = VGroup(*_bullets(choices, size)).arrange(RIGHT, buff=QUESTION_COLUMN_GAP)
    if row.width > width:
        return None
    return _over(theme.wrapped(prompt, size, theme.HIGHLIGHT, width), row)


def _over(asked: VGroup, choices: VGroup) -> VGroup:
    """The prompt's lines over the choices, left-aligned, the line gap between."""
    asked.arrange(DOWN, aligned_edge=LEFT, buff=QUESTION_LINE_GAP)
    choices.next_to(asked, DOWN, buff=QUESTION_LINE_GAP, aligned_edge=LEFT)
    return VGroup(*asked, *choices)


def _choices_beside(prompt: str, choices: Sequence[str], size: int,
                    width: float) -> VGroup | None:
    column = _column(choices, size)
    room = width - column.width - QUESTION_COLUMN_GAP
    if room <= 0:
        return None
    if any(theme.text(word, size).width > room for word in prompt.split()):
        return None  # wrapped() would shrink the whole prompt to fit that word
    asked = theme.wrapped(prompt, size, theme.HIGHLIGHT, room)
    asked.next_to(column, LEFT, buff=QUESTION_COLUMN_GAP, aligned_edge=UP)
    return VGroup(*asked, *column)


def _choices_stacked(prompt: str, choices: Sequence[str], size: int,
                     width: float) -> VGroup | None:
    column = _column(choices, size)
    if column.width > width:
        return None
    return _over(theme.wrapped(prompt, size, theme.HIGHLIGHT, width), column)


@dataclass(frozen=True)
class DeclaredOverlap:
    """An overlap a scene declared (:meth:`TimelineScene.allow_overlap`): the two mobjects named,
    why, and the pairs of texts (or text and body) it allows, by id."""

    first: Mobject
    second: Mobject
    why: str
    pairs: frozenset[frozenset[int]]


class TimelineScene(Scene):
    """Base of the lesson scenes; subclasses set ``Params`` and implement :meth:`prepare` and
    :meth:`construct`."""

    #: The scene's parameter dataclass (a :class:`scenes.kit.params.LessonParams`), defined in
    #: the scene's file; ``scenes.kit.lessons`` finds the scene through this attribute.
    Params: ClassVar[type]

    def __init__(self, *args: Any, lesson: Lesson | None = None,
                 narration: Mapping[str, Any] | None = None, **kwargs: Any) -> None:
        name = type(self).__name__
        #: The lesson drawn: the one given (the pipeline's), else the one a plain ``manim``
        #: render chooses. Checked here, with its parameters, before anything is drawn.
        self.lesson = lesson if lesson is not None else lesson_for_scene(name)
        # A subclass may draw its base scene's lessons (tests break a scene that way).
        if self.lesson.scene not in {k.__name__ for k in type(self).__mro__}:
            raise LessonError(f"this lesson belongs to scene {self.lesson.scene}, not {name}",
                              lesson=self.lesson.name, scene=name)
        self.params = make_params(type(self).Params, self.lesson.values,
                                  lesson=self.lesson.name, scene=name)
        #: The key of the right choice of the lesson's question, from the physics (parameters
        #: the core refuses, or a question the numbers contradict, fail here).
        self.answer = check_with_core(self.params, self.lesson.question,
                                      lesson=self.lesson.name, scene=name)
        #: The voice's files and cache (None: a silent video, captions paced for reading).
        self.narration = narration
        if "renderer" not in kwargs and config.renderer == RendererType.CAIRO:
            # Draws nothing while skipping (a build without video).
            kwargs["renderer"] = SkippingRenderer(
                camera_class=kwargs.get("camera_class", Camera),
                skip_animations=kwargs.get("skip_animations", False))
        super().__init__(*args, **kwargs)

    # -- set-up ----------------------------------------------------------------------------

    def setup(self) -> None:
        self.frames = 0
        self.shown_texts: list[Mobject] = []
        self._caption_end_frame = 0
        self._fps = float(config.frame_rate)
        #: Seconds into the video of a telling frame for the poster (read by the pipeline).
        self.poster_time: float | None = None
        #: The question asked and answered, for the page (collision_lessons.question's shape);
        #: None until :meth:`reveal`, and for a lesson that asks nothing.
        self.question: dict[str, Any] | None = None
        self._asked_at: float | None = None
        #: The voice (None: a silent video, today's captions paced for reading).
        self.narrator: Narrator | None = None
        if self.narration is not None:
            settings = VoiceSettings(model=Path(self.narration["model"]),
                                     config=Path(self.narration["config"]))
            self.narrator = narrator(settings, Path(self.narration["cache"]))
            self._narrator_counts = (self.narrator.synthesis_seconds,
                                     self.narrator.synthesized_seconds)
        #: What the scene says and sounds, once it has rendered narrated.
        self.soundtrack: Soundtrack | None = None
        #: Narrated: seconds spent synthesising (cache misses) and seconds of speech made.
        self.narration_seconds: dict[str, float] = {}
        self._narrated: list[NarratedLine] = []
        #: Every caption, as shown and as the voice says it (what a narrated render speaks,
        #: known also to a silent build).
        self.captions: list[tuple[str, str]] = []
        #: Layout faults of a lesson in ``layout.LAYOUT_PENDING`` (any other fails at once),
        #: each the first frame it was seen in.
        self.layout_violations: list[layout.Violation] = []
        self._layout_seen: set[tuple[str, int, int, str]] = set()
        self._layout_pending = layout.is_pending(self.lesson.name, type(self),
                                                own_scene=self.lesson.scene)
        self._declared: list[DeclaredOverlap] = []
        self._allowed: set[frozenset[int]] = set()
        self._allowed_used: set[frozenset[int]] = set()
        camera = cast(Camera, self.camera)  # the Cairo camera: the renderer this kit uses
        camera.background_color = ManimColor(theme.BACKGROUND)
        camera.init_background()
        try:
            self.prepare()
        except LessonError:
            raise
        except ValueError as error:
            # The core refused a value: say which lesson it came from.
            raise LessonError(str(error), lesson=self.lesson.name,
                              scene=type(self).__name__) from error

    def prepare(self) -> None:
        """Compute the scene's physics from ``self.params`` (no drawing)."""

    def tear_down(self) -> None:
        self._check_declarations()
        if self.narrator is not None:
            # A scene that ends on a caption still being spoken holds its last frame until the
            # voice is done: the video never cuts a sentence short.
            self.finish_caption()
            self.soundtrack = Soundtrack(lines=list(self._narrated),
                                         clicks=self.collision_clicks())
            # The narrator is shared by a worker's scenes: this render's part of its counts.
            synthesis, speech = self._narrator_counts
            self.narration_seconds = {
                "synthesis": self.narrator.synthesis_seconds - synthesis,
                "speech_synthesised": self.narrator.synthesized_seconds - speech,
            }
        super().tear_down()

    def collision_clicks(self) -> list[Any]:
        """The clicks of the collisions shown (:class:`scenes.kit.motion.LessonScene`)."""
        return []

    # -- time --------------------------------------------------------------------------------

    @property
    def frame_rate(self) -> float:
        """Frames per second of this render (read when the scene was created)."""
        return self._fps

    @property
    def video_duration(self) -> float:
        """Length of the video so far, from the scene's own frame count (seconds)."""
        return self.frames / self.frame_rate

    def _n_frames(self, seconds: float) -> int:
        if not (math.isfinite(seconds) and seconds > 0):
            raise ValueError(f"duration must be > 0 s, got {seconds!r}")
        return max(1, round(seconds * self.frame_rate))

    def play(self, *args: Any, run_time: float = 1.0, subcaption: str | None = None,
             spoken: str | None = None, **kwargs: Any) -> None:
        """``Scene.play`` lasting a whole number of frames (``run_time`` rounded to frames)."""
        if len(args) == 1 and isinstance(args[0], Wait):
            raise TypeError("use wait() for waits")
        for anim in args:
            # FadeOut adds its mobject back for the fade, so fading out what is already gone
            # makes it flash back on screen for the length of the fade.
            if isinstance(anim, FadeOut) and not self.shows(cast(Mobject, anim.mobject)):
                raise RuntimeError(f"FadeOut of {anim.mobject!r}, which is not on screen")
        n = self._n_frames(run_time)
        frame0 = self.frames
        animations = [a for a in args if isinstance(a, Animation)]
        # Where the texts that fade out were, before the play moves anything.
        leaving = [g for g in (layout.glyphs_of(t) for t in layout.texts_in(
            [cast(Mobject, a.mobject) for a in animations if a.is_remover()])) if g is not None]
        # Manim draws the frames t in arange(0, run_time, 1/fps): n - 1/2 frames give exactly n.
        super().play(*args, run_time=(n - 0.5) / self.frame_rate, **kwargs)
        self.frames = frame0 + n
        self.after_frames(frame0, animations)
        if leaving:
            arriving = list(layout.texts_in([cast(Mobject, a.mobject) for a in animations
                                             if a.is_introducer()]))
            self._layout_faults(layout.crossings(leaving, arriving, frame0 / self.frame_rate,
                                                 self.video_duration))
        self.check_layout()
        if subcaption:
            self.say(subcaption, at_frame=frame0, spoken=spoken)

    def shows(self, mobject: Mobject) -> bool:
        """Whether any part of ``mobject`` is on screen (a group may be shown part by part)."""
        on_screen = set(self.get_mobject_family_members())
        return any(m in on_screen for m in mobject.get_family())

    def wait(self, duration: float = 1.0, stop_condition: Callable[[], bool] | None = None,
             frozen_frame: bool | None = None) -> None:
        """A frozen frame held ``duration`` seconds (rounded to frames); refuses updaters."""
        moving = [m for m in self.get_mobject_family_members() if m.updaters]
        if moving or self.updaters or stop_condition is not None:
            raise RuntimeError(
                f"wait with an updater attached ({moving[:3]}): remove updaters before waiting "
                "so the frame is frozen"
            )
        n = self._n_frames(duration)
        frame0 = self.frames
        # A frozen wait writes int(run_time * fps) frames: n + 1/2 frames gives exactly n.
        Scene.play(self, Wait(run_time=(n + 0.5) / self.frame_rate, frozen_frame=True))
        self.frames = frame0 + n
        self.after_frames(frame0, [])
        self.check_layout()

    def after_frames(self, frame0: int, animations: Sequence[Animation]) -> None:
        """Called after each ``play`` or ``wait`` drew frames ``frame0 .. self.frames - 1``, with
        the animations it played (none for a wait). The motion kit records rest holds here."""

    # -- the layout check --------------------------------------------------------------------

    def layout_bodies(self) -> list[Mobject]:
        """The drawn bodies no text may cover (balls, blocks, markers: the motion kit's)."""
        return []

    def check_layout(self) -> None:
        """Check the frame shown now (:mod:`scenes.kit.layout`): a fault fails the lesson,
        unless the lesson is pending (``layout.is_pending``): then its faults are recorded."""
        shown: set[int] = set()
        texts = list(layout.texts_in(self.mobjects, shown))
        bodies = [b for b in self.layout_bodies() if id(b) in shown]
        self._layout_faults(layout.violations(texts, bodies, self.video_duration))

    def _layout_faults(self, faults: Sequence[layout.Violation]) -> None:
        """Fail on the first fault not declared (record them all, for a pending lesson)."""
        for fault in faults:
            if fault.pair in self._allowed:
                self._allowed_used.add(fault.pair)
                continue
            if not self._layout_pending:
                raise layout.LayoutError(fault.message(), lesson=self.lesson.name,
                                         scene=type(self).__name__)
            if fault.key not in self._layout_seen:
                self._layout_seen.add(fault.key)
                self.layout_violations.append(fault)

    def allow_overlap(self, a: Mobject, b: Mobject, *, why: str) -> None:
        """Declare that the texts and formulas of ``a`` may overlap those of ``b`` (or a drawn
        body ``b``) from now on: an overlap that is meant, such as a cross-fade, declared where
        it is made. Each must hold a text, a formula or be a drawn body; a declaration no frame
        needed fails the lesson at its end."""
        if not why.strip():
            raise ValueError("allow_overlap needs why=...: say why the overlap is meant")
        bodies = self.layout_bodies()
        parties = []
        for name, mobject in (("a", a), ("b", b)):
            found = [mobject] if any(mobject is body for body in bodies) else \
                list(layout.texts_in([mobject]))
            if not found:
                raise layout.LayoutError(
                    f"allow_overlap({name}={mobject!r}) names no text, formula or drawn body: "
                    "name the mobjects whose overlap is meant", lesson=self.lesson.name,
                    scene=type(self).__name__)
            parties.append(found)
        pairs = frozenset(frozenset((id(x), id(y))) for x in parties[0] for y in parties[1]
                          if x is not y)
        self._declared.append(DeclaredOverlap(a, b, why, pairs))
        self._allowed |= pairs

    def _check_declarations(self) -> None:
        """Every declared overlap was needed by some frame (a stale one is removed)."""
        for declared in self._declared:
            if not declared.pairs & self._allowed_used:
                raise layout.LayoutError(
                    f"the overlap declared between {layout.describe(declared.first)} and "
                    f"{layout.describe(declared.second)} ({declared.why}) never happened: "
                    "remove the allow_overlap call", lesson=self.lesson.name,
                    scene=type(self).__name__)

    # -- what is shown ---------------------------------------------------------------------

    def add(self, *mobjects: Mobject | OpenGLMobject) -> TimelineScene:
        for mobject in mobjects:
            for member in mobject.get_family():
                if isinstance(member, Text | SingleStringMathTex) and \
                        not any(member is seen for seen in self.shown_texts):
                    self.shown_texts.append(member)
        super().add(*mobjects)
        return self

    def say(self, content: str, *, at_frame: int | None = None, spoken: str | None = None
            ) -> float:
        """Add a caption starting now (after the previous one ends): sized for reading, or,
        narrated, for its speech (see the module docstring). ``spoken`` replaces the words the
        rule (:mod:`scenes.speech.spoken`) would say for ``content``.

        Returns its duration in seconds. Waits first if the previous caption is still showing.
        """
        if at_frame is None:
            if self.frames < self._caption_end_frame:
                self.wait((self._caption_end_frame - self.frames) / self.frame_rate)
            at_frame = self.frames
        elif at_frame < self._caption_end_frame:
            raise RuntimeError(f"caption {content!r} would start while the previous one is "
                               "still showing; call finish_caption() first")
        offset = at_frame / self.frame_rate - self.time
        said = self._spoken(content, spoken)
        self.captions.append((content, said))
        if self.narrator is None:
            words = len(content.split())
            duration = max(CAPTION_MIN_S, CAPTION_LEAD_S + words / READING_WORDS_PER_SECOND)
            n = self._n_frames(duration)
            self.add_subcaption(content, duration=n / self.frame_rate, offset=offset)
        else:
            n = self._narrate(content, said, at_frame, offset)
        self._caption_end_frame = at_frame + n
        return n / self.frame_rate

    def _spoken(self, content: str, spoken: str | None) -> str:
        """The words the voice says for a caption (its own ``spoken`` text, through the rule);
        a caption the rule cannot say fails the lesson here, naming it."""
        try:
            return spoken_form(content if spoken is None else spoken)
        except Unsayable as error:
            raise LessonError(f"caption {content!r} cannot be spoken: {error}",
                              lesson=self.lesson.name, scene=type(self).__name__) from error

    @staticmethod
    def _sentences(content: str, words: str) -> list[tuple[str, str]]:
        """``(shown, spoken)`` per sentence of a caption said as ``words``: one cue each when
        the shown and the spoken text have as many sentences, else one cue for the whole."""
        shown_parts, spoken_parts = sentences(content), sentences(words)
        if len(shown_parts) == len(spoken_parts):
            return list(zip(shown_parts, spoken_parts, strict=True))
        return [(content, words)]

    def _narrate(self, content: str, words: str, at_frame: int, offset: float) -> int:
        """Add the cues of a narrated caption starting at ``at_frame``; returns its frames."""
        assert self.narrator is not None
        pause = self.narrator.settings.sentence_pause_s
        start = at_frame / self.frame_rate
        cues, speech = [], []
        t = start
        for shown, sentence in self._sentences(content, words):
            voice = self.narrator.speak(sentence)
            cues.append(SpokenCue(t, t + voice.duration, shown, sentence))
            speech.append(voice.samples)
            self.add_subcaption(shown, duration=voice.duration, offset=offset + (t - start))
            t += voice.duration + pause
        self._narrated.append(NarratedLine(tuple(cues), tuple(speech),
                                           self.narrator.sample_rate))
        spoken_s = cues[-1].end_s - start
        return math.ceil((spoken_s + NARRATION_PAUSE_S) * self.frame_rate - 1e-9)

    def narrate(self, *animations: Animation, caption: str, spoken: str | None = None,
                run_time: float = 0.8, hold: float = 0.0, poster: bool = False) -> None:
        """Play ``animations`` while the voice says ``caption`` (its words ``spoken``, if given),
        then hold the picture until the caption is done, plus ``hold`` seconds. With no
        animation the caption starts now, once the one before it is done. ``poster`` makes the
        frame the animations end on the poster (:meth:`mark_poster`)."""
        if animations:
            self.play(*animations, run_time=run_time, subcaption=caption, spoken=spoken)
        else:
            self.say(caption, spoken=spoken)
        if poster:
            self.mark_poster()
        self.finish_caption(extra=hold)

    def ask(self, *, top: float = theme.READOUT_TOP, x: float = 0.0,
            width: float = theme.TAKEAWAY_WIDTH,
            bottom: float = theme.CAPTION_SAFE_Y) -> None:
        """Ask the lesson's question (its table in the lessons file) before its key event: the
        prompt and the choices on screen, in the band from ``top`` down to ``bottom``,
        centred on ``x`` and at most ``width`` wide, said by the voice; the picture held
        :data:`THINK_S` for the learner to think (the course page pauses here); then the
        question fades, for the event to play. :meth:`reveal` says the answer after the
        event. A lesson without a question table asks nothing.

        The panel takes the first layout of :func:`question_panel` that fits the band."""
        question = self.lesson.question
        if question is None:
            return
        if self._asked_at is not None:
            raise RuntimeError("a lesson asks its question once")
        texts = [text for _, text in question.choices]
        panel = question_panel(question.prompt, texts, width=width, height=top - bottom)
        panel.move_to((x, top, 0.0), aligned_edge=UP)
        options = ", ".join([texts[0], *(t[:1].lower() + t[1:] for t in texts[1:-1])])
        last = texts[-1][:1].lower() + texts[-1][1:]
        self.narrate(FadeIn(panel), caption=f"{question.prompt} {options}, or {last}? "
                                            "Think before you watch.")
        self._asked_at = self.video_duration
        self.wait(THINK_S)
        self.play(FadeOut(panel), run_time=0.6)

    def reveal(self, why: str) -> None:
        """Say the question's answer, now that the event has played: the right choice and
        ``why``, in words a teacher would use."""
        question = self.lesson.question
        if question is None:
            return
        if self._asked_at is None:
            raise RuntimeError("reveal() answers a question ask() asked")
        assert self.answer is not None  # worked out with the question, in __init__
        right = question.text_of(self.answer)
        answer_text = f"The answer: {right[:1].lower()}{right[1:]}. {why}"
        start = self.video_duration if self.frames >= self._caption_end_frame \
            else self._caption_end_frame / self.frame_rate
        self.narrate(caption=answer_text)
        self.question = {
            "prompt": question.prompt,
            "choices": [{"key": k, "text": t} for k, t in question.choices],
            "answer": self.answer, "ask_s": round(self._asked_at, 3),
            "reveal_s": round(start, 3), "answer_text": answer_text,
        }

    def mark_poster(self) -> None:
        """Make the frame shown now the poster (the first call wins)."""
        if self.poster_time is None:
            self.poster_time = self.video_duration

    def finish_caption(self, extra: float = 0.0) -> None:
        """Hold the frame until the current caption has been read (plus ``extra`` seconds)."""
        remaining = self._caption_end_frame - self.frames + round(extra * self.frame_rate)
        if remaining > 0:
            self.wait(remaining / self.frame_rate)

    def title_card(self, subtitle: str | None = None) -> Mobject:
        """The lesson title at the top (scaled down only if it would not fit the usable
        frame)."""
        title = theme.text(self.lesson.title, theme.TITLE)
        theme.fit_width(title, theme.FRAME_RIGHT - theme.FRAME_LEFT)
        title.move_to((0, theme.TITLE_Y, 0.0))
        return title
