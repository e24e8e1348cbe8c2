# wearlib: make install | run | test | bench
# Uses the active virtual environment if there is one, otherwise creates .venv in the repository root.
SHELL := /bin/bash
PYTHON_BOOT ?= python3
ifdef VIRTUAL_ENV
VENV := $(VIRTUAL_ENV)
else
VENV := $(CURDIR)/.venv
endif
PY := $(VENV)/bin/python
STAMP := $(VENV)/.wearlib-installed
CORES ?= 2

.PHONY: install run test bench clean-results

$(PY):
	$(PYTHON_BOOT) -m venv $(VENV)

$(STAMP): pyproject.toml | $(PY)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[test]'
	touch $(STAMP)

install: $(STAMP)

run: install
	@if [ ! -f Snakefile ]; then echo "No campaign is defined yet (no Snakefile): the workflow issue has not landed." >&2; exit 2; fi
	PATH=$(VENV)/bin:$$PATH $(PY) -m snakemake --cores $(CORES)

test: install
	PATH=$(VENV)/bin:$$PATH $(PY) -m pytest -q

bench: install
	PATH=$(VENV)/bin:$$PATH $(PY) benchmarks/run_all.py

clean-results:
	rm -rf results .snakemake
