"""Issue 11 through fmpy: the FMU's `model` and `node_spacing` leave the well's own values in
place unless the master sets them, FMU states are checked against the instance's live ones, and
an empty GUID is refused.

Environment: RODWEAR_FMU (the .fmu, built by scripts/build-fmu).
"""

import os
import shutil
from ctypes import byref, c_size_t
from pathlib import Path

import numpy as np
import pytest
from fmpy import calloc, extract, free, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
    fmi2FMUstate,
)
from fmpy.logging import addLoggerProxy

ROOT = Path(__file__).resolve().parents[2]
FMU = Path(os.environ.get("RODWEAR_FMU", ROOT / "target/fmu/rodwear.fmu"))
S_SHAPED = ROOT / "wells/s-shaped"
PAPER = ROOT / "wells/paper-example"
OUTS = ["polished_rod_load", "pump_load", "max_contact_force", "contact_force[5]"]


@pytest.fixture(scope="module")
def md():
    if not FMU.is_file():
        pytest.fail(f"{FMU} does not exist: run scripts/build-fmu")
    return read_model_description(str(FMU))


@pytest.fixture(scope="module")
def unzipped(md):
    d = extract(str(FMU))
    yield d
    shutil.rmtree(d, ignore_errors=True)


@pytest.fixture(scope="module")
def v(md):
    return {x.name: x.valueReference for x in md.modelVariables}


class Log:
    """fmpy logger callback that keeps (status, message)."""

    def __init__(self):
        self.messages = []

    def __call__(self, env, instance, status, category, message):
        self.messages.append((status, message.decode()))

    def errors(self):
        return [m for s, m in self.messages if s >= 3]

    def texts(self):
        return [m for _, m in self.messages]


def instance(md, unzipped, log, guid, name="p"):
    """An FMU2Slave with a logger and logging on, instantiated with exactly `guid`."""
    s = FMU2Slave(
        guid=guid,
        unzipDirectory=unzipped,
        modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName=name,
    )
    callbacks = fmi2CallbackFunctions()
    callbacks.logger = fmi2CallbackLoggerTYPE(log)
    callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    addLoggerProxy(byref(callbacks))
    s.instantiate(callbacks=callbacks, loggingOn=True)
    return s


# ---------------------------------------------------------------------------------------------
# GUID


@pytest.mark.parametrize("guid", ["", " ", "\t"])
def test_an_empty_or_blank_guid_is_refused_with_a_message(md, unzipped, guid):
    log = Log()
    with pytest.raises(Exception, match="Failed to instantiate"):
        instance(md, unzipped, log, guid)
    errors = log.errors()
    assert len(errors) == 1, log.messages
    assert "fmuGUID is empty" in errors[0] and md.guid in errors[0], errors


def test_the_guid_with_a_space_around_it_is_refused(md, unzipped):
    log = Log()
    with pytest.raises(Exception, match="Failed to instantiate"):
        instance(md, unzipped, log, f" {md.guid}")
    assert any("does not match" in e for e in log.errors()), log.messages


# ---------------------------------------------------------------------------------------------
# model and node_spacing: the well's unless the master sets them


def test_model_and_node_spacing_start_at_zero_meaning_the_wells_own(md):
    names = {x.name: x for x in md.modelVariables}
    model, spacing = names["model"], names["node_spacing"]
    assert (model.start, model.min, model.max) == ("0", "0", "3")
    assert (spacing.start, spacing.min, spacing.unit) == ("0", "0", "m")
    for x in (model, spacing):
        assert "0 (the start value): [transverse]" in x.description
        assert "of well.toml" in x.description


def run(md, unzipped, v, well, model=None, node_spacing=None, steps=20):
    """Initialise on `well`, setting only the parameters given; the "loaded" log line and the
    outputs after `steps` steps of 10 ms."""
    log = Log()
    s = instance(md, unzipped, log, md.guid)
    s.setString([v["well"]], [str(well)])
    if model is not None:
        s.setInteger([v["model"]], [model])
    if node_spacing is not None:
        s.setReal([v["node_spacing"]], [node_spacing])
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    loaded = [m for m in log.texts() if " loaded: " in m]
    assert len(loaded) == 1, log.messages
    refs = [v[n] for n in OUTS]
    rows, t = [], 0.0
    for _ in range(steps):
        s.doStep(t, 0.01)
        t += 0.01
        rows.append(s.getReal(refs))
    params = (s.getInteger([v["model"]])[0], s.getReal([v["node_spacing"]])[0])
    s.terminate()
    s.freeInstance()
    return loaded[0], np.array(rows), params


def test_the_s_shaped_well_runs_at_its_own_12_5_ft_node_spacing(md, unzipped, v):
    assert 'node_spacing = "12.5 ft"' in (S_SHAPED / "well.toml").read_text()
    own_log, own, params = run(md, unzipped, v, S_SHAPED)
    assert params == (0, 0.0), "the parameters read back their start values"
    assert "model 1 (well.toml)" in own_log, own_log
    assert "node spacing 3.81 m (well.toml)" in own_log, own_log
    # the well's spacing set explicitly: the same run, bit for bit
    same_log, same, _ = run(md, unzipped, v, S_SHAPED, node_spacing=12.5 * 0.3048)
    assert "node spacing 3.81 m (parameter node_spacing)" in same_log, same_log
    assert np.array_equal(own, same)
    # another spacing: another run
    other_log, other, _ = run(md, unzipped, v, S_SHAPED, node_spacing=2.54)
    assert "node spacing 2.54 m (parameter node_spacing)" in other_log, other_log
    assert not np.array_equal(own, other)


def test_the_wells_transverse_model_stands_unless_model_is_set(md, unzipped, v, tmp_path):
    toml = (PAPER / "well.toml").read_text()
    assert "[transverse]\nmodel = 1\n" in toml
    (tmp_path / "well.toml").write_text(toml.replace("[transverse]\nmodel = 1\n", "[transverse]\nmodel = 2\n"))
    shutil.copy(PAPER / "survey.csv", tmp_path / "survey.csv")
    own_log, own, _ = run(md, unzipped, v, tmp_path, steps=60)
    assert "model 2 (well.toml)" in own_log and "node spacing 0.5 m (well.toml)" in own_log, own_log
    same_log, same, _ = run(md, unzipped, v, tmp_path, model=2, steps=60)
    assert "model 2 (parameter model)" in same_log, same_log
    assert np.array_equal(own, same)
    other_log, other, _ = run(md, unzipped, v, tmp_path, model=1, steps=60)
    assert "model 1 (parameter model)" in other_log, other_log
    assert not np.array_equal(own, other)


def test_reset_brings_back_the_wells_own_values(md, unzipped, v):
    log = Log()
    s = instance(md, unzipped, log, md.guid)
    s.setString([v["well"]], [str(S_SHAPED)])
    s.setReal([v["node_spacing"]], [2.54])
    s.reset()
    s.setString([v["well"]], [str(S_SHAPED)])
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    loaded = [m for m in log.texts() if " loaded: " in m]
    assert len(loaded) == 1 and "node spacing 3.81 m (well.toml)" in loaded[0], log.messages
    s.terminate()
    s.freeInstance()


@pytest.mark.parametrize("name,value", [("model", 4), ("model", -1), ("node_spacing", -0.5)])
def test_values_outside_min_and_max_are_refused_when_set(md, unzipped, v, name, value):
    log = Log()
    s = instance(md, unzipped, log, md.guid)
    with pytest.raises(FMICallException) as e:
        if name == "model":
            s.setInteger([v[name]], [value])
        else:
            s.setReal([v[name]], [value])
    assert e.value.status == 3
    assert f"{name} = {value}" in log.errors()[-1], log.messages
    s.freeInstance()


# ---------------------------------------------------------------------------------------------
# FMU states: only the instance's own live ones


def initialised(md, unzipped, log, name):
    s = instance(md, unzipped, log, md.guid, name=name)
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    return s


def test_a_freed_state_is_an_error_naming_the_function(md, unzipped):
    log = Log()
    a = initialised(md, unzipped, log, "a")
    state = a.getFMUstate()
    kept = fmi2FMUstate(state.value)
    a.freeFMUstate(state)
    assert not state.value, "fmi2FreeFMUstate sets the state to NULL"
    with pytest.raises(FMICallException) as e:
        a.setFMUstate(kept)
    assert e.value.status == 3
    assert log.errors()[-1].startswith("fmi2SetFMUstate: FMUstate is not a live state"), log.errors()
    a.reset()
    with pytest.raises(FMICallException):
        a.freeFMUstate(kept)
    assert log.errors()[-1].startswith("fmi2FreeFMUstate: FMUstate is not a live state"), log.errors()
    assert kept.value, "a refused free leaves the state as it was"
    size = c_size_t()
    with pytest.raises(FMICallException):
        a.fmi2SerializedFMUstateSize(a.component, kept, byref(size))
    assert log.errors()[-1].startswith("fmi2SerializedFMUstateSize: FMUstate is not a live state")
    # a live state is accepted there and refused only because serialisation is not supported
    live = a.getFMUstate()
    assert live.value != kept.value, "a handle is never handed out twice"
    with pytest.raises(FMICallException):
        a.fmi2SerializedFMUstateSize(a.component, live, byref(size))
    assert "not supported" in log.errors()[-1], log.errors()
    a.setFMUstate(live)
    a.freeFMUstate(live)
    a.freeInstance()


def test_a_state_of_one_instance_is_an_error_on_another(md, unzipped, v):
    log_a, log_b = Log(), Log()
    a = initialised(md, unzipped, log_a, "a")
    b = initialised(md, unzipped, log_b, "b")
    state = a.getFMUstate()
    with pytest.raises(FMICallException) as e:
        b.setFMUstate(state)
    assert e.value.status == 3
    assert "another instance's" in log_b.errors()[-1], log_b.messages
    with pytest.raises(FMICallException):
        b.freeFMUstate(state)
    # still a's: it rolls a back to time 0
    refs = [v[n] for n in OUTS]
    a.doStep(0.0, 0.01)
    after_one = a.getReal(refs)
    a.doStep(0.01, 0.01)
    a.setFMUstate(state)
    a.doStep(0.0, 0.01)
    assert a.getReal(refs) == after_one
    a.freeFMUstate(state)
    a.terminate()
    a.freeInstance()
    b.freeInstance()


def test_a_made_up_state_is_an_error_not_a_crash(md, unzipped):
    log = Log()
    a = initialised(md, unzipped, log, "a")
    with pytest.raises(FMICallException):
        a.setFMUstate(fmi2FMUstate(0x1234))
    assert "not a live state" in log.errors()[-1], log.messages
    a.freeInstance()
