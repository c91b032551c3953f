# CFD-DEM validation harness. See README.md.
SHELL := /bin/bash
.SHELLFLAGS := -euo pipefail -c

VENV        ?= .venv
CACHE_DIR   ?= .cache
OPENFOAM_SRC = $(abspath $(CACHE_DIR))/openfoam-src/OpenFOAM-v1912
HARNESS      = $(VENV)/bin/harness
PYTEST_ARGS ?=
TIER        ?= smoke
SCHEDULER   ?= local

export OPENFOAM_SRC

.PHONY: setup setup-system setup-openfoam setup-python setup-coupling \
        test test-fast report nightly release bench clean mutation-check nightly-power install-nightly

## setup: everything a fresh Debian 12 machine needs (run as root); idempotent
setup: setup-system setup-openfoam setup-python setup-coupling
	@echo "setup: done"

setup-system:
	harness/setup/system-packages.sh

setup-openfoam: setup-system
	harness/setup/openfoam-source.sh $(CACHE_DIR)/openfoam-src

setup-python: setup-system
	harness/setup/python-env.sh $(VENV)

setup-coupling: setup-openfoam
	coupling/Allwmake

## test: the whole test suite (unit, verification, toolchain, integration)
test:
	@[ -x $(VENV)/bin/python ] || { echo "make test: run 'make setup' first" >&2; exit 1; }
	$(VENV)/bin/python -m pytest $(PYTEST_ARGS)

## test-fast: unit tests only (no toolchain, solvers, Slurm, LaTeX or browser)
FAST_MARKERS = not toolchain and not verification and not slurm and not integration
FAST_WORKERS ?= auto
test-fast:
	@[ -x $(VENV)/bin/python ] || { echo "make test-fast: run 'make setup' first" >&2; exit 1; }
	$(VENV)/bin/python -m pytest -m "$(FAST_MARKERS)" -n $(FAST_WORKERS) $(PYTEST_ARGS)

## report: run the $(TIER) campaign, post-process it and write the report
## (harness pipeline: harness/pipeline/driver.py; VERIFY=0 skips the physics verification);
## always writes the report, then exits 1 when a run, the verification or the results failed
VERIFY      ?= 1
NO_VERIFY    = $(if $(filter 0,$(VERIFY)), --no-verify)
report:
	$(HARNESS) pipeline $(TIER) --scheduler $(SCHEDULER) --on-regression print$(NO_VERIFY)

## nightly: the nightly tier in $(NIGHTLY_ROOT)/<date>-<commit>/; exit 1 on any failure (runs, verification, results, regression)
nightly:
	$(HARNESS) pipeline nightly --scheduler $(SCHEDULER) --on-regression exit$(NO_VERIFY)

release:
	$(HARNESS) pipeline release --scheduler slurm --on-regression exit-if-baseline$(NO_VERIFY)

bench:
	$(HARNESS) bench --json bench.json

clean:
	rm -rf coupling/platforms
	find coupling -type d -path '*/Make/linux64*' -prune -exec rm -rf {} +

## mutation-check: apply realistic physics bugs to a scratch copy and check that the
## suite catches every one (not part of `make test`; tens of minutes)
mutation-check:
	@[ -x $(VENV)/bin/python ] || { echo "make mutation-check: run 'make setup' first" >&2; exit 1; }
	$(VENV)/bin/python tests/mutation_check.py $(MUTATION_ARGS)

## nightly-power: the nightly regression's measured power (issue 21): make nightly on an
## unchanged tree twice and with each of four physics changes, one after another, each a
## commit of its own in a scratch worktree at POWER_SCRATCH (outside the work tree; hours)
POWER_SCRATCH ?= ../nightly-power
nightly-power:
	@[ -x $(VENV)/bin/python ] || { echo "make nightly-power: run 'make setup' first" >&2; exit 1; }
	$(VENV)/bin/python tests/nightly_power.py --scratch $(POWER_SCRATCH) $(POWER_ARGS)

## install-nightly: systemd user service + timer running `make nightly` every night
## (no root; UNIT_DIR, NIGHTLY_ROOT and ON_CALENDAR override the defaults)
UNIT_DIR    ?=
ON_CALENDAR ?= *-*-* 01:00:00
install-nightly:
	@[ -x $(VENV)/bin/python ] || { echo "make install-nightly: run 'make setup' first" >&2; exit 1; }
	$(VENV)/bin/python -m harness.pipeline.systemd install $(if $(UNIT_DIR),--unit-dir $(UNIT_DIR)) \
	    $(if $(NIGHTLY_ROOT),--nightly-root $(NIGHTLY_ROOT)) --on-calendar "$(ON_CALENDAR)"
