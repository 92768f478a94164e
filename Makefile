# The README's two commands: `make lessons` renders every lesson, `make test` runs the test suite.
# Both set the project up first when needed (tools/bootstrap.sh); the stamp makes a second run
# with nothing changed skip the set-up.

VENV  := .venv
STAMP := $(VENV)/.setup-stamp

.PHONY: lessons test setup lint

lessons: $(STAMP)
	$(VENV)/bin/collision-lessons render

test: $(STAMP)
	$(VENV)/bin/python -m pytest

setup: $(STAMP)

lint: $(STAMP)
	$(VENV)/bin/ruff check .
	$(VENV)/bin/mypy

$(STAMP): pyproject.toml tools/bootstrap.sh
	bash tools/bootstrap.sh
