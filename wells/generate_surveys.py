#!/usr/bin/env python3
"""Writes the survey.csv of the bundled example wells (deterministic; run from the repo root).

Each well is a list of sections (MD range and the inclination / azimuth at its ends, varied
linearly in MD within it); stations are sampled at the given spacing. The surveys are
reconstructions or synthetic designs, not field data.
"""
import math


def profile(sections, md_end, step):
    """Stations every `step` from 0 to md_end (inclusive), inc/azi linear in each section."""
    n = int(round(md_end / step))
    rows = []
    for k in range(n + 1):
        md = min(k * step, md_end)
        inc, azi = sections[0][2], sections[0][4]
        for (a, b, i0, i1, z0, z1) in sections:
            if md >= a:
                f = min(1.0, (md - a) / (b - a))
                inc, azi = i0 + f * (i1 - i0), z0 + f * (z1 - z0)
        rows.append((md, inc, azi))
    return rows


def fmt(x):
    s = f"{x:.6f}".rstrip("0").rstrip(".")
    return s if s not in ("-0", "") else "0"


def write(path, header, rows, comment):
    with open(path, "w") as f:
        f.write(f"# {comment}\n")
        f.write(",".join(header) + "\n")
        for r in rows:
            f.write(",".join(fmt(x) for x in r) + "\n")


# paper-example: vertical to 350 m, build at 6 deg/30 m to 24 deg at 470 m (azimuth 60),
# hold, then drop to 12 deg while turning to azimuth 90 between 1050 and 1150 m, hold to 1400 m.
paper = profile(
    [(0, 350, 0, 0, 60, 60), (350, 470, 0, 24, 60, 60), (470, 1050, 24, 24, 60, 60),
     (1050, 1150, 24, 12, 60, 90), (1150, 1400, 12, 12, 90, 90)],
    1400, 10)
write("wells/paper-example/survey.csv", ["md_m", "inc_deg", "azi_deg"], paper,
      "Reconstruction of the seed paper's well (Fig. 4(a)): deviation sections near 400 m and 1100 m")

# vertical: a straight vertical hole, stations every 100 m.
vert = [(md, 0.0, 0.0) for md in range(0, 1201, 100)]
write("wells/vertical/survey.csv", ["md_m", "inc_deg", "azi_deg"], vert, "Vertical well")

# s-shaped, field units, stations every 100 ft: vertical to 1000 ft, build 2 deg/100 ft to
# 20 deg at 2000 ft, hold to 4000 ft, drop 2 deg/100 ft to vertical at 5000 ft, vertical to 6500 ft.
s_rows = profile(
    [(0, 1000, 0, 0, 135, 135), (1000, 2000, 0, 20, 135, 135), (2000, 4000, 20, 20, 135, 135),
     (4000, 5000, 20, 0, 135, 135), (5000, 6500, 0, 0, 135, 135)],
    6500, 100)
write("wells/s-shaped/survey.csv", ["md_ft", "inc_deg", "azi_deg"], s_rows,
      "S-shaped (build-hold-drop) well, azimuth 135 deg, stations every 100 ft")

# 3d-build-turn: vertical to 300 m, build 3 deg/30 m to 45 deg at 750 m, turning from azimuth
# 330 through north to 60 deg between 450 and 1200 m; hold to 1600 m. Stations every 10 m,
# angles in radians.
b_rows = profile(
    [(0, 300, 0, 0, 330, 330), (300, 750, 0, 45, 330, 330), (750, 1600, 45, 45, 330, 330)],
    1620, 10)
out = []
for md, inc, _ in b_rows:
    f = min(1.0, max(0.0, (md - 450) / (1200 - 450)))
    azi = (330 + f * 90) % 360
    out.append((md, math.radians(inc), math.radians(azi)))
write("wells/3d-build-turn/survey.csv", ["md_m", "inc_rad", "azi_rad"], out,
      "Build and turn across north (azimuth 330 -> 60 deg), stations every 10 m, angles in radians")
