//! The tables of `rodwear simulate` (and the per-run tables of `rodwear batch`).

use rodwear_sim::{MonitorSeries, NodeStats, SideLoad, Snapshot, TransverseNode};

use super::{col, Cell, Column, Table, TableDoc};

const NODES_COLUMNS: &[Column] = &[
    col("node", "", "Transverse node number, from 0 at the polished rod."),
    col("md_m", "m", "Rod coordinate: the node's measured depth at the bottom of the stroke."),
    col("kind", "", "What touches the tubing at this node: `rod` (rod body), `coupling` or `guide`."),
    col("mean_contact_force_n_per_m", "N/m", "Contact force per length averaged over the recorded cycle (the node's side load over its tributary length, as the seed's tables)."),
    col("max_contact_force_n_per_m", "N/m", "Largest contact force per length over the recorded cycle."),
    col("time_of_max_s", "s", "When the largest contact force happened, from the top of the stroke of the recorded cycle."),
    col("contact_fraction", "", "Fraction of the recorded cycle the node touched the tubing, 0 to 1."),
    col("contact_work_j_per_cycle", "J/cycle", "Friction work done on the tubing at this node over one cycle (side load times sliding distance)."),
    col("mean_side_load_n", "N", "Side load (contact force of the node's whole tributary length) averaged over the cycle."),
    col("max_side_load_n", "N", "Largest side load over the cycle."),
    col("mean_distance_from_axis_m", "m", "Distance of the rod from the borehole axis averaged over the cycle."),
    col("max_distance_from_axis_m", "m", "Largest distance of the rod from the borehole axis over the cycle."),
    col("contact_angle_from_high_side_deg", "deg", "Force-weighted mean side of the tubing the node bears on: 0 = high side, 180 = low side; empty where it never touched."),
];

pub(super) const NODES_DOC: TableDoc = TableDoc {
    file: "nodes.csv",
    written_by: "rodwear simulate",
    row: "one transverse node: its statistics over the recorded cycle",
    columns: NODES_COLUMNS,
};

/// nodes.csv: per-node statistics of the recorded cycle.
pub struct NodesTable<'a>(pub &'a [NodeStats]);

impl Table for NodesTable<'_> {
    fn columns(&self) -> Vec<Column> {
        NODES_COLUMNS.to_vec()
    }
    fn len(&self) -> usize {
        self.0.len()
    }
    fn row(&self, i: usize, c: &mut Vec<Cell>) {
        let n = &self.0[i];
        c.extend([
            Cell::Int(n.node as i64),
            Cell::Fixed(n.x_m, 3),
            Cell::Text(n.body.as_str().into()),
            Cell::Fixed(n.mean_force_n_per_m, 6),
            Cell::Fixed(n.max_force_n_per_m, 6),
            Cell::Fixed(n.time_of_max_s, 4),
            Cell::Fixed(n.contact_fraction, 6),
            Cell::Fixed(n.contact_work_j, 6),
            Cell::Fixed(n.mean_side_load_n, 6),
            Cell::Fixed(n.max_side_load_n, 6),
            Cell::Exp(n.mean_distance_m, 6),
            Cell::Exp(n.max_distance_m, 6),
            n.mean_contact_angle_rad
                .map_or(Cell::Empty, |a| Cell::Fixed(a.to_degrees(), 1)),
        ]);
    }
}

const fn side_load_columns(body: &'static str, what: &'static str) -> [Column; 5] {
    [
        col(body, "", what),
        col(
            "md_m",
            "m",
            "Rod coordinate of its middle: measured depth at the bottom of the stroke.",
        ),
        col(
            "mean_side_load_n",
            "N",
            "Side load (its whole contact force on the tubing) averaged over the recorded cycle.",
        ),
        col(
            "max_side_load_n",
            "N",
            "Largest side load over the recorded cycle.",
        ),
        col(
            "contact_fraction",
            "",
            "Fraction of the recorded cycle it touched the tubing, 0 to 1.",
        ),
    ]
}

const COUPLING_COLUMNS: &[Column] = &side_load_columns(
    "coupling",
    "Coupling number, from 1 at the top of the string.",
);
const ROD_COLUMNS: &[Column] =
    &side_load_columns("rod", "Rod body number, from 1 at the top of the string.");

pub(super) const COUPLINGS_DOC: TableDoc = TableDoc {
    file: "couplings.csv",
    written_by: "rodwear simulate",
    row: "one coupling: its side load over the recorded cycle, N as industry reports it",
    columns: COUPLING_COLUMNS,
};

pub(super) const RODS_DOC: TableDoc = TableDoc {
    file: "rods.csv",
    written_by: "rodwear simulate",
    row: "one rod body (between two couplings): its side load over the recorded cycle",
    columns: ROD_COLUMNS,
};

const SIDE_LOADS_COLUMNS: &[Column] = &[
    col("kind", "", "`coupling` or `rod` (rod body)."),
    col(
        "number",
        "",
        "Coupling or rod body number, from 1 at the top of the string.",
    ),
    SIDE_LOAD_COMMON[0],
    SIDE_LOAD_COMMON[1],
    SIDE_LOAD_COMMON[2],
    SIDE_LOAD_COMMON[3],
];

const SIDE_LOAD_COMMON: [Column; 4] = {
    let c = side_load_columns("", "");
    [c[1], c[2], c[3], c[4]]
};

pub(super) const SIDE_LOADS_DOC: TableDoc = TableDoc {
    file: "runs/<run id>/side_loads.csv",
    written_by: "rodwear batch",
    row: "one coupling, then one rod body: couplings.csv and rods.csv of rodwear simulate in one table, numbers read back bit for bit",
    columns: SIDE_LOADS_COLUMNS,
};

/// couplings.csv or rods.csv: side load per coupling or per rod body; or both in one table
/// (a `kind` column first: the per-run side_loads.csv of `rodwear batch`).
pub enum SideLoadTable<'a> {
    Couplings(&'a [SideLoad]),
    Rods(&'a [SideLoad]),
    Both {
        couplings: &'a [SideLoad],
        rods: &'a [SideLoad],
    },
}

impl SideLoadTable<'_> {
    /// Row `i`: (kind, load).
    fn get(&self, i: usize) -> (&'static str, &SideLoad) {
        match self {
            SideLoadTable::Couplings(l) => ("coupling", &l[i]),
            SideLoadTable::Rods(l) => ("rod", &l[i]),
            SideLoadTable::Both { couplings, rods } => match couplings.get(i) {
                Some(c) => ("coupling", c),
                None => ("rod", &rods[i - couplings.len()]),
            },
        }
    }
}

impl Table for SideLoadTable<'_> {
    fn columns(&self) -> Vec<Column> {
        match self {
            SideLoadTable::Couplings(_) => COUPLING_COLUMNS.to_vec(),
            SideLoadTable::Rods(_) => ROD_COLUMNS.to_vec(),
            SideLoadTable::Both { .. } => SIDE_LOADS_COLUMNS.to_vec(),
        }
    }
    fn len(&self) -> usize {
        match self {
            SideLoadTable::Couplings(l) | SideLoadTable::Rods(l) => l.len(),
            SideLoadTable::Both { couplings, rods } => couplings.len() + rods.len(),
        }
    }
    fn row(&self, i: usize, c: &mut Vec<Cell>) {
        let (kind, l) = self.get(i);
        if let SideLoadTable::Both { .. } = self {
            c.push(Cell::Text(kind.into()));
        }
        c.extend([
            Cell::Int(l.number as i64),
            Cell::Fixed(l.x_m, 3),
            Cell::Fixed(l.mean_n, 6),
            Cell::Fixed(l.max_n, 6),
            Cell::Fixed(l.contact_fraction, 6),
        ]);
    }
}

const SNAPSHOT_COLUMNS: &[Column] = &[
    col(
        "node",
        "",
        "Transverse node number, from 0 at the polished rod.",
    ),
    col(
        "md_m",
        "m",
        "Rod coordinate: the node's measured depth at the bottom of the stroke.",
    ),
    col("kind", "", "`rod`, `coupling` or `guide`."),
    col(
        "contact_force_n_per_m",
        "N/m",
        "Contact force per length at this instant.",
    ),
    col(
        "distance_from_axis_m",
        "m",
        "Distance of the rod from the borehole axis at this instant.",
    ),
    col(
        "in_contact",
        "",
        "1 where the node touches the tubing at this instant, else 0.",
    ),
    col(
        "angle_from_high_side_deg",
        "deg",
        "Side of the tubing the node bears on, from the high side (0 where not in contact).",
    ),
    col(
        "md_now_m",
        "m",
        "The node's measured depth at this instant (the rod string moves with the stroke).",
    ),
];

pub(super) const SNAPSHOT_DOC: TableDoc = TableDoc {
    file: "snapshot_<T>s.csv",
    written_by: "rodwear simulate --snapshot T",
    row: "one transverse node at time T of the recorded cycle (s from the top of the stroke; `.` written `p`)",
    columns: SNAPSHOT_COLUMNS,
};

/// `snapshot_<T>s.csv`: every node at one instant.
pub struct SnapshotNodesTable<'a> {
    pub nodes: &'a [TransverseNode],
    pub snapshot: &'a Snapshot,
}

impl Table for SnapshotNodesTable<'_> {
    fn columns(&self) -> Vec<Column> {
        SNAPSHOT_COLUMNS.to_vec()
    }
    fn len(&self) -> usize {
        self.nodes.len()
    }
    fn row(&self, i: usize, c: &mut Vec<Cell>) {
        let (n, s) = (&self.nodes[i], self.snapshot);
        c.extend([
            Cell::Int(i as i64),
            Cell::Fixed(n.x, 3),
            Cell::Text(n.body.as_str().into()),
            Cell::Fixed(s.force_n_per_m[i], 6),
            Cell::Exp(s.distance_m[i], 6),
            Cell::Int(i64::from(s.in_contact[i])),
            Cell::Fixed(
                if s.in_contact[i] {
                    s.angle_from_high_side_rad[i].to_degrees()
                } else {
                    0.0
                },
                3,
            ),
            Cell::Fixed(s.md_m[i], 3),
        ]);
    }
}

const MONITOR_COLUMNS: &[Column] = &[
    col(
        "time_s",
        "s",
        "Time in the recorded cycle, from the top of the stroke.",
    ),
    col(
        "contact_force_n_per_m",
        "N/m",
        "Contact force per length at the monitored node.",
    ),
    col(
        "distance_from_axis_m",
        "m",
        "Distance of the rod from the borehole axis.",
    ),
    col(
        "u_m",
        "m",
        "Transverse displacement of the rod from the borehole axis along m1, the first normal of the axis' rotation-minimising (Bishop) frame.",
    ),
    col(
        "w_m",
        "m",
        "Transverse displacement along m2, the second normal of that frame (u_m and w_m give distance_from_axis_m).",
    ),
    col(
        "in_contact",
        "",
        "1 while the node touches the tubing, else 0.",
    ),
];

pub(super) const MONITOR_DOC: TableDoc = TableDoc {
    file: "monitor_<MD>m.csv",
    written_by: "rodwear simulate --monitor MD",
    row: "one time step of the recorded cycle at the node nearest rod coordinate MD",
    columns: MONITOR_COLUMNS,
};

/// `monitor_<MD>m.csv`: one node over the recorded cycle.
pub struct MonitorSeriesTable<'a>(pub &'a MonitorSeries);

impl Table for MonitorSeriesTable<'_> {
    fn columns(&self) -> Vec<Column> {
        MONITOR_COLUMNS.to_vec()
    }
    fn len(&self) -> usize {
        self.0.time_s.len()
    }
    fn row(&self, k: usize, c: &mut Vec<Cell>) {
        let m = self.0;
        c.extend([
            Cell::Fixed(m.time_s[k], 6),
            Cell::Fixed(m.force_n_per_m[k], 6),
            Cell::Exp(m.distance_m[k], 6),
            Cell::Exp(m.u_m[k], 6),
            Cell::Exp(m.w_m[k], 6),
            Cell::Int(i64::from(m.in_contact[k])),
        ]);
    }
}

/// The time or depth in a snapshot or monitor file name: `3` -> "3", `2.5` -> "2p5",
/// `531` -> "531".
pub fn file_label(v: f64) -> String {
    let s = format!("{v:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.').to_string();
    s.replace('.', "p")
}

/// The first pair of values that [`file_label`] gives the same file name (such as 1, 1.0 and
/// 1.0001 s: `snapshot_1s.csv`), which would overwrite one another's files.
pub fn colliding_labels(values: &[f64]) -> Option<(f64, f64)> {
    values.iter().enumerate().find_map(|(i, &a)| {
        values[..i]
            .iter()
            .find(|&&b| file_label(a) == file_label(b))
            .map(|&b| (b, a))
    })
}
