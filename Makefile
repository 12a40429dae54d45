# One entry point. Every target that runs code first makes sure .venv exists.
PY ?= python3.11
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
# numba's cached code (freeway warm-up): made after the install, again when a source file changes
# (a cached function's own, or one it imports: agent/jitcache.py makes that code cold), and after
# make clean (which deletes the code and this stamp). Warm, the warm-up only loads.
COMPILED := $(VENV)/.compiled
SOURCES := $(shell find agent service -name '*.py' 2>/dev/null)
SEED ?= 0
EPISODES ?= 20
NET ?=
POLICY ?= rl
# Output folder of demo and scenario (default runs/demo, runs/scenario): make demo OUT=runs/x
OUT ?=

# The suite's worker processes (pytest-xdist): 2, the CI machine's cores; 0 runs it in one process.
TEST_WORKERS ?= 2

TABLE_EPISODES ?= 300
RESULTS := docs/results

.PHONY: setup test test-fast demo train train-sumo bench tables scenario serve cosim lint clean

$(STAMP): pyproject.toml
	@command -v $(PY) >/dev/null 2>&1 || { echo "$(PY) not found: install Python 3.11 (apt-get install python3.11 python3.11-venv)"; exit 1; }
	$(PY) -m venv $(VENV)
	$(BIN)/pip install --quiet --no-cache-dir --upgrade pip
	$(BIN)/pip install --quiet --no-cache-dir -e '.[dev,ray]'
	touch $(STAMP)

$(COMPILED): $(STAMP) $(SOURCES)
	$(BIN)/freeway warm-up
	touch $(COMPILED)

setup: $(STAMP) $(COMPILED)

test: setup
	$(BIN)/python -m pytest -q -n $(TEST_WORKERS)

test-fast: setup
	$(BIN)/python -m pytest -q -n $(TEST_WORKERS) -m "not slow"

lint: setup
	$(BIN)/ruff check agent service sumo_scenarios tests
	$(BIN)/ruff format --check agent service sumo_scenarios tests

# The main job: SUMO in-process (libsumo), the shipped SUMO model, SUMO's own drivers beside it.
demo: setup
	$(BIN)/freeway table3 --episodes $(or $(DEMO_EPISODES),10) --seed $(SEED) --out $(or $(OUT),runs/demo) --overwrite

# Two stages: 3M steps with exploration, then 0.8M greedy-ish steps at a lower learning rate.
# Both with the learner's defaults: mirrored replay, advantage learning (alpha 0.9) and the
# speed-detail encoding (named, as the shipped run's recorded command names it).
train: setup
	$(BIN)/freeway train --sim freeway --seed 1 --input-encoding speed-detail --out models/freeway
	$(BIN)/freeway train --sim freeway --seed 2 --init models/freeway/model.pt --lr 1e-4 \
		--eps-start 0.02 --steps 600000 --learning-starts 20000 --crash-margin 1 --out models/freeway/tuned

# The paper trains its SUMO policy on SUMO scenarios: we fine-tune our simulator's model there,
# gently (a small learning rate, little exploration); advantage learning as by default, and no
# mirroring, which is off in SUMO: its drivers are not left-right symmetric. It starts from
# stage 1's weights, which tuned/ held (checksum 6960a903...) until stage 2's crash margin beat them.
train-sumo: setup
	$(BIN)/freeway train --sim sumo --seed 0 --init models/freeway/model.pt --steps 200000 \
		--input-encoding speed-relative \
		--num-envs 4 --updates-per-step 1 --eps-start 0.1 --eps-end 0.1 --n-step 1 --gamma 0.97 --crash-weight 2 \
		--lr 5e-5 --learning-starts 10000 \
		--eval-every 20000 --eval-episodes 200 --out models/sumo

# freeway report: every table into docs/results.md, Table 3 into the README's Results.
tables: setup
	$(BIN)/freeway table1 --episodes $(TABLE_EPISODES) --seed $(SEED) --out $(RESULTS)/table1 --overwrite
	$(BIN)/freeway table2 --episodes $(TABLE_EPISODES) --seed $(SEED) --out $(RESULTS)/table2 --overwrite
	$(BIN)/freeway table3 --episodes $(TABLE_EPISODES) --seed $(SEED) --out $(RESULTS)/table3 --overwrite
	$(BIN)/freeway report $(RESULTS)/table1 $(RESULTS)/table2 $(RESULTS)/table3

# A folder that holds results is refused, as by the command, unless RESUME=1 (finish the same run)
# or OVERWRITE=1 (replace its results).
scenario: setup
	@$(BIN)/freeway scenario $(if $(NET),--net $(NET)) --policy $(POLICY) --episodes $(EPISODES) --seed $(SEED) --out $(or $(OUT),runs/scenario) $(if $(RESUME),--resume) $(if $(OVERWRITE),--overwrite) \
		|| { rc=$$?; [ $$rc -ne 2 ] || echo "make scenario: through make, --resume is RESUME=1, --overwrite OVERWRITE=1, --out OUT=DIR, --net NET=FILE" >&2; exit $$rc; }

serve: setup
	$(BIN)/freeway serve

cosim: setup
	$(BIN)/freeway cosim --episodes $(or $(COSIM_EPISODES),2) --seed $(SEED) --policy $(POLICY)

bench: setup
	$(BIN)/pip install --quiet -e '.[dev,ray,bench]'
	$(BIN)/python bench/bench_sim.py
	$(BIN)/python bench/bench_service.py
	$(BIN)/python bench/bench_sumo.py
	$(BIN)/python bench/bench_remote.py
	$(BIN)/python bench/bench_ray.py

clean:
	rm -rf runs .pytest_cache $(COMPILED)
	find agent service -name '*.nbi' -o -name '*.nbc' | xargs rm -f  # numba's cached code
