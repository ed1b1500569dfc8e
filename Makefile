# The two commands of the README.  Everything else is set-up they do on first use.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed

.PHONY: demo test fast mutate bench derive notebooks lab clean

$(STAMP): pyproject.toml constraints.txt
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -c constraints.txt -e '.[test,notebooks,bench,lab]'
	touch $(STAMP)

demo: $(STAMP)            ## the 1D verification table, then the paper's four examples (out/)
	$(PY) -m hydrolab.verify --out out
	$(PY) -m hydrolab.cli reproduce --out out/examples

test: $(STAMP)            ## unit tests, doctests and every notebook under nbval
	$(PY) -m pytest -q

fast: $(STAMP)            ## the fast suite: unit tests and doctests, no notebooks
	$(PY) -m pytest -q hydrolab tests --ignore=tests/test_browser.py --ignore=tests/test_bench.py

mutate: $(STAMP)          ## break the physics on purpose: every mutation must fail the fast suite
	$(PY) tests/mutation/mutate.py

bench: $(STAMP)           ## speed against error, scaling to 1e6 unknowns (about 7 min)
	$(PY) benchmarks/bench.py

lab: $(STAMP)             ## the course in JupyterLab
	$(VENV)/bin/jupyter lab notebooks/

derive: $(STAMP)          ## regenerate hydrolab/elements/_generated.py from the sympy derivation
	$(PY) -m hydrolab.derive

notebooks: $(STAMP)       ## re-execute the notebooks in place (stored outputs)
	for nb in notebooks/*.ipynb; do \
	  $(VENV)/bin/jupyter nbconvert --to notebook --execute --inplace "$$nb" || exit 1; done

clean:
	rm -rf $(VENV) out
