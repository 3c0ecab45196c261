"""The FMI 2.0 co-simulation FMU (target/fmu/rodwear.fmu, built by scripts/build-fmu), validated
and driven by fmpy, an independent FMI importer.

Environment: RODWEAR_FMU (the .fmu), RODWEAR_BIN (the rodwear CLI), both set by scripts/test.
"""

import json
import math
import os
import shutil
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, instantiate_fmu, read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave
from fmpy.validation import validate_fmu

ROOT = Path(__file__).resolve().parents[2]
FMU = Path(os.environ.get("RODWEAR_FMU", ROOT / "target/fmu/rodwear.fmu"))
BIN = Path(os.environ.get("RODWEAR_BIN", ROOT / "target/release/rodwear"))
WELL = ROOT / "wells/paper-example"


@pytest.fixture(scope="module")
def fmu():
    if not FMU.is_file():
        pytest.fail(f"{FMU} does not exist: run scripts/build-fmu")
    return str(FMU)


@pytest.fixture(scope="module")
def unzipped(fmu):
    d = extract(fmu)
    yield d
    shutil.rmtree(d, ignore_errors=True)


@pytest.fixture(scope="module")
def md(fmu):
    return read_model_description(fmu)


def vrs(md):
    return {v.name: v.valueReference for v in md.modelVariables}


class Log:
    """fmpy logger callback that keeps (status, message)."""

    def __init__(self):
        self.messages = []

    def __call__(self, env, instance, status, category, message):
        self.messages.append((status, message.decode()))

    def errors(self):
        return [m for s, m in self.messages if s >= 3]


def slave(md, unzipped, name="rodwear", log=None, guid=None):
    """An FMU2Slave instantiated with an optional logger (fmpy's own C logger proxy formats the
    variadic message) and an optional wrong GUID."""
    from ctypes import byref
    from fmpy import calloc, free
    from fmpy.fmi2 import (
        fmi2CallbackAllocateMemoryTYPE,
        fmi2CallbackFreeMemoryTYPE,
        fmi2CallbackFunctions,
        fmi2CallbackLoggerTYPE,
    )
    from fmpy.logging import addLoggerProxy

    s = FMU2Slave(
        guid=guid or md.guid,
        unzipDirectory=unzipped,
        modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName=name,
    )
    callbacks = None
    if log is not None:
        callbacks = fmi2CallbackFunctions()
        callbacks.logger = fmi2CallbackLoggerTYPE(log)
        callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        addLoggerProxy(byref(callbacks))
    s.instantiate(callbacks=callbacks)
    return s


def run_steps(s, v, steps, names, t0=0.0):
    refs = [v[n] for n in names]
    t = t0
    rows = []
    for h in steps:
        s.doStep(t, h)
        t += h
        rows.append(s.getReal(refs))
    return np.array(rows)


def test_validate_fmu_reports_no_problems(fmu):
    assert validate_fmu(fmu) == []


def test_model_description_declares_the_interface(md):
    names = {v.name: v for v in md.modelVariables}
    for n in ["well", "model", "node_spacing", "use_internal_unit"]:
        assert names[n].causality == "parameter"
    assert names["polished_rod_position"].causality == "input"
    for n in [
        "polished_rod_load",
        "pump_load",
        "max_contact_force",
        "max_contact_md",
        "couplings_in_contact",
        "tubing_wear_depth_max",
    ]:
        assert names[n].causality == "output"
    bins = [n for n in names if n.startswith("contact_force[")]
    assert bins == [f"contact_force[{i}]" for i in range(1, len(bins) + 1)] and len(bins) >= 10
    assert md.coSimulation.canHandleVariableCommunicationStepSize


def test_wrong_guid_gives_null(md, unzipped):
    log = Log()
    with pytest.raises(Exception, match="Failed to instantiate"):
        slave(md, unzipped, log=log, guid="{00000000-0000-0000-0000-000000000000}")
    assert any("GUID" in e for e in log.errors()), log.messages


def test_missing_well_folder_is_an_error_naming_the_path(md, unzipped):
    log = Log()
    s = slave(md, unzipped, log=log)
    v = vrs(md)
    missing = "/nonexistent/rodwear-well-%d"
    s.setString([v["well"]], [missing])
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    with pytest.raises(FMICallException) as e:
        s.exitInitializationMode()
    assert e.value.status == 3
    assert any(missing in m for m in log.errors()), log.messages
    s.freeInstance()


def test_illegal_call_sequences_are_errors_not_crashes(md, unzipped):
    log = Log()
    s = slave(md, unzipped, log=log)
    v = vrs(md)
    with pytest.raises(FMICallException) as e:
        s.doStep(0.0, 0.01)  # before initialisation
    assert e.value.status == 3
    assert "illegal call sequence" in log.errors()[-1]
    s.reset()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    s.doStep(0.0, 0.01)
    with pytest.raises(FMICallException) as e:
        s.doStep(0.01, -0.01)  # a negative step
    assert e.value.status == 3
    assert "-0.01" in log.errors()[-1]
    s.reset()
    with pytest.raises(FMICallException):
        s.setReal([v["polished_rod_load"]], [1.0])  # an output
    s.freeInstance()


def short_run(md, unzipped, name, model, steps, use_internal=True):
    s = slave(md, unzipped, name=name)
    v = vrs(md)
    s.setupExperiment(startTime=0.0)
    s.setInteger([v["model"]], [model])
    s.setBoolean([v["use_internal_unit"]], [use_internal])
    s.enterInitializationMode()
    s.exitInitializationMode()
    return s, v


OUTS = ["polished_rod_load", "pump_load", "max_contact_force", "contact_force[5]"]


def test_two_instances_in_one_process_give_the_results_of_each_alone(md, unzipped):
    steps = [0.01] * 100
    alone = {}
    for model in (1, 3):
        s, v = short_run(md, unzipped, f"alone{model}", model, steps)
        alone[model] = run_steps(s, v, steps, OUTS)
        s.terminate()
        s.freeInstance()
    a, v = short_run(md, unzipped, "a", 1, steps)
    b, _ = short_run(md, unzipped, "b", 3, steps)
    ra, rb, t = [], [], 0.0
    for h in steps:
        ra.append(run_steps(a, v, [h], OUTS, t)[0])
        rb.append(run_steps(b, v, [h], OUTS, t)[0])
        t += h
    assert np.array_equal(np.array(ra), alone[1])
    assert np.array_equal(np.array(rb), alone[3])
    for s in (a, b):
        s.terminate()
        s.freeInstance()


def test_reset_then_a_second_run_gives_the_first_runs_results(md, unzipped):
    steps = [0.004 + 0.002 * (i % 5) for i in range(120)]  # variable steps
    s, v = short_run(md, unzipped, "r", 1, steps)
    first = run_steps(s, v, steps, OUTS)
    s.terminate()
    s.reset()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    second = run_steps(s, v, steps, OUTS)
    assert np.array_equal(first, second)
    s.terminate()
    s.freeInstance()
