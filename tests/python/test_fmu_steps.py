"""The FMU under variable communication steps (it declares
canHandleVariableCommunicationStepSize): the model advances on its own internal time grid, so
how a master cuts time must not change its results.

- Driven by the well's own unit, the state on the grid is the same for any sequence of steps
  and an output at time t is the same function of t (linear between grid points): at the
  times two runs share, their outputs agree to rounding, 1e-9 of the output's range here.
- Driven by the input, the master's samples are all the FMU knows of the motion: runs with
  other steps see other samples, and agree with the internal unit to the first-order hold's
  error (the bound of test_fmu.py's input test, with the longest step).
- A step needing more than the FMU's limit of internal steps is refused at once, naming the
  longest step allowed; a long step within the limit completes and lands on the same state.

Environment: RODWEAR_FMU (the .fmu), set by scripts/test.
"""

import os
import shutil
import time
from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave

ROOT = Path(__file__).resolve().parents[2]
FMU = Path(os.environ.get("RODWEAR_FMU", ROOT / "target/fmu/rodwear.fmu"))
OUTPUTS = ["polished_rod_displacement", "polished_rod_load", "pump_load", "max_contact_force"]
GRID = 1e-3  # every step sequence below is made of whole milliseconds, except the tiny steps
SPAN = 12.0  # seconds: a whole cycle of the paper-example unit (10 s) and the next one's start


@pytest.fixture(scope="module")
def fmu():
    if not FMU.is_file():
        pytest.fail(f"{FMU} does not exist: run scripts/build-fmu")
    md = read_model_description(str(FMU))
    d = extract(str(FMU))
    yield md, d
    shutil.rmtree(d, ignore_errors=True)


def instance(fmu, internal=True):
    md, d = fmu
    s = FMU2Slave(
        guid=md.guid,
        unzipDirectory=d,
        modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName="steps",
    )
    s.instantiate()
    s.setupExperiment(startTime=0.0)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    if not internal:
        s.setBoolean([vr["use_internal_unit"]], [False])
    s.enterInitializationMode()
    s.exitInitializationMode()
    return s, vr


def run(fmu, steps, internal=True, signal=None):
    """Outputs after each step of `steps` (a list of step lengths, s): (times, rows)."""
    s, vr = instance(fmu, internal)
    refs = [vr[n] for n in OUTPUTS]
    t = 0.0
    times, rows = [], []
    for h in steps:
        if signal is not None:
            s.setReal([vr["polished_rod_position"]], [signal(t)])
        s.doStep(t, h)
        t += h
        times.append(t)
        rows.append(s.getReal(refs))
    s.terminate()
    s.freeInstance()
    return np.array(times), np.array(rows)


def whole_ms(total, draw):
    """Steps of whole milliseconds from `draw()` (in ms) until `total` seconds."""
    steps, n, end = [], 0, round(total / GRID)
    while n < end:
        k = min(draw(), end - n)
        steps.append(k * GRID)
        n += k
    return steps


def sequences():
    rng = np.random.default_rng(20261216)
    alternate = iter(lambda: None, 0)  # endless
    pattern = (10 if i % 2 == 0 else 11 for i, _ in enumerate(alternate))
    tiny = [1e-5] * 100  # 1 ms in steps far below the internal step
    return {
        "alternating 10/11 ms": whole_ms(SPAN, lambda: next(pattern)),
        "random 1-50 ms": whole_ms(SPAN, lambda: int(rng.integers(1, 51))),
        "tiny, then 1.499 s, then random 1-250 ms": tiny
        + [1.499]
        + whole_ms(SPAN - 1.5, lambda: int(rng.choice([1, 3, 7, 40, 250]))),
    }


@pytest.fixture(scope="module")
def reference(fmu):
    """The constant-step run, 1 ms steps (the common grid of all sequences)."""
    return run(fmu, [GRID] * round(SPAN / GRID))


def on_reference(times, t_ref):
    """Indices into t_ref of `times` that are whole milliseconds (within 1e-9 s), and the
    mask of those times."""
    k = np.rint(times / GRID).astype(int)
    mask = np.abs(times - k * GRID) <= 1e-9
    return k[mask] - 1, mask


@pytest.mark.parametrize("name", list(sequences().keys()))
def test_variable_steps_with_the_internal_unit_agree_with_constant_steps(fmu, reference, name):
    steps = sequences()[name]
    assert abs(sum(steps) - SPAN) < 1e-9
    t_ref, y_ref = reference
    times, rows = run(fmu, steps)
    idx, mask = on_reference(times, t_ref)
    assert mask.sum() >= 100, "too few common times to compare"
    assert np.allclose(t_ref[idx], times[mask], atol=1e-9)
    for j, name_out in enumerate(OUTPUTS):
        ref = y_ref[idx, j]
        got = rows[mask, j]
        scale = np.ptp(y_ref[:, j]) or 1.0
        err = np.abs(got - ref).max()
        print(f"{name}: {name_out} max |diff| {err:.3g} ({err / scale:.2e} of its range)")
        assert err <= 1e-9 * scale, (name_out, err, scale)
    # outputs between the common times are finite and within the reference's range (with
    # the margin of one 1 ms interval of the steepest change)
    load = rows[:, OUTPUTS.index("polished_rod_load")]
    ref_load = y_ref[:, OUTPUTS.index("polished_rod_load")]
    assert np.isfinite(rows).all()
    slope = np.abs(np.diff(ref_load)).max()
    assert ref_load.min() - slope <= load.min() and load.max() <= ref_load.max() + slope


def harmonic(t, stroke=6.0, period=10.0):
    return 0.5 * stroke * (1.0 - np.cos(2.0 * np.pi * t / period))


def test_variable_steps_of_the_input_agree_with_the_internal_unit_to_the_holds_error(fmu, reference):
    """The paper-example unit is harmonic (6 m, 6 spm): the same motion through the input,
    sampled at random steps of 1 to 20 ms, gives the internal unit's run to the hold's error.

    With steps h' then h the first-order hold ends a step off the signal by at most
    (h^2 + h h') / 2 max|u''| <= h_max^2 max|u''|; up to one internal grid step (< 5 ms on
    this well) runs past the communication point on the extrapolated path, and the rod
    rejoins the master's path within a grid step, off by at most h_max h_grid max|u''| at the
    end of a step shorter than the grid step. The speed is off by up to (h_max + h_grid)
    max|u''|, and the loads by twice the rod impedance times that (see test_fmu.py)."""
    rng = np.random.default_rng(7)
    steps = whole_ms(SPAN, lambda: int(rng.integers(1, 21)))
    times, rows = run(fmu, steps, internal=False, signal=lambda t: float(harmonic(t)))
    t_ref, y_ref = reference
    idx, mask = on_reference(times, t_ref)
    h, h_grid = 0.02, 5e-3
    u2 = 0.5 * 6.0 * (2.0 * np.pi / 10.0) ** 2
    pos = rows[:, OUTPUTS.index("polished_rod_displacement")]
    pos_err = np.abs(pos - harmonic(times)).max()
    pos_bound = (h * h + h * h_grid) * u2 * (1 + 1e-6) + 1e-12
    print(f"input at random steps: position max |diff| {pos_err:.3g} m (bound {pos_bound:.3g} m)")
    assert pos_err <= pos_bound
    area = np.pi * 0.022**2 / 4.0
    impedance = area * np.sqrt(210e9 * 7800.0)
    bound = 2.0 * impedance * (h + h_grid) * u2
    for name in ["polished_rod_load", "pump_load"]:
        j = OUTPUTS.index(name)
        err = np.abs(rows[mask, j] - y_ref[idx, j]).max()
        print(f"input at random steps: {name} max |diff| {err:.1f} N (bound {bound:.1f} N)")
        assert err <= bound, (name, err, bound)


def test_one_long_step_lands_on_the_constant_step_state(fmu, reference):
    t_ref, y_ref = reference
    times, rows = run(fmu, [SPAN])
    k = round(SPAN / GRID) - 1
    scale = np.ptp(y_ref, axis=0)
    assert (np.abs(rows[0] - y_ref[k]) <= 1e-9 * np.where(scale > 0, scale, 1.0)).all(), (
        rows[0],
        y_ref[k],
    )


def logged_instance(fmu, name):
    """An instantiated FMU2Slave whose logged messages (logging on) go to the returned list."""
    from ctypes import byref
    from fmpy import calloc, free
    from fmpy.fmi2 import (
        fmi2CallbackAllocateMemoryTYPE,
        fmi2CallbackFreeMemoryTYPE,
        fmi2CallbackFunctions,
        fmi2CallbackLoggerTYPE,
    )
    from fmpy.logging import addLoggerProxy

    md, d = fmu
    log = []
    callbacks = fmi2CallbackFunctions()
    callbacks.logger = fmi2CallbackLoggerTYPE(lambda env, inst, status, cat, msg: log.append(msg.decode()))
    callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    addLoggerProxy(byref(callbacks))
    s = FMU2Slave(
        guid=md.guid,
        unzipDirectory=d,
        modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName=name,
    )
    s.instantiate(callbacks=callbacks, loggingOn=True)
    # keep the callbacks alive as long as the instance
    s._rodwear_callbacks = callbacks
    return s, log


def test_a_huge_step_is_refused_at_once_saying_how_long_a_step_may_be(fmu):
    """doStep(0, 1e9) returns fmi2Error within a second (no work done), the logged message
    gives the limit, and the instance can be reset and run."""
    md, _ = fmu
    s, log = logged_instance(fmu, "huge")
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    t0 = time.perf_counter()
    with pytest.raises(FMICallException):
        s.doStep(0.0, 1e9)
    elapsed = time.perf_counter() - t0
    assert elapsed < 1.0, elapsed
    text = " ".join(log)
    assert "1000000000" in text and "at most" in text and "split it" in text, log
    s.reset()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    s.doStep(0.0, 0.5)
    s.terminate()
    s.freeInstance()


def test_an_input_jump_faster_than_any_unit_is_refused_naming_the_time(fmu):
    """A 1 m jump of the input within a 10 ms step asks for 100 m/s of the polished rod:
    fmi2Error at that step, with the speed and the time in the message, no diverged solver."""
    md, _ = fmu
    s, log = logged_instance(fmu, "jump")
    vr = {v.name: v.valueReference for v in md.modelVariables}
    s.setupExperiment(startTime=0.0)
    s.setBoolean([vr["use_internal_unit"]], [False])
    s.enterInitializationMode()
    s.exitInitializationMode()
    t = 0.0
    for _ in range(50):
        s.setReal([vr["polished_rod_position"]], [float(harmonic(t))])
        s.doStep(t, 0.01)
        t += 0.01
    s.setReal([vr["polished_rod_position"]], [float(harmonic(t)) + 1.0])
    with pytest.raises(FMICallException):
        s.doStep(t, 0.01)
    text = " ".join(log)
    assert "m/s" in text and "faster than 10 m/s" in text and "t = 0.51" in text, log
    assert "diverged" not in text
    s.freeInstance()
