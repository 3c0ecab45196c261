"""Minimum-curvature positions of `rodwear trajectory` against wellpathpy, an independent
implementation (wellpathpy.mincurve.minimum_curvature), on every bundled survey and on random
surveys.

rodwear writes the minimum-curvature station positions to stations.csv and the smooth
trajectory (what the simulations use) to trajectory.csv: stations are checked to 1 mm on all
surveys, the smooth curve at the stations to 5 cm on the bundled wells.
"""
import csv
import math
import subprocess
from pathlib import Path

import numpy as np
import pytest
from wellpathpy.mincurve import minimum_curvature

FOOT = 0.3048
TOL_MC_M = 1e-3
TOL_SMOOTH_M = 0.05

MINIMAL_WELL = """name = "random"
[tubing]
inner_diameter = "62 mm"
outer_diameter = "73 mm"
[[rods]]
diameter = "22 mm"
length = "{length} m"
rod_length = "{rod_length} m"
coupling_diameter = "46 mm"
[pump]
plunger_diameter = "38.1 mm"
[unit]
stroke = "3 m"
speed = "6 spm"
"""


def read_survey(path: Path):
    """survey.csv read independently of rodwear: (md m, inc deg, azi deg) arrays."""
    rows = []
    header = None
    for raw in path.read_text().splitlines():
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        cells = [c.strip() for c in line.split(",")]
        if header is None:
            header = [c.lower() for c in cells]
            continue
        rows.append(dict(zip(header, (float(c) for c in cells))))
    md = np.array([r["md_m"] if "md_m" in r else r["md_ft"] * FOOT for r in rows])
    inc = np.array([r["inc_deg"] if "inc_deg" in r else math.degrees(r["inc_rad"]) for r in rows])
    azi = np.array([r["azi_deg"] if "azi_deg" in r else math.degrees(r["azi_rad"]) for r in rows])
    return md, inc, azi


def _columns(path: Path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(row[k]) for row in rows]) for k in rows[0]}


def run_trajectory(rodwear_bin, well: Path, out: Path, spacing: str):
    res = subprocess.run(
        [str(rodwear_bin), "trajectory", str(well), "--out", str(out), "--spacing", spacing],
        capture_output=True, text=True, timeout=120,
    )
    assert res.returncode == 0, res.stderr
    return _columns(out / "stations.csv"), _columns(out / "trajectory.csv")


def compare(md, inc, azi, stations, traj, label, smooth_tol=TOL_SMOOTH_M):
    tvd, north, east, dls = minimum_curvature(md, inc, azi, course_length=30)
    assert len(stations["md_m"]) == len(md)
    np.testing.assert_allclose(stations["md_m"], md, atol=1e-6)
    d_mc = np.sqrt((stations["north_m"] - north) ** 2 + (stations["east_m"] - east) ** 2
                   + (stations["tvd_m"] - tvd) ** 2)
    # DLS (deg/30 m) of each interval; wellpathpy's arccos form loses digits for tiny doglegs.
    np.testing.assert_allclose(stations["dls_deg_per_30m"][1:], dls[1:], atol=1e-4)
    # The smooth trajectory at the station MDs (trajectory.csv rows that hit the stations).
    idx = np.searchsorted(traj["md_m"], md - 1e-6)
    hit = np.abs(traj["md_m"][np.minimum(idx, len(traj["md_m"]) - 1)] - md) < 1e-6
    assert hit.all(), f"{label}: spacing does not hit every station"
    d_sm = np.sqrt((traj["north_m"][idx] - north) ** 2 + (traj["east_m"][idx] - east) ** 2
                   + (traj["tvd_m"][idx] - tvd) ** 2)
    print(f"{label}: max |rodwear MC - wellpathpy| = {d_mc.max() * 1e3:.2e} mm, "
          f"max |smooth - wellpathpy| = {d_sm.max() * 1e3:.2f} mm ({len(md)} stations)")
    assert d_mc.max() < TOL_MC_M, f"{label}: {d_mc.max()} m"
    if smooth_tol is not None:
        assert d_sm.max() < smooth_tol, f"{label}: {d_sm.max()} m"
    return d_mc.max(), d_sm.max()


# Spacing of trajectory.csv that hits every station of each bundled survey.
BUNDLED = {"paper-example": "10 m", "vertical": "100 m", "s-shaped": "100 ft", "3d-build-turn": "10 m"}


@pytest.mark.parametrize("name", sorted(BUNDLED))
def test_bundled_surveys_match_wellpathpy(rodwear_bin, repo_root, tmp_path, name):
    well = repo_root / "wells" / name
    md, inc, azi = read_survey(well / "survey.csv")
    stations, traj = run_trajectory(rodwear_bin, well, tmp_path / "out", BUNDLED[name])
    compare(md, inc, azi, stations, traj, name)


def random_survey(rng):
    """Random but plausible surveys: uneven integer-metre stations, straight runs, builds,
    drops and turns up to about 10 deg/30 m, azimuth across 0/360, sometimes a vertical top."""
    n = int(rng.integers(3, 80))
    steps = rng.integers(1, 61, size=n - 1).astype(float)
    md = np.concatenate([[0.0], np.cumsum(steps)])
    inc = np.zeros(n)
    azi = np.zeros(n)
    inc[0] = 0.0 if rng.random() < 0.4 else rng.uniform(0, 60)
    azi[0] = rng.uniform(0, 360)
    for i in range(1, n):
        rate = 0.0 if rng.random() < 0.2 else rng.uniform(0, 10) / 30.0  # deg per m
        inc[i] = np.clip(inc[i - 1] + rng.uniform(-0.6, 1.0) * rate * steps[i - 1], 0.0, 120.0)
        azi[i] = azi[i - 1] + rng.uniform(-1.5, 1.5) * rate * steps[i - 1]
    return md, np.round(inc, 6), np.round(azi % 360.0, 6) % 360.0


def test_random_surveys_match_wellpathpy(rodwear_bin, tmp_path):
    rng = np.random.default_rng(20261213)
    worst_mc = worst_sm = 0.0
    for k in range(25):
        md, inc, azi = random_survey(rng)
        well = tmp_path / f"w{k}"
        well.mkdir()
        with open(well / "survey.csv", "w") as f:
            f.write("md_m,inc_deg,azi_deg\n")
            for row in zip(md, inc, azi):
                f.write(",".join(f"{x:.6f}" for x in row) + "\n")
        length = max(9.0, math.floor(md[-1] / 9.0) * 9.0 - 9.0)
        length = min(length, md[-1])
        # A taper holds at least one rod: short random surveys get a short joint.
        (well / "well.toml").write_text(MINIMAL_WELL.format(length=length, rod_length=min(9.0, length)))
        stations, traj = run_trajectory(rodwear_bin, well, tmp_path / f"o{k}", "1 m")
        # The smooth curve is checked against minimum curvature on the bundled wells only:
        # on these tortuous random surveys (up to 10 deg/30 m in any direction, 60 m gaps)
        # minimum curvature's planar arcs and the smooth curve legitimately differ by several
        # centimetres (see crates/well/src/trajectory.rs); the figure is printed.
        a, b = compare(md, inc, azi, stations, traj, f"random {k}", smooth_tol=None)
        worst_mc, worst_sm = max(worst_mc, a), max(worst_sm, b)
    print(f"random surveys: worst MC difference {worst_mc * 1e3:.2e} mm, worst smooth {worst_sm * 1e3:.2f} mm")
