# Two commands do everything on a fresh machine: `make demo` and `make test`.
# Each installs the Debian packages it needs (tools/system-deps.sh: bubblewrap for both, chromium and
# chromium-driver for the tests) and creates .venv from the lock when it is missing.
PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed

.PHONY: demo test venv check lock clean bench system-demo system-test

$(STAMP): requirements.lock pyproject.toml
	@test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --disable-pip-version-check -r requirements.lock
	$(PY) -m pip install --quiet --disable-pip-version-check --no-deps --no-build-isolation -e .
	@touch $(STAMP)

venv: $(STAMP)

system-demo:
	@tools/system-deps.sh demo

system-test:
	@tools/system-deps.sh test

demo: system-demo $(STAMP)
	MPLBACKEND=Agg $(PY) -m coursekit demo

test: system-test $(STAMP)
	MPLBACKEND=Agg $(PY) -m pytest -q -n 2 --dist loadfile --no-loadscope-reorder --durations=30

check: $(STAMP)
	MPLBACKEND=Agg $(PY) -m coursekit check

bench: $(STAMP)
	MPLBACKEND=Agg $(PY) benchmarks/grading.py
	MPLBACKEND=Agg $(PY) benchmarks/sim.py

# Re-pin every dependency after editing requirements.in.
lock:
	$(PY) -m pip install --quiet -r requirements.in
	$(PY) -m pip freeze --exclude-editable > requirements.lock
	echo "wheel==$$($(PY) -c "import importlib.metadata as m; print(m.version('wheel'))")" >> requirements.lock
	echo "setuptools==$$($(PY) -c 'import setuptools; print(setuptools.__version__)')" >> requirements.lock
	sort -f requirements.lock -o requirements.lock

clean:
	rm -rf build dist .pytest_cache
