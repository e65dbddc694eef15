# The commands people type. Each installs what it needs on a fresh Debian 12 machine first.
PY      := /usr/bin/python3
BUILD   := build
JOBS    ?= 2

.PHONY: all deps build format test test-cpp test-python demo demo-walls demo-periodic demo-cyclic demo-pluviation paper bench bench-contact bench-engine bench-sheet bench-main bench-paper bench-scale bench-angular bench-mpy stress clean

all: build

deps:
	@bash tools/install-deps.sh

build: deps
	@cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
	@ninja -C $(BUILD) -j $(JOBS)
	@bash tools/install-pth.sh

test: build
	@bash tools/check-format.sh
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS)
	@$(PY) -m pytest -q tests/python

# The main job: the paper's membrane-confined triaxial test on a small default sample (300 pebbles,
# monotonic), into a new time-stamped folder so that earlier results are never overwritten; then
# the shape gallery.
STAMP = $$(date +%Y%m%d-%H%M%S)
demo: build
	@$(PY) scripts/demo.py --out $(BUILD)/demo
	@$(PY) scripts/triaxialMembrane.py outDir=$(BUILD)/demo/triaxialMembrane-$(STAMP)

# The other assemblies of the same sample, the cyclic load, and the paper's size (1,700 pebbles).
demo-walls: build
	@$(PY) scripts/triaxialWalls.py outDir=$(BUILD)/demo/triaxialWalls-$(STAMP)
demo-periodic: build
	@$(PY) scripts/triaxialPeriodic.py outDir=$(BUILD)/demo/triaxialPeriodic-$(STAMP)
demo-cyclic: build
	@$(PY) scripts/triaxialMembrane.py loading=cyclic outDir=$(BUILD)/demo/triaxialMembrane-cyclic-$(STAMP)
# Pebbles rained into a box of walls in 5 layers while the earlier ones settle: a template for deposits.
demo-pluviation: build
	@$(PY) scripts/pluviation.py outDir=$(BUILD)/demo/pluviation-$(STAMP)
paper: build
	@$(PY) scripts/triaxialMembrane.py nParticles=1700 loading=cyclic outDir=$(BUILD)/demo/triaxialMembrane-1700-$(STAMP)

bench: bench-contact bench-engine bench-sheet

bench-contact: build
	@mkdir -p $(BUILD)/bench
	@$(BUILD)/bench_contact $(BUILD)/bench/contact.csv
	@$(PY) scripts/bench/plot_contact.py $(BUILD)/bench/contact.csv $(BUILD)/bench/contact.png

# The engine-owned elastic membrane alone: us per step at the demo's and the paper's mesh sizes.
bench-sheet: build
	@mkdir -p $(BUILD)/bench
	@$(BUILD)/bench_sheet $(BUILD)/bench/sheet.csv

# The main job, its spheres twin and the same in YADE's gridpfacet membrane, phase by phase (engine,
# exchange, each YADE engine, the script), with the targets' ratios, and the script as it was when
# they were set (built from git once, 4 minutes); about 5 minutes.
bench-main: build
	@$(PY) scripts/bench/bench_main.py --filed --out $(BUILD)/bench
# `make paper`'s run (1,700 pebbles, cyclic) in the sheet and as d828a8c ran it; about 15 minutes.
bench-paper: build
	@$(PY) scripts/bench/bench_main.py --paper --filed --no-reference --out $(BUILD)/bench-paper

# 1e4, 1e5 and 1e6 pebbles beside YADE spheres: set-up, us per particle-step, memory per particle.
# About 15 minutes for 1e4 and 1e5 (make bench-scale SIZES=1e4,1e5); hours with 1e6, peak ~8 GB.
SIZES ?= 1e4,1e5,1e6
bench-scale: build
	@$(PY) scripts/bench/bench_scale.py --sizes $(SIZES) --out $(BUILD)/bench

bench-engine: build
	@$(PY) scripts/bench/bench_engine.py --out $(BUILD)/bench

# Angular particles (issue 22). Pairs: bench_angular_pairs, warm and cold contact times at levels
# 0-3 for separated, touching and penetrating pairs as ratios to sphere-sphere and to the smooth
# pair, errors against CGAL (200 configurations a class and level, ~1 min). Scenes: bench_angular.py,
# settled depositions of 1000 and 4000 angular particles (levels 1-3) beside smooth ones and YADE
# spheres, and at 1000 YADE's Polyhedra of the level-2 ones: us per particle-step, the engine's
# memory per particle, the issue's two targets. About 12 minutes (20 on a busy machine).
bench-angular: build
	@mkdir -p $(BUILD)/bench
	@t=$$(date +%s); $(BUILD)/bench_angular_pairs 200 $(BUILD)/bench/angular_pairs.csv && \
	  echo "pair level: $$(( $$(date +%s) - t )) s"
	@t=$$(date +%s); $(PY) scripts/bench/bench_angular.py --out $(BUILD)/bench && \
	  echo "scene level: $$(( $$(date +%s) - t )) s"

# yade.mpy strong scaling (scripts/mpi/deposition.py's scene, slabs along x): no mpy, then 1, 2 and 4
# workers (mpiexec -np workers+1, oversubscribed here); per rank time, mirrors, cross-rank pairs, bytes
# sent per step, and a model of 64 ranks. MPY_N pebbles (1e5: about 15 minutes on 2 cores).
MPY_N ?= 1e5
bench-mpy: build
	@$(PY) scripts/bench/bench_mpy.py --n $(MPY_N) --out $(BUILD)/bench

# Longer checks than make test allows (~10 min on an idle machine): the settled sphere-limit
# deposition against YADE; needles, discs and half-domes deposited together, then hit by a needle at
# 10 m/s; a static periodic packing's stress against the applied one; 1000 pebbles settled in a box
# (wall reactions = weight); 1e5 steps of an agitated dense packing; an angular particle resting on a
# face on a wall for 1e5 steps.
stress: build
	@$(PY) scripts/checks/sphereDeposition.py
	@$(PY) scripts/checks/extremeShapes.py
	@$(PY) scripts/checks/periodicStaticStress.py
	@$(PY) scripts/checks/deposition1000.py
	@$(PY) scripts/checks/densePacking1e5.py
	@$(PY) scripts/checks/angularResting.py

# Rewrites the C++ files as the committed .clang-format says (make test fails where one differs).
format: deps
	@bash tools/check-format.sh --fix

clean:
	rm -rf $(BUILD) py/polyellipsoid/_polyellipsoid.so
