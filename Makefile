# The course's commands. See README.md: `make book` and `make test` are the two set-up
# commands; `make lab` and `make serve` are for instructors and readers.
SHELL := /bin/bash
.SHELLFLAGS := -eu -o pipefail -c
.DEFAULT_GOAL := book

PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed
NPM    ?= npm
ASSETS := node_modules/.package-lock.json
HOST   ?= 127.0.0.1
PORT   ?= 8000
LAB_PORT ?= 8888
LAB_ARGS ?=
JOBS   ?= auto
export MPLBACKEND := Agg
export PYDEVD_DISABLE_FILE_VALIDATION := 1

.PHONY: book test pdf lab serve audit execute lock clean venv assignments slides

venv: $(STAMP)

# The venv is created from the pinned lock; coursekit itself is installed editable.
$(STAMP): requirements.lock pyproject.toml
	@$(PYTHON) -c 'import sys; assert sys.version_info >= (3, 11), "Python 3.11+ is needed, found " + sys.version' 
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade "pip>=24"
	$(PY) -m pip install --quiet -r requirements.lock
	$(PY) -m pip install --quiet --no-deps -e .
	touch $(STAMP)

# axe-core, the accessibility engine tests/test_accessibility.py injects into every page
# (package.json, pinned in package-lock.json). Without npm the book builds the same; the
# accessibility test then skips (it fails under CI).
$(ASSETS): package.json package-lock.json
	@if command -v $(NPM) >/dev/null 2>&1; then \
	  $(NPM) ci --no-audit --no-fund --ignore-scripts --loglevel=error; \
	else \
	  echo "npm not found: tests/test_accessibility.py will skip (axe-core is installed by npm)" >&2; \
	fi

## book: build the book from executed notebooks, warnings as errors. Notebooks whose
## executed copy (_build/executed/, e.g. from nbval in `make test`) is missing or stale
## are executed first, in parallel on every core. The coursekit wheel is built into the
## site, _build/html/_static/wheels/ (the students page links it).
book: $(STAMP) $(ASSETS)
	$(PY) -m coursekit.booktools build
	@echo
	@echo "The book is built: $(CURDIR)/_build/html/index.html"

## test: one pytest on every core: nbval of every notebook first (it keeps the notebooks
## it verified in _build/executed/), then the strict book build from those notebooks and
## the browser checks, beside the unit tests (see conftest.py). Any failure fails it.
test: $(STAMP) $(ASSETS)
	$(PY) -m pytest -n $(JOBS) --dist loadfile

## pdf: the whole course as one printable PDF, _build/pdf/coursekit.pdf: headless Chromium
## prints the built book (it runs `make book` first when there is none) page by page in the
## order of _toc.yml, behind a contents page; each explorer prints as what it draws at its
## starting state, with its starting numbers. Needs Debian's chromium and poppler-utils.
pdf: $(STAMP)
	@test -f _build/html/index.html || $(MAKE) book
	$(PY) -m coursekit.printbook --html _build/html --output _build/pdf/coursekit.pdf

## slides: one reveal.js deck per chapter, _build/slides/NN_name.html, and index.html listing
## them, from the executed notebooks (it runs `make book` first when one is missing). They work
## offline from file://: reveal.js (npm, package.json) and MathJax are copied beside them. A
## heading starts a slide; cell tags slide, subslide, fragment, notes, skip, show override.
slides: $(STAMP) $(ASSETS)
	@for nb in notebooks/*.ipynb; do test -f "_build/executed/$${nb%.ipynb}.ipynb" || { $(MAKE) book; break; }; done
	$(PY) -m coursekit.slides --out _build/slides

## lab: JupyterLab on the notebooks, for instructors (widgets work live). It starts for any user,
## root included (a container, a lab's shared image: Jupyter refuses root without --allow-root),
## and prints the URL to open, with its token. LAB_PORT picks the port; LAB_ARGS adds options
## (e.g. LAB_ARGS=--no-browser on a machine without a browser).
lab: $(STAMP)
	$(VENV)/bin/jupyter lab --ServerApp.root_dir=notebooks --ServerApp.ip=$(HOST) \
	  --ServerApp.port=$(LAB_PORT) $(if $(filter 0,$(shell id -u)),--allow-root) $(LAB_ARGS)

## serve: serve the built book on http://$(HOST):$(PORT)/
serve: $(STAMP)
	@test -f _build/html/index.html || { echo "no built book: run 'make book' first" >&2; exit 1; }
	@echo "Serving the book at http://$(HOST):$(PORT)/index.html (Ctrl-C to stop)"
	$(PY) -m http.server $(PORT) --bind $(HOST) --directory _build/html

## audit: recompute every published claim and compare with the book's verdicts
audit: $(STAMP)
	$(PY) -m coursekit audit

## assignments: every chapter's checked exercises as a self-grading otter-grader assignment in
## _build/assignments/chNN/: student/assignment_chNN.ipynb to hand out (statements, starter cells
## and the chapter's code they use; no solutions, no hidden tests) and autograder.zip, whose hidden
## tests grade with coursekit.exercises; the build fails unless every solution earns full marks.
## Grade handed-in notebooks (no Docker) into a CSV, one row per student and exercise:
## $(PY) -m coursekit.assignments grade SUBMISSIONS_DIR --out grades.csv
assignments: $(STAMP)
	$(PY) -m coursekit.assignments build --out _build/assignments --jobs 2

## execute: re-run every notebook top to bottom in a fresh kernel and store its outputs
## (after changing coursekit or a claim, so that nbval compares against fresh outputs)
execute: $(STAMP)
	for nb in notebooks/*.ipynb; do \
	  echo "executing $$nb"; \
	  $(VENV)/bin/jupyter nbconvert --to notebook --execute --inplace \
	    --ExecutePreprocessor.timeout=600 "$$nb"; \
	done

## lock: re-resolve requirements.lock from pyproject.toml's ranges (maintainers only)
lock:
	rm -rf .lockenv
	$(PYTHON) -m venv .lockenv
	.lockenv/bin/pip install --quiet --upgrade "pip>=24"
	.lockenv/bin/pip install --quiet ".[book,test,lab,instructor]"
	{ echo "# Fully pinned environment for the course; regenerate with 'make lock'."; \
	  echo "# Python $$(.lockenv/bin/python -c 'import platform; print(platform.python_version())')"; \
	  .lockenv/bin/pip freeze --exclude coursekit | LC_ALL=C sort -f; } > requirements.lock
	rm -rf .lockenv

clean:
	rm -rf _build .pytest_cache
