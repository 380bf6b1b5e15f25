# coverage_nav: `make setup` installs and builds, `make test` tests (all tiers), `make run` runs a mission.
SHELL := /bin/bash
.SHELLFLAGS := -eo pipefail -c
# ROS 1 from Debian needs Debian's Python: /usr/bin first, whatever else is on PATH.
export PATH := /usr/bin:/bin:/usr/sbin:/sbin:$(PATH)
ROOT := $(CURDIR)
WS := $(ROOT)/.catkin_ws
VENV := $(ROOT)/.venv
APT_PACKAGES := $(shell grep -v '^\s*\#' config/apt-packages.txt | grep -v '^\s*$$')
JOBS ?= 2
PYTEST_ARGS ?=

.PHONY: setup apt venv build test test-python test-cpp test-fast test-ros test-mission run demo bags clean
# The tiers run one after the other even under `make -j`: the ROS and mission tests time
# nodes against wall clock and share the cores with nothing else of ours.
.NOTPARALLEL:

setup: apt venv build

# Installs only when a package is missing, so a second run costs a dpkg query.
apt:
	@missing=$$(dpkg-query -W -f='$${Package} $${Status}\n' $(APT_PACKAGES) 2>/dev/null \
	    | awk '$$4 != "installed" {print $$1}'; \
	  for p in $(APT_PACKAGES); do dpkg-query -W $$p >/dev/null 2>&1 || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  echo "[setup] installing Debian packages: $$(echo $$missing | tr '\n' ' ')"; \
	  apt-get update; \
	  DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends $(APT_PACKAGES); \
	else echo "[setup] Debian packages: all present"; fi

$(VENV)/.stamp: requirements.txt
	@test -x $(VENV)/bin/python || /usr/bin/python3 -m venv --system-site-packages $(VENV)
	$(VENV)/bin/python -m pip install --quiet --disable-pip-version-check -r requirements.txt
	@touch $@

venv: $(VENV)/.stamp

build:
	@mkdir -p $(WS)/src
	@test -L $(WS)/src/coverage_nav || ln -sfn $(ROOT) $(WS)/src/coverage_nav
	cd $(WS) && catkin_make -j$(JOBS) -DCMAKE_BUILD_TYPE=Release \
	    -DPYTHON_EXECUTABLE=/usr/bin/python3 -DCATKIN_ENABLE_TESTING=ON > $(WS)/build.log 2>&1 \
	  || (tail -60 $(WS)/build.log; exit 1)
	@echo "[setup] catkin workspace built ($(WS))"

test: setup test-cpp test-python

# The Python tests by cost (pytest.ini): test/unit, test/ros, test/mission. `make test-fast`,
# test-ros and test-mission expect a workspace that `make setup` built (they only bring the venv up to date).
PYTEST := source env.sh && python -m pytest -q -p no:cacheprovider --timeout=600
# The unit tier is pure Python with no tight wall-clock bound, so it runs on all the machine's
# cores (pytest-xdist, whole modules per worker for their module fixtures).
UNIT_WORKERS ?= $(JOBS)
# Every tier runs even when an earlier one failed (a unit failure must not hide the ROS and
# mission results of a 20-minute run); the target fails if any tier did.
test-python:
	@status=0; for tier in test-fast test-ros test-mission; do \
	  $(MAKE) --no-print-directory $$tier || status=1; done; exit $$status

test-fast: venv
	$(PYTEST) -n $(UNIT_WORKERS) --dist loadfile test/unit $(PYTEST_ARGS)

# One test at a time: nodes, the simulator and their timing bounds.
test-ros: venv
	$(PYTEST) --durations=10 test/ros $(PYTEST_ARGS)

test-mission: venv
	$(PYTEST) --durations=10 test/mission $(PYTEST_ARGS)

# gtest targets registered by the C++ components (none yet is fine).
test-cpp:
	source env.sh && cd $(WS) && catkin_make -j$(JOBS) tests > $(WS)/tests_build.log 2>&1 \
	  || (tail -60 $(WS)/tests_build.log; exit 1)
	source env.sh && for t in $$(ls $(WS)/devel/lib/coverage_nav/test_* 2>/dev/null); do \
	  echo "[gtest] $$t"; $$t --gtest_brief=1; done

# The default mission: simple world, boustrophedon, move_base, amcl, rtf 4 (~5 min wall).
# `make run NAV=rl`: the same mission driven by the RL local planner (models/rl_controller/policy.pt).
NAV ?= move_base
run: setup
	source env.sh && python scripts/run_sim_mission --world simple --algorithm boustrophedon \
	    --navigation $(NAV) --localization amcl --rtf 4 --timeout 540 \
	    --out results/run_sim_mission-$$(date +%Y%m%d-%H%M%S)

# Plans with all six planners, then drives one plan with a pure-pursuit follower (no navigation).
demo: setup
	source env.sh && python scripts/run_demo

# The regression bags of test/bags/ (filter and localizer tests), made by the simulator.
bags: setup
	source env.sh && python scripts/record_bag --world maps/simple.world.yaml --route lawnmower \
	    --spacing 2.0 --out test/bags/simple.bag --rtf 2 --cloud-every 30
	source env.sh && python scripts/record_bag --world maps/circuit.world.yaml --route loop \
	    --laps 2 --margin 1.5 --out test/bags/circuit.bag --rtf 2 --cloud-every 120

clean:
	rm -rf $(WS)
