# Bootstraps .venv on first use; every target works on a fresh clone.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

.PHONY: demo test bench hydro clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -e ".[test,bem,dask,openfast]"
	# OpenFAST v4 decks are read by openfast-io 4.1, beside the 5.0 that reads v5 ones (one name cannot be
	# installed twice): semisub imports it from here (semisub.openfast.V4_SIDE)
	$(BIN)/pip install --quiet --no-deps --target $(VENV)/openfast-io-4 "openfast-io==4.1.2"
	# ROSCO's published OpenFAST v5 decks (IEA-15-240-RWT UMaineSemi, NREL-5MW) and its controller
	# library, apart (its Python side needs WISDEM, which semisub does not): the importer's acceptance decks
	$(BIN)/pip install --quiet --no-deps --target $(VENV)/rosco-2.10 "rosco==2.10.6"
	touch $(STAMP)

demo: $(STAMP)
	$(BIN)/semisub run examples/chapter5.toml --out out/chapter5

# Two test workers on two cores, each (and every command it runs) with one BLAS/OpenMP thread:
# two multithreaded workers oversubscribe the cores (measured: 5 min 26 s against 4 min 42 s).
test: $(STAMP)
	OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 MKL_NUM_THREADS=1 $(BIN)/python -m pytest -q -n 2 --dist loadfile --durations=15

bench: $(STAMP)
	$(BIN)/python benchmarks/bench_simulation.py
	$(BIN)/python benchmarks/bench_design.py --elements 4,40,100,200
	$(BIN)/python benchmarks/bench_frequency.py
	$(BIN)/python benchmarks/bench_sweep.py
	$(BIN)/python benchmarks/bench_bem_symmetry.py
	$(BIN)/python benchmarks/bench_harmonics.py
	$(BIN)/python benchmarks/bench_loop_statistics.py
	$(BIN)/python benchmarks/bench_evaluate.py

clean:
	rm -rf $(VENV) build *.egg-info src/*.egg-info

# Full BEM grid at a fine mesh (2 m panels, 0.1–2.0 rad/s): minutes, cached afterwards.
hydro: $(STAMP)
	$(BIN)/semisub hydro examples/chapter5.toml --out out/hydro --set hydrodynamics.bem_panel_size=2.0
