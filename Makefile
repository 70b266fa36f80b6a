# upexdyn-mj: GNU make entry points. `make setup` then `make test` on a fresh machine.
#
# The MoBL-ARMS data are never copied into the repository: RELEASE and TUTORIAL33 point at them and are
# exported to the Python code as UPEXDYN_RELEASE / UPEXDYN_TUTORIAL33 (absolute paths when the folders exist).
# Both paths contain spaces; every recipe quotes them.

PYTHON ?= .venv/bin/python
# An UPEXDYN_* variable already in the environment wins over the default location.
ifneq ($(UPEXDYN_RELEASE),)
RELEASE ?= $(UPEXDYN_RELEASE)
RELEASE := $(RELEASE)
endif
ifneq ($(UPEXDYN_TUTORIAL33),)
TUTORIAL33 ?= $(UPEXDYN_TUTORIAL33)
TUTORIAL33 := $(TUTORIAL33)
endif
RELEASE ?= ../shared/upstream/MoBL-ARMS Upper Extremity Model
TUTORIAL33 ?= ../shared/upstream/MoBL_ARMS_OpenSim_tutorial_33
OUT ?= results
FAMILY ?= ms41
# none: module 1; passive: module 2; identical: module 3 (`make gravity-elbow MUSCLES=passive`)
MUSCLES ?= none

# The console script next to $(PYTHON) (from `pip install -e .`), else the one on PATH.
UPEXDYN_RUN ?= $(if $(findstring /,$(PYTHON)),$(dir $(PYTHON)),)upexdyn-run
CLI = $(PYTHON) -m upexdyn_mj.cli

# Absolute if the folder exists (recipes and tests may change directory), else as given.
export UPEXDYN_RELEASE := $(shell cd "$(RELEASE)" 2>/dev/null && pwd || printf '%s' "$(RELEASE)")
export UPEXDYN_TUTORIAL33 := $(shell cd "$(TUTORIAL33)" 2>/dev/null && pwd || printf '%s' "$(TUTORIAL33)")

MS41_DIR = $(UPEXDYN_RELEASE)/Benchmarking Simulations/4.1 Model with Millard-Schutte Matched Curves
MJCF_DIR = assets/mjcf
# Fitted conversions and OpenSim path samples, shared by the targets (keyed by model file, poses and options).
CACHE = $(OUT)/cache

# Each family's module 6/7 model (all 50 muscles), as in experiments/families.toml; `make paths FAMILY=...`.
MODULE6_7_ms41 = $(MS41_DIR)/MOBL_ARMS_module6_7_CMC.osim
MODULE6_7_ms33 = $(UPEXDYN_RELEASE)/Benchmarking Simulations/3.3 Model with Millard-Schutte Matched Curves/MOBL_ARMS_module6_7_CMC.osim
MODULE6_7_millard41 = $(UPEXDYN_RELEASE)/Benchmarking Simulations/4.1 Model with Millard/MOBL_ARMS_module6_7_CMC.osim
MODULE6_7_schutte2014 = $(UPEXDYN_TUTORIAL33)/ModelFiles/MoBL_ARMS_module6_7_CMC.osim
MODULE6_7_demo = assets/osim/demo_arm.osim

.PHONY: setup test test-all test-oldest lint convert paths muscles report readme-results readme-suite gravity-shoulder gravity-elbow gravity-wrist gravity-all demo \
        emg-shoulder emg-elbow emg-wrist emg-all reach reach-all references benchmark setup-peer startup clean

setup:
	test -x .venv/bin/python || python3 -m venv .venv
	.venv/bin/python -m pip install --upgrade pip
	.venv/bin/python -m pip install -e '.[opensim,dev]'

test:
	$(PYTHON) -m pytest -q -m "not slow"

test-all:
	$(PYTHON) -m pytest -q

# The default suite on the oldest MuJoCo pyproject.toml allows (4.0.0), in a venv of its own.
test-oldest:
	test -x .venv-oldest/bin/python || python3 -m venv .venv-oldest
	.venv-oldest/bin/python -m pip install -q -e '.[opensim,dev]' 'mujoco==4.0.0'
	.venv-oldest/bin/python -m pytest -q -m "not slow"

lint:
	$(PYTHON) -m ruff check .
	$(PYTHON) -m ruff format --check .

# Start-up time of the CLI in fresh processes (module 1 and module 2 runs), pasted into README.md's startup block.
startup:
	$(PYTHON) benchmarks/startup.py --readme docs/results.md

# The default suite's counts and time as CI runs it (a fresh cache, then warm), pasted into README.md's suite block.
readme-suite:
	$(PYTHON) benchmarks/suite_time.py --warm-too --readme docs/results.md

# Muscle paths are fitted against OpenSim 4.6 (segments, conditional points, stand-ins; never --no-fit).
convert:
	"$(UPEXDYN_RUN)" convert "$(MS41_DIR)/MOBL_ARMS_module1_nomuscles.osim" \
		-o $(MJCF_DIR)/ms41_module1_nomuscles.xml --report $(MJCF_DIR)/ms41_module1_nomuscles.report.json --overwrite
	"$(UPEXDYN_RUN)" convert "$(MODULE6_7_ms41)" --fit --cache "$(CACHE)" \
		-o $(MJCF_DIR)/ms41_module6_7_CMC.xml --report $(MJCF_DIR)/ms41_module6_7_CMC.report.json --overwrite
	"$(UPEXDYN_RUN)" convert assets/osim/demo_arm.osim --fit --cache "$(CACHE)" \
		-o $(MJCF_DIR)/demo_arm.xml --report $(MJCF_DIR)/demo_arm.report.json --overwrite
	"$(UPEXDYN_RUN)" convert assets/osim/demo_arm_muscles.osim --fit --cache "$(CACHE)" \
		-o $(MJCF_DIR)/demo_arm_muscles.xml --overwrite

# The whole benchmark in MuJoCo (ms41 and schutte2014) and its report: $(OUT)/report/index.md, index.html, runs/.
report:
	"$(UPEXDYN_RUN)" report --out "$(OUT)/report" --overwrite

# The same, and README.md's "Results" table regenerated from it (so it never drifts from the report).
readme-results:
	"$(UPEXDYN_RUN)" report --out "$(OUT)/report" --overwrite --readme docs/results.md

# Muscle-path fidelity report of FAMILY's module 6/7 model: $(OUT)/paths/$(FAMILY)/paths.json, paths.md, plots/.
paths:
	$(if $(MODULE6_7_$(FAMILY)),,$(error FAMILY=$(FAMILY): paths knows ms41, ms33, millard41, schutte2014 and demo))
	"$(UPEXDYN_RUN)" paths "$(MODULE6_7_$(FAMILY))" --out "$(OUT)/paths/$(FAMILY)" --cache "$(CACHE)" --overwrite

# Muscle check of FAMILY's module 6/7 muscles: $(OUT)/muscles/$(FAMILY)/muscles.json, muscles.md. OpenSim's answers
# come from reference_results/opensim46/$(FAMILY)/muscle_check.json when made from the same file, else OpenSim runs.
ANSWERS = reference_results/opensim46/$(FAMILY)/muscle_check.json
muscles:
	$(if $(MODULE6_7_$(FAMILY)),,$(error FAMILY=$(FAMILY): muscles knows ms41, ms33, millard41, schutte2014))
	"$(UPEXDYN_RUN)" muscles "$(MODULE6_7_$(FAMILY))" --out "$(OUT)/muscles/$(FAMILY)" --overwrite \
		$(if $(wildcard $(ANSWERS)),--answers $(ANSWERS),--cache "$(CACHE)")

# Results are regenerated on every run: --overwrite replaces an earlier run's files in $(OUT)/<run>/.
gravity-shoulder:
	$(CLI) gravity --joint shoulder --family $(FAMILY) --muscles $(MUSCLES) --out "$(OUT)" --cache "$(CACHE)" --overwrite

gravity-elbow:
	$(CLI) gravity --joint elbow --family $(FAMILY) --muscles $(MUSCLES) --out "$(OUT)" --cache "$(CACHE)" --overwrite

gravity-wrist:
	$(CLI) gravity --joint wrist --family $(FAMILY) --muscles $(MUSCLES) --out "$(OUT)" --cache "$(CACHE)" --overwrite

gravity-all:
	$(MAKE) gravity-shoulder gravity-elbow gravity-wrist FAMILY=ms41
	$(MAKE) gravity-shoulder gravity-elbow gravity-wrist FAMILY=schutte2014

demo:
	$(CLI) gravity --joint elbow --model demo --pictures --out "$(OUT)" --overwrite

# Module 4: EMG-driven, one joint free (the wrist: deviation and flexion), FAMILY's module 2/4 file.
emg-shoulder:
	$(CLI) emg --joint shoulder --family $(FAMILY) --out "$(OUT)" --cache "$(CACHE)" --overwrite

emg-elbow:
	$(CLI) emg --joint elbow --family $(FAMILY) --out "$(OUT)" --cache "$(CACHE)" --overwrite

emg-wrist:
	$(CLI) emg --joint wrist --family $(FAMILY) --out "$(OUT)" --cache "$(CACHE)" --overwrite

emg-all:
	$(MAKE) emg-shoulder emg-elbow emg-wrist FAMILY=ms41
	$(MAKE) emg-shoulder emg-elbow emg-wrist FAMILY=schutte2014

# Module 7: the CMC-driven reach from the states CMC reached at 0.62 s.
reach:
	$(CLI) reach --family $(FAMILY) --out "$(OUT)" --cache "$(CACHE)" --overwrite

reach-all:
	$(MAKE) reach FAMILY=ms41
	$(MAKE) reach FAMILY=schutte2014

# Regenerates the committed OpenSim 4.6 runs in reference_results/opensim46/ (needs the data and OpenSim; about an
# hour: the module 4 runs take 1-3 min each, the reach 5-10 min). EXPERIMENTS=module4_elbow limits it.
references:
	$(PYTHON) -m upexdyn_mj.harness.references --family ms41 --family schutte2014 --family demo --overwrite \
		$(foreach e,$(EXPERIMENTS),--experiment $(e))

# MyoSuite's models (myo-sim), for make benchmark's rate against myoArm; without them that row says it was skipped.
setup-peer:
	.venv/bin/python -m pip install -e '.[peer]'

# Speed and fidelity measurements; standing and startup paste theirs into README.md's status and startup blocks
# (standing also writes $(OUT)/benchmark/benchmark.md and .json). paths_choice.py, run alone, adds the paths at every stage.
benchmark:
	$(PYTHON) benchmarks/module1_speed.py
	$(PYTHON) benchmarks/paths_speed.py
	$(PYTHON) benchmarks/modules23_speed.py
	$(PYTHON) benchmarks/driven_speed.py
	$(PYTHON) benchmarks/path_engine_speed.py
	$(PYTHON) benchmarks/standing.py --out $(OUT)/benchmark --readme README.md
	$(PYTHON) benchmarks/startup.py --readme docs/results.md

# Results and caches only: never assets/ (assets/osim is source; assets/mjcf holds the committed demo MJCF).
clean:
	rm -rf results build .pytest_cache .ruff_cache .mypy_cache
	rm -rf *.egg-info
	find . -path ./.venv -prune -o -type d -name __pycache__ -prune -exec rm -rf {} +
