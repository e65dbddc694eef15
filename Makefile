# The commands people type. Each installs what it needs on a fresh Debian 12 machine first.
PY      := /usr/bin/python3
BUILD   := build
JOBS    ?= 2

.PHONY: all deps build test test-cpp test-python demo bench bench-contact bench-engine stress clean

all: build

deps:
	@bash tools/install-deps.sh

build: deps
	@cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
	@ninja -C $(BUILD) -j $(JOBS)
	@bash tools/install-pth.sh

test: build
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS)
	@$(PY) -m pytest -q tests/python

# The main job: the wall-based triaxial test on a small default sample (300 pebbles, ~3 min), into
# a new time-stamped folder so that earlier results are never overwritten; then the shape gallery.
demo: build
	@$(PY) scripts/demo.py --out $(BUILD)/demo
	@$(PY) scripts/triaxialWalls.py outDir=$(BUILD)/demo/triaxialWalls-$$(date +%Y%m%d-%H%M%S)

bench: bench-contact bench-engine

bench-contact: build
	@mkdir -p $(BUILD)/bench
	@$(BUILD)/bench_contact $(BUILD)/bench/contact.csv
	@$(PY) scripts/bench/plot_contact.py $(BUILD)/bench/contact.csv $(BUILD)/bench/contact.png

bench-engine: build
	@$(PY) scripts/bench/bench_engine.py --out $(BUILD)/bench

# Longer checks than make test allows (~2 min): the settled sphere-limit deposition against YADE,
# and needles, discs and half-domes deposited together, then hit by a needle at 10 m/s.
stress: build
	@$(PY) scripts/checks/sphereDeposition.py
	@$(PY) scripts/checks/extremeShapes.py

clean:
	rm -rf $(BUILD) py/polyellipsoid/_polyellipsoid.so
