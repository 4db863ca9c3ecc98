# anchor_predictor: set up, run, test. Everything runs from the virtual environment .venv
# and, where ROS starts, on the loopback interface only (never multicast to the network).
SHELL := /bin/bash
VENV ?= .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed

export ROS_AUTOMATIC_DISCOVERY_RANGE := LOCALHOST
export ROS_LOG_DIR ?= $(CURDIR)/log/ros

.PHONY: setup demo test bench clean

setup: $(STAMP)

$(STAMP): requirements.txt constraints.txt setup.py package.xml
	python3 -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -r requirements.txt -c constraints.txt
	$(PY) -m pip install --quiet --no-deps -e .
	touch $(STAMP)

# The main job on the bundled defaults.
demo: $(STAMP)
	$(VENV)/bin/anchor-predict --impact-speed 0 10 20 30 --plot out/figure3.png

test: $(STAMP)
	$(PY) -m pytest -q test

bench: $(STAMP)
	$(PY) scripts/benchmark_model.py

clean:
	rm -rf $(VENV) build install log out .pytest_cache
