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


# ---------------------------------------------------------------------------------------------
# The FMU against the command line on the same well


def cli(*args, out):
    if not BIN.is_file():
        pytest.fail(f"{BIN} does not exist: cargo build --release")
    p = subprocess.run([str(BIN), *args, "--out", str(out)], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    return out


@pytest.fixture(scope="module")
def cli_reference(tmp_path_factory):
    """`rodwear longitudinal` (the periodic polished-rod card) and `rodwear simulate --cycles 2`
    (Table 1 of the recorded second cycle) on the paper-example well, the FMU's default."""
    lon = cli("longitudinal", str(WELL), out=tmp_path_factory.mktemp("lon"))
    sim = cli("simulate", str(WELL), "--cycles", "2", out=tmp_path_factory.mktemp("sim"))
    card = np.genfromtxt(lon / "cards.csv", delimiter=",", names=True)
    lsum = json.loads((lon / "summary.json").read_text())
    model = json.loads((sim / "summary.json").read_text())["models"][0]
    return {
        "card": card,
        "period": lsum["period_s"],
        "periodic_tolerance": lsum["periodic_tolerance"],
        "peak": lsum["peak_polished_rod_load_n"],
        "min": lsum["min_polished_rod_load_n"],
        "table1": model["table1"],
        "time_step": model["time_step_s"],
    }


def second_cycle(r, period):
    t = r["time"]
    return (t >= period - 1e-9) & (t <= 2 * period + 1e-9)


@pytest.mark.parametrize("steps_per_sample", [4, 3])
def test_two_cycles_match_rodwear_simulate(fmu, cli_reference, steps_per_sample):
    """Two pumping cycles through fmpy's simulate_fmu: the polished-rod load and the largest
    contact force of the second cycle equal what the CLI records.

    Communication steps of 10 ms and 7.5 ms (2 x period = 20 s is a multiple of 10 ms but not
    of 7.5 ms: the last step is 5 ms). The FMU integrates on its own internal grid (the RK4
    limit for 1.25 times the largest tension so far), not on the CLI's, and with the live
    longitudinal model rather than the CLI's cycle sampled every 5 ms.

    Tolerances:
    - polished-rod load: the longitudinal model stops warming up once a cycle's polished-rod
      load changes by less than `periodic_tolerance` (1e-3, relative) from the one before, so
      the live model's second cycle may differ from the recorded cycle by that much of the
      peak load;
    - max contact force: both integrate the same equations with axial loading equal to the
      above, on different time grids; the FMU's output is sampled only at the communication
      points (interpolated between its grid points), not at every transverse step, so its
      cycle maximum can fall short of the CLI's by the change of the peak force over half a
      sampling interval and by the grids' difference, 2 % allowed (1.6 % measured).
    """
    ref = cli_reference
    period = ref["period"]
    h = steps_per_sample * ref["time_step"]
    r = simulate_fmu(
        fmu,
        stop_time=2 * period,
        output_interval=h,
        output=["polished_rod_load", "max_contact_force", "max_contact_md"],
    )
    assert math.isclose(r["time"][-1], 2 * period, abs_tol=1e-9)
    m = second_cycle(r, period)
    t = r["time"][m] - period
    card = ref["card"]
    expected = np.interp(t, card["time_s"], card["polished_rod_load_n"], period=period)
    err = np.abs(r["polished_rod_load"][m] - expected).max()
    assert err <= ref["periodic_tolerance"] * ref["peak"], (err, ref["peak"])

    f = r["max_contact_force"][m]
    k = int(np.argmax(f))
    cli_max = ref["table1"]["max_force_n_per_m"]
    print(
        f"step {h * 1e3:.2f} ms: polished-rod load error {err:.3g} N ({err / ref['peak']:.2e} of peak); "
        f"max contact force {f[k]:.1f} vs CLI {cli_max:.1f} N/m ({f[k] / cli_max - 1.0:+.2e})"
    )
    assert abs(f[k] / cli_max - 1.0) <= 0.02, (f[k], cli_max)
    # at the same place and time: x in the CLI's Table 1 is the rod coordinate (MD at the
    # bottom of the stroke); the MD now is x - (S - u_s), within one rod joint
    assert abs(t[k] - ref["table1"]["max_time_s"]) <= 0.05
    md_cli_bottom = ref["table1"]["max_x_m"]
    assert md_cli_bottom - 6.0 - 9.0 <= r["max_contact_md"][m][k] <= md_cli_bottom + 9.0


# ---------------------------------------------------------------------------------------------
# Driven by a master's input


def harmonic(t, stroke=6.0, period=10.0):
    return 0.5 * stroke * (1.0 - np.cos(2.0 * np.pi * t / period))


# The FMU's internal grid step on paper-example is below this (its RK4 limit), s.
H_GRID = 5e-3


def hold_error_bound(h, stroke, period):
    """End-of-step position error of the FMU's extrapolated first-order hold on a harmonic
    input: each step's extrapolation ends h^2 max|u''| = h^2 (S/2) w^2 off the signal; the FMU
    takes that offset up gradually, at offset / h per unit time, from the end of its last grid
    step (up to H_GRID past the communication point), so what is left at the end of a step
    stays below h^2 max|u''| (1 + H_GRID / h) (plus rounding)."""
    return h * h * 0.5 * stroke * (2.0 * np.pi / period) ** 2 * (1.0 + H_GRID / h) * (1.0 + 1e-6) + 1e-12


def input_signal(t, x):
    sig = np.zeros(len(t), dtype=[("time", np.float64), ("polished_rod_position", np.float64)])
    sig["time"] = t
    sig["polished_rod_position"] = x
    return sig


OUTPUTS = ["polished_rod_displacement", "polished_rod_load", "pump_load", "max_contact_force"]


@pytest.fixture(scope="module")
def internal_cycle(fmu):
    return simulate_fmu(fmu, stop_time=10.0, output_interval=0.01, output=OUTPUTS)


def test_input_equal_to_the_internal_unit_gives_the_internal_units_loads(fmu, internal_cycle):
    """The paper-example unit is harmonic (6 m, 6 spm). Driving the FMU through its input with
    the same motion, sampled every 10 ms, reproduces the internal unit's loads.

    fmpy sets the input at the start of each step; the FMU extrapolates it to the end of the
    step with the slope from the previous sample (first-order hold), so the polished rod ends
    each step off by u(t+h) - 2u(t) + u(t-h) = h^2 u'', at most h^2 (S/2) w^2 = 1.2e-4 m here.
    Within a step it moves at constant speed, off the harmonic's by up to h |u''|
    = 0.012 m/s, plus the internal grid's overshoot (below); the rod string answers a change
    dv of the polished-rod speed with a load change Z dv, Z = E A / a = A sqrt(E rho) its
    impedance, and the wave reflected from the bottom can double that: the loads must agree
    to 2 Z (h + h_grid) max|u''| (550 N here, 0.9 % of the polished-rod load's range).
    """
    t = np.arange(0.0, 10.0 + 1e-9, 0.01)
    r = simulate_fmu(
        fmu,
        stop_time=10.0,
        output_interval=0.01,
        start_values={"use_internal_unit": False},
        input=input_signal(t, harmonic(t)),
        output=OUTPUTS,
    )
    ref = internal_cycle
    # the polished rod follows the input to the first-order hold's h^2 |u''|
    bound = hold_error_bound(0.01, 6.0, 10.0)
    assert np.abs(r["polished_rod_displacement"] - harmonic(r["time"])).max() <= bound
    # the internal unit's outputs are linear between the FMU's internal grid points (steps
    # below 5 ms on this well): off the harmonic by at most h^2/8 max|u''|
    grid = H_GRID**2 / 8.0 * 0.5 * 6.0 * (2.0 * np.pi / 10.0) ** 2
    assert np.abs(ref["polished_rod_displacement"] - harmonic(ref["time"])).max() <= grid
    assert np.abs(r["polished_rod_displacement"] - ref["polished_rod_displacement"]).max() <= bound + grid
    area = np.pi * 0.022**2 / 4.0  # paper-example rods: 22 mm, 210 GPa, 7800 kg/m3
    impedance = area * np.sqrt(210e9 * 7800.0)
    # the FMU's internal grid does not stop at the communication points: up to one grid step
    # (< 5 ms here) runs on the extrapolated input, and the rod then rejoins the master's path
    # within a grid step, so the speed is off by up to (h + h_grid) max|u''|
    load_bound = 2.0 * impedance * (0.01 + H_GRID) * 0.5 * 6.0 * (2.0 * np.pi / 10.0) ** 2
    for name in ["polished_rod_load", "pump_load"]:
        err = np.abs(r[name] - ref[name]).max()
        assert err <= load_bound, (name, err, load_bound)


def test_a_slower_input_stroke_lowers_the_dynamic_loads(fmu, internal_cycle):
    """The same 6 m stroke at half the speed (a 20 s period, half a cycle simulated): the
    dynamic part of the polished-rod load (inertia and viscous damping, both growing with
    speed) shrinks, so the downstroke's minimum load rises; the polished rod follows the
    input to the first-order hold's error."""
    t = np.arange(0.0, 10.0 + 1e-9, 0.01)
    slow = harmonic(t, period=20.0)
    r = simulate_fmu(
        fmu,
        stop_time=10.0,
        output_interval=0.01,
        start_values={"use_internal_unit": False},
        input=input_signal(t, slow),
        output=OUTPUTS,
    )
    bound = hold_error_bound(0.01, 6.0, 20.0)
    assert np.abs(r["polished_rod_displacement"] - harmonic(r["time"], period=20.0)).max() <= bound
    # position is positive down: the first half of each cycle is the downstroke; the slow
    # run's 10 s are its whole downstroke, the fast run's first 5 s are its
    fast = internal_cycle["polished_rod_load"][internal_cycle["time"] <= 5.0 + 1e-9]
    slow_load = r["polished_rod_load"]
    print("downstroke minimum polished-rod load: 6 spm", fast.min(), "3 spm", slow_load.min())
    assert slow_load.min() > fast.min()


# ---------------------------------------------------------------------------------------------
# fmpy's overhead


def best_of(n, f):
    times = []
    for _ in range(n):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return min(times)


def test_fmpy_at_10ms_steps_costs_at_most_1_5_times_the_cli_for_one_cycle(fmu, unzipped, md, tmp_path):
    """One 10 s cycle of the paper-example well: fmpy driving the FMU at 10 ms communication
    steps (1000 doStep calls, recording the outputs compared above) against `rodwear simulate
    --cycles 1`. Best of two each, so that a busy machine does not decide."""
    out = tmp_path / "cli"
    t_cli = best_of(2, lambda: cli("simulate", str(WELL), "--cycles", "1", out=out))
    t_fmu = best_of(
        2,
        lambda: simulate_fmu(
            unzipped,
            model_description=md,
            stop_time=10.0,
            output_interval=0.01,
            output=["polished_rod_load", "max_contact_force", "max_contact_md"],
        ),
    )
    record = {"cli_one_cycle_s": t_cli, "fmpy_one_cycle_10ms_s": t_fmu, "ratio": t_fmu / t_cli}
    (ROOT / "target/fmu").mkdir(parents=True, exist_ok=True)
    (ROOT / "target/fmu/fmpy-overhead.json").write_text(json.dumps(record, indent=1))
    print(f"fmpy at 10 ms steps {t_fmu:.3f} s, CLI {t_cli:.3f} s, ratio {t_fmu / t_cli:.2f}")
    assert t_fmu <= 1.5 * t_cli, record
