# The README's two commands are `make demo` and `make test`; both create the venv they need.
PYTHON ?= python3
VENV ?= .venv
BIN := $(VENV)/bin
NOTE ?= bridge-check-note.pdf
# Debian packages WeasyPrint needs (Pango >= 1.44, HarfBuzz subsetting, a font).
DEB_PKGS := libpango-1.0-0 libpangoft2-1.0-0 libharfbuzz-subset0 fontconfig fonts-dejavu-core

.PHONY: demo test bench check-install sysdeps lint clean

sysdeps:
	@if ldconfig -p 2>/dev/null | grep -q 'libpango-1.0.so' && ldconfig -p | grep -q 'libpangoft2-1.0.so' \
	    && ldconfig -p | grep -q 'libharfbuzz-subset.so' && fc-list 2>/dev/null | grep -q .; then \
	  echo "system packages for WeasyPrint: present"; \
	elif [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null; then \
	  echo "installing system packages: $(DEB_PKGS)"; \
	  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $(DEB_PKGS) >/dev/null; \
	else \
	  echo "WeasyPrint needs system packages; run: sudo apt-get install -y $(DEB_PKGS)"; \
	fi

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip

$(VENV)/.installed-demo: $(BIN)/python pyproject.toml
	$(BIN)/pip install -q -e .
	@touch $@

$(VENV)/.installed-test: $(BIN)/python pyproject.toml
	$(BIN)/pip install -q -e '.[test,dev]'
	@touch $@ $(VENV)/.installed-demo

demo: sysdeps $(VENV)/.installed-demo
	$(BIN)/bridge-check -o $(NOTE)

test: sysdeps $(VENV)/.installed-test
	$(BIN)/python -m pytest -q

bench: $(VENV)/.installed-test
	for b in benchmarks/bench_*.py; do echo "== $$b"; $(BIN)/python $$b || exit 1; done

# A non-editable install into a fresh venv, used from outside the source tree.
check-install: sysdeps
	@set -e; d=$$(mktemp -d); trap 'rm -rf "$$d"' EXIT; \
	$(PYTHON) -m venv $$d/venv; $$d/venv/bin/pip install -q --upgrade pip; \
	$$d/venv/bin/pip install -q .; \
	cd $$d; \
	./venv/bin/bridge-check --no-confirm > /dev/null; \
	./venv/bin/bridge-check --no-confirm -o $$d/note.pdf > /dev/null; \
	test -s $$d/note.pdf; \
	./venv/bin/bridge-check init $$d/t.yaml && ./venv/bin/bridge-check $$d/t.yaml --no-confirm > /dev/null; \
	./venv/bin/python -c "import calc, solver; print('non-editable install OK:', calc.__file__)"

lint: $(VENV)/.installed-test
	$(BIN)/ruff check calc solver tests benchmarks

clean:
	rm -rf $(VENV) build *.egg-info .pytest_cache
