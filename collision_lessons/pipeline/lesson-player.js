/* collision-lessons: the lesson player of the course page and of the SCORM packages.
 *
 * Every element with the class "lesson-player" holds a video element and a JSON script element
 * of class "lesson-data" with {lesson, duration, question} (collision_lessons/pipeline/page.py
 * writes both). Without JavaScript the video plays as it is:
 * everything below is added by this file.
 *
 * Predict, then watch: the video pauses at question.ask_s; the prompt and the choices appear as
 * buttons; an answer plays the video on; once playback passes question.reveal_s the page says
 * whether the prediction was right. While the question is unanswered, playing from any point at
 * or past ask_s (after a seek, say) pauses and asks first.
 *
 * SCORM 1.2 (only when <body data-scorm="1.2">, the lesson page of a package): the API is found
 * the standard way (window.parent, up to 7 levels, then window.opener and its parents); status
 * "incomplete" at start, "completed" once COMPLETE_FRACTION of the video has been played
 * (the union of the ranges this page saw play, never a seek), score 0 or 100 from the
 * prediction, one interaction, session time, the position as lesson_location (resumed on the
 * next launch), exit "suspend" when left incomplete. Every call is guarded: with no LMS the
 * page plays and asks all the same. docs/SCORM.md describes it for a course team.
 */
(function () {
  "use strict";

  var COMPLETE_FRACTION = 0.9;
  /* Seconds of video between two saves of the position, and of wall time between commits. */
  var LOCATION_EVERY_S = 5;
  var COMMIT_EVERY_S = 30;
  /* How close to ask_s/reveal_s (in wall seconds) the page starts checking on a timer as well
     as on timeupdate, which a browser fires only every quarter second or so. */
  var NEAR_S = 0.4;
  var SUSPEND_LIMIT = 4000;
  var LETTERS = "abcdefghijklmnopqrstuvwxyz";

  /* -- the LMS, if there is one -------------------------------------------------------- */

  function apiIn(win) {
    for (var level = 0; win && level <= 7; level += 1) {
      try {
        if (win.API) { return win.API; }
      } catch (e) { /* a window of another origin: look further up */ }
      var parent = null;
      try { parent = win.parent; } catch (e) { parent = null; }
      if (!parent || parent === win) { return null; }
      win = parent;
    }
    return null;
  }

  function findApi() {
    var api = apiIn(window);
    if (!api) {
      try { api = window.opener ? apiIn(window.opener) : null; } catch (e) { api = null; }
    }
    return api;
  }

  /* The LMS's API, initialised; with connect false (or no LMS found) every call does nothing. */
  function Lms(connect) {
    this.api = null;
    this.warned = false;
    var api = connect ? findApi() : null;
    if (api && this.call(api, "LMSInitialize", [""]) === "true") { this.api = api; }
  }
  Lms.prototype.call = function (api, name, args) {
    try {
      if (typeof api[name] !== "function") { return ""; }
      return String(api[name].apply(api, args));
    } catch (e) {
      if (!this.warned && window.console) {
        this.warned = true;
        window.console.warn("collision-lessons: the LMS's " + name + " failed: " + e);
      }
      return "";
    }
  };
  Lms.prototype.get = function (key) {
    return this.api ? this.call(this.api, "LMSGetValue", [key]) : "";
  };
  Lms.prototype.set = function (key, value) {
    return this.api ? this.call(this.api, "LMSSetValue", [key, String(value)]) === "true" : false;
  };
  Lms.prototype.commit = function () {
    if (this.api) { this.call(this.api, "LMSCommit", [""]); }
  };
  Lms.prototype.finish = function () {
    if (this.api) {
      this.call(this.api, "LMSFinish", [""]);
      this.api = null;
    }
  };

  function two(n) { return (n < 10 ? "0" : "") + n; }

  /* CMITimespan, HHHH:MM:SS.SS */
  function timespan(seconds) {
    var hundredths = Math.max(0, Math.round(seconds * 100));
    var h = Math.min(9999, Math.floor(hundredths / 360000));
    var m = Math.floor(hundredths / 6000) % 60;
    var s = Math.floor(hundredths / 100) % 60;
    var hh = String(h);
    while (hh.length < 4) { hh = "0" + hh; }
    return hh + ":" + two(m) + ":" + two(s) + "." + two(hundredths % 100);
  }

  /* CMITime, HH:MM:SS: the learner's clock */
  function clock(date) {
    return two(date.getHours()) + ":" + two(date.getMinutes()) + ":" + two(date.getSeconds());
  }

  function minutes(seconds) {
    var whole = Math.round(seconds);
    return Math.floor(whole / 60) + ":" + two(whole % 60);
  }

  /* -- played ranges -------------------------------------------------------------------- */

  function addRange(ranges, start, end) {
    if (!(end > start)) { return ranges; }
    var out = [], merged = [start, end];
    ranges.forEach(function (r) {
      if (r[1] < merged[0] || r[0] > merged[1]) { out.push(r); } else {
        merged = [Math.min(r[0], merged[0]), Math.max(r[1], merged[1])];
      }
    });
    out.push(merged);
    out.sort(function (a, b) { return a[0] - b[0]; });
    return out;
  }

  function total(ranges) {
    return ranges.reduce(function (sum, r) { return sum + (r[1] - r[0]); }, 0);
  }

  /* -- one player ----------------------------------------------------------------------- */

  function Player(root, lms) {
    var self = this;
    this.root = root;
    this.lms = lms;
    this.video = root.querySelector("video");
    var data = root.querySelector("script.lesson-data");
    this.data = JSON.parse(data ? data.textContent : "{}");
    this.question = this.data.question || null;
    this.answer = null;
    this.revealed = false;
    this.asking = false;
    this.ranges = [];
    this.last = null;
    this.stoppedAt = null;
    this.lastWall = 0;
    this.savedAt = -Infinity;
    this.committedAt = Date.now();
    this.started = Date.now();
    this.completed = false;
    this.finished = false;
    this.timer = null;
    if (this.question) { this.build(); }
    ["play", "playing", "seeked"].forEach(function (kind) {
      self.video.addEventListener(kind, function () { self.restart(); self.check(); });
    });
    this.video.addEventListener("seeking", function () { self.last = self.stoppedAt = null; });
    this.video.addEventListener("timeupdate", function () { self.sample(false); self.check(); });
    this.video.addEventListener("pause", function () { self.sample(true); self.save(true); });
    this.video.addEventListener("ended", function () { self.sample(true); self.save(true); });
    if (lms.api) { this.startScorm(); }
  }

  Player.prototype.duration = function () {
    var d = this.video.duration;
    return isFinite(d) && d > 0 ? d : Number(this.data.duration) || 0;
  };

  /* Playback starts (or goes on after a seek): count from here. The event comes a little
     after the video started to move: from where it stood, if it stood just before. */
  Player.prototype.restart = function () {
    var video = this.video;
    if (this.last === null && !video.paused && !video.seeking) {
      var t = video.currentTime, stood = this.stoppedAt;
      this.last = stood !== null && t >= stood && t - stood < 0.5 ? stood : t;
      this.lastWall = Date.now();
    }
  };

  /* The range played since the last sample, if it was played and not jumped to. A browser
     fires timeupdate as playback stops (paused already true): that sample ends the range. */
  Player.prototype.sample = function (stopping) {
    var video = this.video, t = video.currentTime, now = Date.now();
    if (video.seeking) { this.last = null; this.stoppedAt = null; return; }
    stopping = stopping || video.paused;
    if (this.last !== null) {
      var step = t - this.last;
      var allowed = (now - this.lastWall) / 1000 * (video.playbackRate || 1) * 1.5 + 0.5;
      if (step > 0 && step <= allowed) {
        this.ranges = addRange(this.ranges, this.last, t);
        this.progress();
      }
    }
    this.last = stopping ? null : t;
    this.stoppedAt = stopping ? t : null;
    this.lastWall = now;
    if (!stopping && Math.abs(t - this.savedAt) >= LOCATION_EVERY_S) { this.save(false); }
  };

  Player.prototype.playedFraction = function () {
    var d = this.duration();
    return d > 0 ? Math.min(1, total(this.ranges) / d) : 0;
  };

  /* -- the question ---------------------------------------------------------------------- */

  Player.prototype.build = function () {
    var self = this, q = this.question, id = "predict-" + this.data.lesson;
    var panel = document.createElement("section");
    panel.className = "predict";
    panel.setAttribute("aria-labelledby", id + "-prompt");
    var note = document.createElement("p");
    note.className = "predict-note";
    note.textContent = "Predict, then watch: at " + minutes(q.ask_s) +
      " the video pauses and asks you what will happen.";
    var prompt = document.createElement("p");
    prompt.className = "predict-prompt";
    prompt.id = id + "-prompt";
    prompt.textContent = q.prompt;
    var choices = document.createElement("div");
    choices.className = "predict-choices";
    choices.setAttribute("role", "group");
    choices.setAttribute("aria-labelledby", id + "-prompt");
    this.buttons = q.choices.map(function (choice) {
      var button = document.createElement("button");
      button.type = "button";
      button.textContent = choice.text;
      button.setAttribute("data-key", choice.key);
      button.addEventListener("click", function () { self.choose(choice.key); });
      choices.appendChild(button);
      return button;
    });
    var status = document.createElement("p");
    status.className = "predict-status";
    status.setAttribute("role", "status");
    status.setAttribute("aria-live", "polite");
    prompt.hidden = true;
    choices.hidden = true;
    panel.appendChild(note);
    panel.appendChild(prompt);
    panel.appendChild(choices);
    panel.appendChild(status);
    this.video.insertAdjacentElement("afterend", panel);
    this.panel = panel;
    this.note = note;
    this.prompt = prompt;
    this.choices = choices;
    this.status = status;
  };

  Player.prototype.keyText = function (key) {
    var found = this.question.choices.filter(function (c) { return c.key === key; })[0];
    return found ? found.text : key;
  };

  /* Pause at the question, tell the verdict after the reveal; on a timer near either. */
  Player.prototype.check = function () {
    var self = this, q = this.question, video = this.video;
    if (!q) { return; }
    var t = video.currentTime;
    if (this.answer === null) {
      if (!video.paused && !video.seeking && t >= q.ask_s) { this.ask(); }
    } else if (!this.revealed && t >= q.reveal_s) {
      this.reveal();
    }
    var next = this.answer === null ? q.ask_s : this.revealed ? null : q.reveal_s;
    if (this.timer !== null) { window.clearTimeout(this.timer); this.timer = null; }
    if (next !== null && !video.paused && t < next) {
      var wall = (next - t) / (video.playbackRate || 1);
      if (wall < NEAR_S) {
        this.timer = window.setTimeout(function () { self.timer = null; self.check(); },
                                       Math.max(10, wall * 1000));
      }
    }
  };

  /* Pause and ask; played on before an answer (its own controls), it pauses again. */
  Player.prototype.ask = function () {
    this.video.pause();
    if (this.asking) { return; }
    this.asking = true;
    this.note.hidden = true;
    this.prompt.hidden = false;
    this.choices.hidden = false;
    this.status.textContent = "The video is paused: choose your prediction to go on.";
    this.buttons[0].focus();
  };

  Player.prototype.choose = function (key) {
    if (this.answer !== null) { return; }
    this.answer = key;
    this.asking = false;
    this.buttons.forEach(function (button) {
      var chosen = button.getAttribute("data-key") === key;
      button.setAttribute("aria-pressed", chosen ? "true" : "false");
      button.disabled = true;
    });
    this.status.textContent = "You predicted: " + this.keyText(key) + ". Watch what happens.";
    this.record(key);
    this.video.focus();
    if (this.video.currentTime >= this.question.reveal_s) { this.reveal(); }
    var playing = this.video.play();
    if (playing && playing.catch) { playing.catch(function () { /* the learner plays */ }); }
  };

  Player.prototype.reveal = function () {
    this.revealed = true;
    var right = this.answer === this.question.answer;
    this.panel.classList.add(right ? "predict-right" : "predict-wrong");
    this.status.textContent = (right ? "Your prediction was right. "
      : "Your prediction was not right: you chose " + this.keyText(this.answer) + ". ") +
      this.question.answer_text;
  };

  /* A prediction from an earlier session (the LMS's suspend data): shown, not asked again. */
  Player.prototype.restoreAnswer = function (key) {
    if (!this.question || this.question.choices.every(function (c) { return c.key !== key; })) {
      return;
    }
    this.answer = key;
    this.note.hidden = true;
    this.prompt.hidden = false;
    this.choices.hidden = false;
    this.buttons.forEach(function (button) {
      button.setAttribute("aria-pressed", button.getAttribute("data-key") === key ? "true"
                                                                                   : "false");
      button.disabled = true;
    });
    this.status.textContent = "You predicted: " + this.keyText(key) + ".";
  };

  /* -- SCORM ------------------------------------------------------------------------------ */

  Player.prototype.startScorm = function () {
    var self = this, lms = this.lms;
    var status = lms.get("cmi.core.lesson_status");
    this.completed = status === "completed" || status === "passed";
    if (!this.completed) { lms.set("cmi.core.lesson_status", "incomplete"); }
    var saved = null;
    try { saved = JSON.parse(lms.get("cmi.suspend_data") || "null"); } catch (e) { saved = null; }
    if (saved && saved.v === 1) {
      if (Array.isArray(saved.played)) {
        saved.played.forEach(function (r) {
          if (Array.isArray(r) && isFinite(r[0]) && isFinite(r[1])) {
            self.ranges = addRange(self.ranges, Number(r[0]), Number(r[1]));
          }
        });
      }
      if (typeof saved.answer === "string") { this.restoreAnswer(saved.answer); }
    }
    /* A position saved by an earlier session (the LMS says entry "resume"): go on from it. */
    var location = parseFloat(lms.get("cmi.core.lesson_location"));
    if (isFinite(location) && location > 0) {
      var seek = function () {
        if (location < self.duration() - 1) {
          self.video.currentTime = location;
          self.savedAt = location;
        }
      };
      if (this.video.readyState >= 1) { seek(); } else {
        this.video.addEventListener("loadedmetadata", seek, {once: true});
      }
    }
    lms.commit();
    var leave = function () { self.finish(); };
    window.addEventListener("pagehide", leave);
    window.addEventListener("beforeunload", leave);
  };

  Player.prototype.progress = function () {
    if (!this.completed && this.lms.api && this.playedFraction() >= COMPLETE_FRACTION) {
      this.completed = true;
      this.lms.set("cmi.core.lesson_status", "completed");
      this.save(true);
    }
  };

  Player.prototype.suspendData = function () {
    var ranges = this.ranges.map(function (r) {
      return [Math.round(r[0] * 100) / 100, Math.round(r[1] * 100) / 100];
    });
    var text = JSON.stringify({v: 1, answer: this.answer, played: ranges});
    while (text.length > SUSPEND_LIMIT && ranges.length > 1) {
      var shortest = 0;
      ranges.forEach(function (r, i) {
        if (r[1] - r[0] < ranges[shortest][1] - ranges[shortest][0]) { shortest = i; }
      });
      ranges.splice(shortest, 1);
      text = JSON.stringify({v: 1, answer: this.answer, played: ranges});
    }
    return text;
  };

  /* The position and what was played; committed when asked or every COMMIT_EVERY_S. */
  Player.prototype.save = function (commit) {
    if (!this.lms.api) { return; }
    var t = this.video.currentTime;
    this.savedAt = t;
    this.lms.set("cmi.core.lesson_location", (Math.round(t * 10) / 10).toFixed(1));
    this.lms.set("cmi.suspend_data", this.suspendData());
    if (commit || Date.now() - this.committedAt >= COMMIT_EVERY_S * 1000) {
      this.committedAt = Date.now();
      this.lms.commit();
    }
  };

  Player.prototype.record = function (key) {
    var lms = this.lms, q = this.question;
    if (!lms.api) { return; }
    var right = key === q.answer;
    var n = parseInt(lms.get("cmi.interactions._count"), 10);
    var at = "cmi.interactions." + (isFinite(n) && n >= 0 ? n : 0) + ".";
    lms.set(at + "id", "predict-" + this.data.lesson);
    lms.set(at + "type", "choice");
    lms.set(at + "time", clock(new Date()));
    lms.set(at + "correct_responses.0.pattern", LETTERS.charAt(q.choices.map(function (c) {
      return c.key;
    }).indexOf(q.answer)));
    lms.set(at + "student_response", LETTERS.charAt(q.choices.map(function (c) {
      return c.key;
    }).indexOf(key)));
    lms.set(at + "result", right ? "correct" : "wrong");
    lms.set("cmi.core.score.min", "0");
    lms.set("cmi.core.score.max", "100");
    lms.set("cmi.core.score.raw", right ? "100" : "0");
    this.save(true);
  };

  Player.prototype.finish = function () {
    if (this.finished || !this.lms.api) { return; }
    this.finished = true;
    this.sample(true);
    var lms = this.lms;
    lms.set("cmi.core.session_time", timespan((Date.now() - this.started) / 1000));
    lms.set("cmi.core.exit", this.completed ? "" : "suspend");
    this.save(true);
    lms.finish();
  };

  function start() {
    var roots = document.querySelectorAll(".lesson-player");
    var scorm = document.body && document.body.getAttribute("data-scorm") === "1.2";
    var players = [];
    for (var i = 0; i < roots.length; i += 1) {
      /* One SCO, one lesson: only the first player of a package page reports. */
      players.push(new Player(roots[i], new Lms(scorm && i === 0)));
    }
    window.collisionLessonPlayers = players;
  }

  if (document.readyState === "loading") {
    document.addEventListener("DOMContentLoaded", start);
  } else {
    start();
  }
}());
