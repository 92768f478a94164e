# The README's two commands: `make lessons` renders every lesson, `make test` runs the test suite.
# Both set the project up first when needed (tools/bootstrap.sh); the stamp makes a second run
# with nothing changed skip the set-up.

VENV  := .venv
STAMP := $(VENV)/.setup-stamp

.PHONY: lessons test setup lint stress bench

lessons: $(STAMP)
	$(VENV)/bin/collision-lessons render

test: $(STAMP)
	$(VENV)/bin/python -m pytest

setup: $(STAMP)

# The search for new counterexamples: every property-based test, fresh random seeds, 20x the
# suite's examples (tests/conftest.py). What it finds is pinned with @example.
stress: $(STAMP)
	COLLISION_HYPOTHESIS=search $(VENV)/bin/python -m pytest -m hypothesis -p no:cacheprovider

# Every benchmark, rewriting docs/BENCHMARKS.md (benchmarks/, run from the checkout).
bench: $(STAMP)
	$(VENV)/bin/python -m benchmarks

lint: $(STAMP)
	$(VENV)/bin/ruff check .
	$(VENV)/bin/mypy

$(STAMP): pyproject.toml tools/bootstrap.sh tests/scorm/package-lock.json
	bash tools/bootstrap.sh
