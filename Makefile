# wearlib: make install | run | demo | report | resume | test | bench | step-study | test-slurm
# Uses the active virtual environment if there is one, otherwise creates .venv in the repository root.
# CONFIG=my.yaml (run, report, resume): a campaign file merged over config/config.yaml (snakemake --configfile).
SHELL := /bin/bash
PYTHON_BOOT ?= python3
ifdef VIRTUAL_ENV
VENV := $(VIRTUAL_ENV)
else
VENV := $(CURDIR)/.venv
endif
PY := $(VENV)/bin/python
STAMP := $(VENV)/.wearlib-installed
SLURM_STATE ?= /tmp/wearlib-slurm
CORES ?= 2
CONFIG ?=
REPORT ?= report.html
DEMO_CONFIG := tests/workflow/config.yaml
# --configfile last (or as --configfile=FILE): it takes every following word as another config file.
SMK_CONFIG = $(if $(CONFIG),--configfile=$(CONFIG),)
SNAKEMAKE = PATH=$(VENV)/bin:$$PATH $(PY) -m snakemake

.PHONY: install run demo report resume test test-slurm bench step-study clean-results

$(PY):
	$(PYTHON_BOOT) -m venv $(VENV)

$(STAMP): pyproject.toml | $(PY)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[test]'
	touch $(STAMP)

install: $(STAMP)

run: install
	@if [ ! -f Snakefile ]; then echo "No campaign is defined yet (no Snakefile): the workflow issue has not landed." >&2; exit 2; fi
	@echo "make run: each job logs to results/<campaign>/logs/<rule>/...log (what each job did, a failure's traceback)"
	$(SNAKEMAKE) --cores $(CORES) $(SMK_CONFIG)

# The tiny campaign (780 m track, 2 strategies, 2 iterations; about a minute) and its report.
demo: install
	$(SNAKEMAKE) --cores $(CORES) --configfile=$(DEMO_CONFIG)
	$(SNAKEMAKE) --report results/tiny/report.html --configfile=$(DEMO_CONFIG)
	@echo "demo: results in results/tiny/, report in results/tiny/report.html"

# The HTML report of the campaign CONFIG names (the default campaign without CONFIG).
report: install
	$(SNAKEMAKE) --report $(REPORT) $(SMK_CONFIG)

# Resume a run that was killed (kill -9, a power cut, a closed terminal): remove the lock the dead run left,
# then rerun what is missing or incomplete. Refused while a snakemake process still runs in this folder.
# No install step: resuming must not reinstall the package under a running campaign.
resume:
	@for p in $$(pgrep -f '[-]m snakemake|[b]in/snakemake' 2>/dev/null); do \
	  if [ "$$(readlink /proc/$$p/cwd 2>/dev/null)" = "$(CURDIR)" ]; then \
	    echo "make resume: snakemake (pid $$p) is still running in $(CURDIR); let it finish or stop it first" >&2; \
	    exit 1; \
	  fi; \
	done
	$(SNAKEMAKE) --unlock $(SMK_CONFIG)
	$(SNAKEMAKE) --cores $(CORES) --rerun-incomplete $(SMK_CONFIG)

test: install
	PATH=$(VENV)/bin:$$PATH $(PY) -m pytest -q

# The small tiny campaign through SLURM on a single-node cluster of this machine (needs root: it installs
# Debian's SLURM packages and starts the daemons; docs/workflow.md, "How CI tests it"). Starts the cluster with
# .ci/slurm-up unless one is up already, and then stops it again with .ci/slurm-down, also when the tests fail.
test-slurm: install
	@export SLURM_STATE=$(SLURM_STATE); \
	if [ ! -f "$$SLURM_STATE/up" ]; then trap 'st=$$?; bash .ci/slurm-down || st=1; exit $$st' EXIT; fi; \
	bash .ci/slurm-up && \
	PATH=$(VENV)/bin:$$PATH $(PY) -m pytest -q -s -m slurm --basetemp=/tmp/wearlib-test-slurm tests/workflow/test_slurm.py

# The cascade's step-size study (benchmarks/step_study.py; about 15-25 min): its table goes into docs/update.md.
step-study: install
	PATH=$(VENV)/bin:$$PATH nice -n 5 $(PY) benchmarks/step_study.py --steps-mm 0.2 0.1 0.05 0.025 0.0125 0.00625 --reference-step-mm 0.1 --coarse-steps 3 --adaptive-tolerances 0.1 0.05 --write-docs

bench: install
	PATH=$(VENV)/bin:$$PATH $(PY) benchmarks/run_all.py

clean-results:
	rm -rf results .snakemake
