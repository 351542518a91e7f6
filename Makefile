# g500_onshore: the two commands of the README, and the rest.
#   make demo   simulated harbour mission through ROS, analysed, with its report
#   make test   the whole test suite (pytest on the core in parallel, then the rostests on
#               real ROS graphs one at a time); make test-unit: the core part alone
# Both install what is missing first (Debian packages, the virtual environment, PyPI pins).
SHELL := /bin/bash
.DEFAULT_GOAL := help

VENV     := $(CURDIR)/.venv
PY       := $(VENV)/bin/python
UV       := $(VENV)/bin/uv
STAMP    := $(VENV)/.g500-setup
# numba's disk cache of the compiled loop (sim/kernels.py, sim/fastloop.py): rebuilt when their sources change
NUMBA_STAMP := $(VENV)/.g500-numba
NUMBA_SRC := $(addprefix src/g500_onshore/sim/,kernels.py _numba_kernels.py fastloop.py _numba_fastloop.py)
COLA2_MSGS := $(CURDIR)/build/cola2_msgs
# Debian's rospy only imports under Debian's /usr/bin/python3: the venv is made from it and
# comes first on PATH, /usr/bin next (catkin's PYTHON_EXECUTABLE trap).
export PATH := $(VENV)/bin:/usr/bin:$(PATH)
export ROS_PACKAGE_PATH := $(CURDIR)
export ROS_HOME ?= $(CURDIR)/build/ros_home
# bytecode is cached (__pycache__/, ignored by git) even where the environment says not to:
# without it every process of the tests compiled the package again (~20 s of the unit part)
unexport PYTHONDONTWRITEBYTECODE
export MPLBACKEND := Agg

.PHONY: help setup test test-unit test-ros demo soak onshore rviz bench clean

help:
	@echo "make demo    - run the simulated harbour mission through ROS and write its report"
	@echo "make test    - run the whole test suite"
	@echo "make bench   - print the performance figures against the spec's bars"
	@echo "make soak    - a two-hour survey through ROS in lockstep: memory, latency, bag and track sizes"
	@echo "make onshore - start the onshore bridge against \$$ROS_MASTER_URI"
	@echo "make rviz    - the operator's view (RViz, config/onshore.rviz) against \$$ROS_MASTER_URI"

setup: $(STAMP) $(NUMBA_STAMP)

$(STAMP): requirements.txt tools/setup-requirements.txt setup.py tools/debian-packages.txt tools/install-debian-packages.sh
	tools/install-debian-packages.sh
	[ -x $(PY) ] || /usr/bin/python3 -m venv --system-site-packages $(VENV)
	@# the pins are installed by uv (itself pinned, tools/setup-requirements.txt), bytecode
	@# included: ~9 s where pip took ~35 s (it compiles the bytecode on one core)
	$(PY) -m pip install -q --disable-pip-version-check -r tools/setup-requirements.txt
	$(UV) pip install -q --python $(PY) --compile-bytecode -r requirements.txt
	$(UV) pip install -q --python $(PY) --no-build-isolation --no-deps -e .
	$(PY) -m compileall -q -j 0 src test scripts   # the bytecode every test process would compile
	@mkdir -p $(ROS_HOME)
	@# the operator's rostopic/rosmsg/rqt_plot on the COLA2 topics: a cola2_msgs package built
	@# from the shipped definitions, only where no real cola2_msgs is installed
	/usr/bin/python3 -c "import cola2_msgs.msg" 2>/dev/null || $(PY) -m g500_onshore.interfaces.package $(COLA2_MSGS)
	touch $@

$(NUMBA_STAMP): $(STAMP) $(NUMBA_SRC)
	$(PY) -c "from g500_onshore.sim.kernels import compile_all; compile_all()"   # numba's disk cache: never compiled in a mission
	touch $@

# The unit part runs on 2 processes (pytest-xdist), the ROS part on 3 (beside each other, below): its longest test, the
# crash rostest, runs free at 2x for ~95 s and mostly waits, so two others run beside it
# (test/conftest.py deals the longest first). The unit part deals tests out one by one (a
# module-scoped fixture may be built once per process). The ROS part deals them out too: each
# rostest, ROS-tool and catkin test starts its own master on its own port; the RViz test and the
# netns missions share one process (xdist_group "desktop_and_netns") so that they never overlap.
# ROS tests live in test/, never in test/unit/
# (test/unit/conftest.py checks). `make test` runs both parts and fails if either fails.
UNIT_TESTS := -m "not rostest" -n 2
# (the ROS part does not collect test/unit/ nor the doctests: ~6 s of CPU less)
ROS_TESTS  := -m rostest -n 3 --dist loadgroup test --ignore=test/unit
UNIT_LOG   := $(CURDIR)/build/test-unit.log

# `make test` runs the two parts side by side: the ROS part leaves about a third of the two
# cores idle (its graphs wait on one another and the crash test on its vehicle's timeouts),
# which the unit part takes, at nice 10 so that the graphs keep the CPU they ask for (the
# rostests keep their bars under two busy processes: they were measured so). The fast engine's
# numba cache, which only the unit part uses, is compiled first in the unit part's shadow.
# The unit part's output goes to build/test-unit.log and is shown when both parts are done.
# 24 Dec: 212 s side by side against 73 s + 185 s one after the other.
test: $(STAMP)
	@mkdir -p $(dir $(UNIT_LOG)); echo "make test: the unit part runs beside the ROS part; its output: $(UNIT_LOG)"; \
	  ( nice -n 10 $(MAKE) --no-print-directory $(NUMBA_STAMP) && nice -n 10 $(PY) -m pytest $(UNIT_TESTS) ) \
	    > $(UNIT_LOG) 2>&1 & unit_pid=$$!; \
	  $(PY) -m pytest $(ROS_TESTS); ros=$$?; wait $$unit_pid; unit=$$?; \
	  echo "---- the unit part ($(UNIT_LOG))"; cat $(UNIT_LOG); \
	  echo "make test: unit part exit $$unit, ROS part exit $$ros"; [ $$unit -eq 0 ] && [ $$ros -eq 0 ]

test-unit: setup
	$(PY) -m pytest $(UNIT_TESTS)

test-ros: setup
	$(PY) -m pytest $(ROS_TESTS)

SCENARIO ?= harsh
TIME_FACTOR ?= 20

demo: setup
	$(PY) -m g500_onshore.cli demo --scenario $(SCENARIO) --time-factor $(TIME_FACTOR)

# A long survey (>= 2 simulated hours) through ROS in lockstep, as fast as the machine allows:
# the bridge's memory, cycle p99, bag size per hour, track and markers (issue 21; not in make test).
SOAK_ARGS ?=
soak: setup
	$(PY) -m g500_onshore.cli soak $(SOAK_ARGS)

onshore: setup
	roslaunch $(CURDIR)/launch_xml/onshore.launch

rviz: setup
	@[ -n "$$ROS_MASTER_URI" ] || { echo "make rviz: set ROS_MASTER_URI (the vehicle's master, or the one make demo prints)"; exit 2; }
	roslaunch $(CURDIR)/launch_xml/rviz.launch

bench: setup
	$(PY) -m g500_onshore.bench

clean:
	rm -rf build .pytest_cache .hypothesis
