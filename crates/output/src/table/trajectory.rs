//! The tables of `rodwear trajectory`.

use rodwear_well::Trajectory;

use super::{col, Cell, Column, Table, TableDoc};

/// Degrees per 30 m from rad/m.
pub fn dls_deg_per_30m(rad_per_m: f64) -> f64 {
    rad_per_m.to_degrees() * 30.0
}

const TRAJECTORY_COLUMNS: &[Column] = &[
    col("md_m", "m", "Measured depth along the borehole."),
    col("north_m", "m", "North of the wellhead, on the smooth trajectory the simulations use."),
    col("east_m", "m", "East of the wellhead."),
    col("tvd_m", "m", "True vertical depth below the wellhead."),
    col("inc_deg", "deg", "Inclination from vertical."),
    col("azi_deg", "deg", "Azimuth, clockwise from north."),
    col("dls_deg_per_30m", "deg/30 m", "Minimum-curvature dogleg severity of the survey interval containing this MD (the interval above, at a station)."),
    col("curvature_per_m", "1/m", "Curvature of the smooth trajectory."),
    col("torsion_per_m", "1/m", "Torsion (rate of turn of the osculating plane) of the smooth trajectory."),
];

pub(super) const TRAJECTORY_DOC: TableDoc = TableDoc {
    file: "trajectory.csv",
    written_by: "rodwear trajectory",
    row: "one MD every --spacing from the first to the last survey station (the last always included)",
    columns: TRAJECTORY_COLUMNS,
};

/// trajectory.csv: the smooth trajectory sampled at `mds`.
pub struct TrajectoryTable<'a> {
    pub trajectory: &'a Trajectory,
    pub mds: &'a [f64],
}

impl Table for TrajectoryTable<'_> {
    fn columns(&self) -> Vec<Column> {
        TRAJECTORY_COLUMNS.to_vec()
    }
    fn len(&self) -> usize {
        self.mds.len()
    }
    fn row(&self, i: usize, c: &mut Vec<Cell>) {
        let md = self.mds[i];
        let p = self.trajectory.at(md);
        c.extend([
            Cell::Fixed(md, 4),
            Cell::Fixed(p.position.x, 6),
            Cell::Fixed(p.position.y, 6),
            Cell::Fixed(p.position.z, 6),
            Cell::Fixed(p.inclination.to_degrees(), 6),
            Cell::Fixed(p.azimuth.to_degrees(), 6),
            Cell::Fixed(dls_deg_per_30m(self.trajectory.dogleg_severity(md)), 6),
            Cell::Exp(p.curvature, 9),
            Cell::Exp(p.torsion, 9),
        ]);
    }
}

const STATIONS_COLUMNS: &[Column] = &[
    col("md_m", "m", "Measured depth of the survey station."),
    col("inc_deg", "deg", "Inclination from vertical, as surveyed."),
    col(
        "azi_deg",
        "deg",
        "Azimuth clockwise from north, as surveyed (normalised to [0, 360)).",
    ),
    col(
        "north_m",
        "m",
        "North of the wellhead, by minimum curvature.",
    ),
    col("east_m", "m", "East of the wellhead, by minimum curvature."),
    col("tvd_m", "m", "True vertical depth, by minimum curvature."),
    col(
        "dls_deg_per_30m",
        "deg/30 m",
        "Dogleg severity of the interval ending at this station (0 at the first).",
    ),
];

pub(super) const STATIONS_DOC: TableDoc = TableDoc {
    file: "stations.csv",
    written_by: "rodwear trajectory",
    row: "one survey station",
    columns: STATIONS_COLUMNS,
};

/// stations.csv: the survey stations with their minimum-curvature positions.
pub struct StationsTable {
    rows: Vec<[f64; 7]>,
}

impl StationsTable {
    pub fn new(traj: &Trajectory) -> StationsTable {
        let mc = traj.minimum_curvature_positions();
        let rows = traj
            .survey()
            .stations
            .iter()
            .zip(&mc)
            .enumerate()
            .map(|(i, (st, p))| {
                let dls = if i == 0 {
                    0.0
                } else {
                    dls_deg_per_30m(traj.dogleg_severity(st.md))
                };
                [
                    st.md,
                    st.inclination.to_degrees(),
                    st.azimuth.to_degrees(),
                    p.x,
                    p.y,
                    p.z,
                    dls,
                ]
            })
            .collect();
        StationsTable { rows }
    }
}

impl Table for StationsTable {
    fn columns(&self) -> Vec<Column> {
        STATIONS_COLUMNS.to_vec()
    }
    fn len(&self) -> usize {
        self.rows.len()
    }
    fn row(&self, i: usize, c: &mut Vec<Cell>) {
        let r = &self.rows[i];
        c.push(Cell::Fixed(r[0], 6));
        c.extend(r[1..6].iter().map(|&v| Cell::Fixed(v, 9)));
        c.push(Cell::Fixed(r[6], 6));
    }
}
