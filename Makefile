# The two commands of the README: `make demo` and `make test`. Both bootstrap .venv.
SHELL := /bin/bash
VENV := .venv
PY := $(VENV)/bin/python
PYTHON ?= python3

.PHONY: demo test quick lint bench chromium clean

$(VENV)/.runtime: pyproject.toml constraints.txt
	@$(PYTHON) -c 'import sys; sys.exit(sys.version_info < (3, 11))' || { echo "inbetweener needs Python 3.11 or newer ($(PYTHON) is older)"; exit 1; }
	@test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --disable-pip-version-check -c constraints.txt -e .
	@touch $@

$(VENV)/.test: $(VENV)/.runtime requirements-test.txt
	$(PY) -m pip install -q --disable-pip-version-check -c constraints.txt -r requirements-test.txt -e '.[distributed,studio]'
	@touch $@

# Blender (bpy) pins numpy<2, so the Blender oracle lives in a venv of its own and runs as a subprocess.
BLENDER_VENV := .venv-blender
$(BLENDER_VENV)/.installed: requirements-blender.txt
	@test -x $(BLENDER_VENV)/bin/python || $(PYTHON) -m venv $(BLENDER_VENV)
	$(BLENDER_VENV)/bin/python -m pip install -q --disable-pip-version-check -r requirements-blender.txt
	@touch $@

demo: $(VENV)/.runtime
	$(VENV)/bin/inbetweener demo leaves -o out/leaves.mp4 --contact-sheet out/leaves.png

# Debian's Chromium for the CSS easing oracle (the studio's browser tests will use it too).
chromium:
	@command -v chromium >/dev/null 2>&1 || { \
	  if [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then \
	    (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null) \
	      || echo "warning: could not install chromium; its oracle tests will be skipped"; \
	  else echo "warning: chromium is missing and cannot be installed here; its oracle tests will be skipped"; fi; }

# The Node peers (three.js, the Khronos glTF validator), pinned by the lockfile, installed into .node.
NODE_DIR := .node
$(NODE_DIR)/.installed: tests/oracles/node/package.json tests/oracles/node/package-lock.json
	@mkdir -p $(NODE_DIR)
	@cp tests/oracles/node/package.json tests/oracles/node/package-lock.json $(NODE_DIR)/
	@if command -v npm >/dev/null 2>&1; then cd $(NODE_DIR) && npm ci --no-audit --no-fund --silent && touch .installed; \
	  else echo "warning: npm is missing; the three.js and glTF validator checks will be skipped"; fi

# the linter and the formatter, over everything that is code
lint: $(VENV)/.test
	$(VENV)/bin/ruff check src tests bench
	$(VENV)/bin/ruff format --check src tests bench

test: lint $(VENV)/.test $(BLENDER_VENV)/.installed chromium $(NODE_DIR)/.installed
	$(PY) -m pytest -q

# the quick loop while working: every test but the slow ones (real peers in processes, films), under a minute
quick: $(VENV)/.test
	$(PY) -m pytest -q -m "not slow"

bench: $(VENV)/.test
	$(PY) bench/tracks.py
	$(PY) bench/rotation.py
	$(PY) bench/path.py
	$(PY) bench/morph.py
	$(PY) bench/render.py
	$(PY) bench/distributed.py
	$(PY) bench/studio.py
	$(PY) bench/startup.py

clean:
	rm -rf $(VENV) $(BLENDER_VENV) $(NODE_DIR) out .pytest_cache .hypothesis
