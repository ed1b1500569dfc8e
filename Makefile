# The two commands of the README.  Everything else is set-up they do on first use.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
PIP    := $(PY) -m pip install --quiet -c constraints.txt
BASE   := $(VENV)/.installed-base
COURSE := $(VENV)/.installed-course
FULL   := $(VENV)/.installed-test

.PHONY: demo test fast course mutate bench derive notebooks lab student book book-instructor clean

# one virtual environment, filled as far as the target needs: the package alone (demo), the
# course (lab), everything the test suite runs (test, bench, mutate)
$(BASE): pyproject.toml constraints.txt
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PIP) -e .
	touch $(BASE)

$(COURSE): $(BASE)
	$(PIP) -e '.[course]'
	touch $(COURSE)

$(FULL): $(BASE)
	$(PIP) -e '.[test]'
	touch $(COURSE) $(FULL)

demo: $(BASE)             ## the 1D verification table, then the paper's four examples (out/)
	$(PY) -m hydrolab.cli verify --out out
	$(PY) -m hydrolab.cli reproduce --out out/examples

# pytest-xdist: one worker per core, a notebook and its grading on one worker (conftest.py)
XDIST  := -n auto --dist loadgroup

test: $(FULL)             ## unit tests, doctests and every notebook under nbval
	$(PY) -m pytest -q $(XDIST)

fast: $(FULL)             ## the fast suite: unit tests and doctests, no notebooks
	$(PY) -m pytest -q $(XDIST) hydrolab tests --ignore=tests/test_browser.py --ignore=tests/test_bench.py \
	  --ignore=tests/test_exercises.py --ignore=tests/test_book.py

course: $(FULL)           ## execute every notebook's student version under nbgrader (about 3 min on 2 cores)
	HYDROLAB_STUDENT_RUNS=all $(PY) -m pytest -q $(XDIST) tests/test_exercises.py -k student_version_runs

mutate: $(FULL)           ## break the physics on purpose: every mutation must fail the fast suite
	$(PY) tests/mutation/mutate.py

bench: $(FULL)            ## speed against its peers, scaling to 1e6 unknowns, the scenes (about 15 min)
	$(PY) benchmarks/bench.py

lab: $(COURSE)            ## the course in JupyterLab
	$(VENV)/bin/jupyter lab notebooks/

student: $(FULL)          ## the course's student version (nbgrader: solutions and hidden tests removed)
	$(PY) tests/grading.py --student out/student

book: $(FULL)             ## the course book, student edition: no answers (out/book/index.html; offline)
	$(PY) book/build.py out/book student

book-instructor: $(FULL)  ## the course book, instructor edition: answers, hidden tests, Binder links
	$(PY) book/build.py out/book-instructor instructor

derive: $(COURSE)         ## regenerate the generated modules from the sympy derivations
	$(PY) -m hydrolab.derive

notebooks: $(FULL)        ## re-execute the notebooks in place (stored outputs)
	for nb in notebooks/*.ipynb; do \
	  HYDROLAB_HEADLESS=1 $(VENV)/bin/jupyter nbconvert --to notebook --execute --inplace "$$nb" \
	  || exit 1; done

clean:
	rm -rf $(VENV) out
