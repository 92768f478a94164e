"""The benchmark sections run end to end at tiny sizes and the page says what was measured.

The render section is only exercised in pieces here (a copy of the project, the encode-only
bound, one probed preview render): a full run of it renders every lesson at every quality.
"""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import pytest

from benchmarks.__main__ import SECTIONS, build_parser, run_bench
from benchmarks.config import preset
from benchmarks.core_bench import run_core_section
from benchmarks.machine import describe_machine
from benchmarks.report import FINDINGS, Section, Table, Target, fmt_err, fmt_time, render_markdown
from benchmarks.stress_bench import run_stress_section


@pytest.fixture(scope="module")
def core_section(tmp_path_factory: pytest.TempPathFactory) -> tuple[Section, Path]:
    figures = tmp_path_factory.mktemp("figures")
    return run_core_section(preset("tiny"), figures), figures


def test_the_core_section_measures_every_method_on_both_problems(core_section) -> None:
    section, figures = core_section
    assert section.not_measured is None
    a = {r["method"] for r in section.data["problem_a"]}
    b = {r["method"] for r in section.data["problem_b"]}
    for name in ("closed form (CM), Python loop", "naive numpy, eqs. (7)-(8) with temporaries",
                 "collision_core.collide, arrays", "exact Fraction", "sympy substitution",
                 "collision_core.simulate, one run per case", "stiff spring, dt = 0.0001 s",
                 "per-frame Euler, 15 steps/s", "pymunk, 60 steps/s"):
        assert name in a
    for name in ("collision_core.bounce_schedule", "collision_core.simulate (gravity, floor)",
                 "per-frame Euler, 60 steps/s", "pymunk, box floor, 15 steps/s",
                 "stiff spring floor, dt = 0.001 s"):
        assert name in b
    for row in section.data["problem_a"] + section.data["problem_b"]:
        assert row["timing"] is not None, row["method"]
        assert row["timing"]["median"] > 0
    for png in ("pareto_two_body.png", "pareto_bounce_apex.png", "pareto_bounce_time.png"):
        assert (figures / png).stat().st_size > 10_000


def test_the_core_methods_are_exact_to_rounding_and_the_failures_are_named(core_section) -> None:
    section, _ = core_section
    rows = {r["method"]: r for r in section.data["problem_a"] + section.data["problem_b"]}
    assert rows["collision_core.collide, arrays"]["errors"]["velocity_max"] < 1e-15
    assert rows["collision_core.bounce_schedule"]["errors"]["apex_rel_max"] < 1e-14
    assert rows["collision_core.simulate (gravity, floor)"]["counts"]["missed"] == 0
    assert "through the floor" in rows["per-frame Euler, 15 steps/s"]["note"]
    assert "unstable" in rows["stiff spring floor, dt = 0.001 s"]["note"]
    page_notes = " ".join(section.notes)
    assert "pymunk, segment floor, 15 steps/s" in page_notes


def test_the_core_targets_compare_against_their_bounds(core_section) -> None:
    section, _ = core_section
    names = [t.name for t in section.targets]
    assert any("memory-bandwidth bound" in n for n in names)
    assert any("clacks" in n for n in names)
    clacks = section.data["clacks"]
    assert clacks["loop_events"] == clacks["simulate_events"] == clacks["expected_events"]
    assert all(math.isfinite(t.ratio) and t.ratio > 0 for t in section.targets)
    assert section.data["bandwidth"]["bytes"] == 7 * 8 * preset("tiny").n_cases


def test_the_stress_section_tabulates_worst_errors(tmp_path: Path) -> None:
    section = run_stress_section(preset("tiny"), tmp_path)
    grid = section.data["grid"]["cells"]
    assert {c["ratio_exponent"] for c in grid} >= {-15, 15}
    assert max(c["worst_ulps"]["momentum"] for c in grid) < 64
    assert all(not c["energy_rises"] for c in grid)
    assert all(b["nan_count"] == 0 for b in section.data["bounce"])
    assert all(z["rel_error"] < 1e-9 for z in section.data["zeno"])
    assert section.data["clacks"]["events"] == section.data["clacks"]["expected"]
    assert "not measured in this run" in " ".join(section.notes)  # tiny skips the suite


def test_a_run_writes_the_page_and_the_results_with_unselected_sections_marked(
        tmp_path: Path) -> None:
    out = tmp_path / "docs" / "BENCHMARKS.md"
    _, ok = run_bench(preset("tiny"), [3], out, command="python -m benchmarks test",
                             log=lambda _: None)
    assert ok
    text = out.read_text()
    assert "## 3. Numerical stress" in text
    assert "Not measured in this run: section 1 was not selected" in text
    assert "Not measured in this run: section 2 was not selected" in text
    assert "load average at start" in text and "run time of the whole benchmark" in text
    raw = json.loads((tmp_path / "docs" / "benchmarks" / "results.json").read_text())
    assert raw["command"] == "python -m benchmarks test"
    assert [s["key"] for s in raw["sections"]] == ["core", "render", "stress", "cluster"]


def test_a_failing_section_is_written_as_not_measured_with_its_error(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import benchmarks.stress_bench as stress

    def broken(cfg, figures):
        raise RuntimeError("the stress run broke")

    monkeypatch.setattr(stress, "run_stress_section", broken)
    out = tmp_path / "B.md"
    _, ok = run_bench(preset("tiny"), [3], out, command="x", log=lambda _: None)
    assert not ok
    assert "it failed: RuntimeError: the stress run broke" in out.read_text()


def test_the_page_shows_targets_met_and_missed() -> None:
    s = Section("core", "1. Core")
    s.targets += [Target("fast", "1 s", "1 s", 1.0, 2.0), Target("slow", "9 s", "1 s", 9.0, 2.0)]
    t = Table("numbers", ["a", "b"])
    t.add("x|y", 1)
    text = render_markdown(describe_machine(), preset("tiny"), [s], command="c",
                           total_seconds=1.0, load_end=(0.0, 0.0, 0.0), docs=Path("docs"))
    assert "| fast | 1 s | 1 s | 1.00x | 2x | yes |" in text
    assert "| slow | 9 s | 1 s | 9.00x | 2x | **no** |" in text
    s.tables.append(t)
    assert "x\\|y" in render_markdown(describe_machine(), preset("tiny"), [s], command="c",
                                      total_seconds=1.0, load_end=(0, 0, 0), docs=Path("docs"))


def test_findings_measured_once_are_on_the_page_whether_or_not_their_section_ran() -> None:
    # The page is generated: what the harness no longer measures (the rejected impulse form,
    # the kit's measured changes) must come from the generator, dated, in every run.
    ran = Section("core", "1. Core")
    skipped = Section("render", "2. Render", not_measured="section 2 was not selected")
    text = render_markdown(describe_machine(), preset("tiny"), [ran, skipped], command="c",
                           total_seconds=1.0, load_end=(0, 0, 0), docs=Path("docs"))
    for key in ("core", "render"):
        assert FINDINGS[key]
        for finding in FINDINGS[key]:
            # Each with the date and the machine it was measured on.
            assert finding in text
            assert re.search(r"\b2026-\d\d-\d\d\b", finding) and "2-core build machine" in finding
    assert text.index(FINDINGS["render"][0]) > text.index("Not measured in this run: section 2")
    assert "impulse form" in FINDINGS["core"][0] and "at e = 0" in FINDINGS["core"][0]


def test_numbers_are_formatted_with_units_and_edge_cases() -> None:
    assert fmt_time(3.05e-3) == "3.05 ms" and fmt_time(412e-9) == "412 ns"
    assert fmt_err(0.0) == "0" and fmt_err(math.inf) == "inf" and fmt_err(3.1e-16) == "3.1e-16"


def test_the_bench_command_takes_its_presets_and_sections() -> None:
    parser = build_parser()
    args = parser.parse_args(["--quick", "--sections", "1,3"])
    assert args.sections == [1, 3] and args.quick
    assert parser.parse_args(["--preset", "tiny"]).preset == "tiny"
    assert sorted(SECTIONS) == [1, 2, 3, 4]
    for wrong in (["--sections", "5"], ["--preset", "huge"]):
        with pytest.raises(SystemExit):
            parser.parse_args(wrong)


def test_the_benchmarks_are_not_shipped_and_not_a_command_of_the_tool() -> None:
    import tomllib

    from collision_lessons.cli import build_parser

    with pytest.raises(SystemExit):
        build_parser().parse_args(["bench"])
    root = Path(__file__).resolve().parents[2]
    found = tomllib.loads((root / "pyproject.toml").read_text())["tool"]["setuptools"]
    assert not any(p.startswith("benchmarks") for p in found["packages"]["find"]["include"])
