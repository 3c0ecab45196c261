//! The tables of `rodwear longitudinal`.

use rodwear_longitudinal::{AxialEnvelope, PeriodicCycle};

use super::{col, Cell, Column, Table, TableDoc};

const CARDS_COLUMNS: &[Column] = &[
    col(
        "time_s",
        "s",
        "Time in the periodic cycle, from the top of the stroke.",
    ),
    col(
        "polished_rod_position_m",
        "m",
        "Polished-rod position, down from the top of the stroke.",
    ),
    col(
        "polished_rod_load_n",
        "N",
        "Polished-rod load (a true force, tension positive).",
    ),
    col(
        "pump_position_m",
        "m",
        "Pump plunger position, down from its top.",
    ),
    col(
        "pump_load_n",
        "N",
        "Pump load (an effective force: true force plus fluid pressure times rod area).",
    ),
];

pub(super) const CARDS_DOC: TableDoc = TableDoc {
    file: "cards.csv",
    written_by: "rodwear longitudinal",
    row: "one recorded instant of the periodic cycle: the surface and pump dynamometer cards",
    columns: CARDS_COLUMNS,
};

/// cards.csv: the surface and pump cards of the periodic cycle.
pub struct CardsTable<'a>(pub &'a PeriodicCycle);

impl Table for CardsTable<'_> {
    fn columns(&self) -> Vec<Column> {
        CARDS_COLUMNS.to_vec()
    }
    fn len(&self) -> usize {
        self.0.times().len()
    }
    fn row(&self, k: usize, c: &mut Vec<Cell>) {
        let (a, b, p, q) = self.0.snapshot_scalars(k);
        c.extend([
            Cell::Fixed(self.0.times()[k], 4),
            Cell::Fixed(a, 6),
            Cell::Fixed(b, 3),
            Cell::Fixed(p, 6),
            Cell::Fixed(q, 3),
        ]);
    }
}

const AXIAL_COLUMNS: &[Column] = &[
    col("md_m", "m", "Rod coordinate: the rod node's measured depth at the bottom of the stroke."),
    col("min_axial_force_n", "N", "Smallest true axial force over the cycle (tension positive)."),
    col("max_axial_force_n", "N", "Largest true axial force over the cycle."),
    col("mean_axial_force_n", "N", "True axial force averaged over the cycle."),
    col("min_effective_force_n", "N", "Smallest effective force (true force plus fluid pressure times rod area; negative: the rod can buckle)."),
    col("max_effective_force_n", "N", "Largest effective force over the cycle."),
    col("mean_effective_force_n", "N", "Effective force averaged over the cycle."),
];

pub(super) const AXIAL_DOC: TableDoc = TableDoc {
    file: "axial.csv",
    written_by: "rodwear longitudinal",
    row: "one rod node: the envelope of its axial force over the periodic cycle",
    columns: AXIAL_COLUMNS,
};

/// axial.csv: the axial-force envelope.
pub struct AxialTable(pub AxialEnvelope);

impl Table for AxialTable {
    fn columns(&self) -> Vec<Column> {
        AXIAL_COLUMNS.to_vec()
    }
    fn len(&self) -> usize {
        self.0.md.len()
    }
    fn row(&self, i: usize, c: &mut Vec<Cell>) {
        let e = &self.0;
        c.extend(
            [
                e.md[i],
                e.true_min[i],
                e.true_max[i],
                e.true_mean[i],
                e.effective_min[i],
                e.effective_max[i],
                e.effective_mean[i],
            ]
            .map(|v| Cell::Fixed(v, 3)),
        );
    }
}
