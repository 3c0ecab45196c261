//! Side load per coupling and where rod guides would help.
//!
//! Industry reports the side load "per coupling": the lateral load a rod joint carries, lumped
//! at its coupling (a soft-string model puts the whole joint's load there). With a transverse
//! model the load is shared between the coupling, the rod body and any guides of the joint, so
//! here the side load per coupling is the time-mean contact force summed over every node of
//! the joint: from half-way to the coupling above to half-way to the coupling below.
//!
//! Guides are recommended on every rod next to a coupling whose side load exceeds the threshold
//! (`WearSettings::guide_threshold`, default 200 lbf, or `--guide-threshold`): the interval runs
//! from the coupling above to the coupling below it, adjacent intervals merge. Intervals are in
//! rod coordinate, which is the MD of the rod at the bottom of the stroke (the transverse mesh
//! places a guide on each rod whose middle lies in a [`GuideSpec`] interval).

use rodwear_wear::{ContactBody, WearResult};
use rodwear_well::{defaults, GuideSpec, Well};

/// The load of one rod joint.
#[derive(Debug, Clone, PartialEq)]
pub struct CouplingLoad {
    /// 1-based coupling number from the top.
    pub number: usize,
    /// Rod coordinate of the coupling, m.
    pub x: f64,
    /// Time-mean MD of the coupling, m.
    pub mean_md: f64,
    /// Time-mean side load of the joint, N.
    pub side_load: f64,
    /// Largest contact force per length on the coupling itself, N/m.
    pub max_force_per_length: f64,
    /// Share of time the coupling touches the tubing.
    pub contact_fraction: f64,
    /// Uniform radial wear of the coupling per operating year, m.
    pub radial_loss_per_year: f64,
    /// Both rods next to the coupling already carry rod guides (from well.toml).
    pub guided: bool,
    /// Rod coordinates bounding the joint's rods (previous and next coupling, or the string
    /// ends), m.
    pub rod_above_top: f64,
    pub rod_below_bottom: f64,
}

/// Joint side loads from a wear result (nodes in rod order).
pub fn side_load_per_coupling(wear: &WearResult) -> Vec<CouplingLoad> {
    let nodes = &wear.nodes;
    let couplings: Vec<usize> = nodes
        .iter()
        .enumerate()
        .filter(|(_, n)| n.body == ContactBody::Coupling)
        .map(|(i, _)| i)
        .collect();
    let top = nodes.first().map_or(0.0, |n| n.x);
    let bottom = nodes.last().map_or(0.0, |n| n.x);
    let mut out = Vec::with_capacity(couplings.len());
    for (k, &i) in couplings.iter().enumerate() {
        let xc = nodes[i].x;
        let above = if k > 0 {
            nodes[couplings[k - 1]].x
        } else {
            top
        };
        let below = couplings.get(k + 1).map_or(bottom, |&j| nodes[j].x);
        let lo = 0.5 * (above + xc);
        let hi = 0.5 * (xc + below);
        let in_joint = |n: &&rodwear_wear::NodeWear| {
            let inside_lo = if k == 0 { n.x >= lo } else { n.x > lo };
            inside_lo && n.x <= hi
        };
        let side_load: f64 = nodes
            .iter()
            .filter(in_joint)
            .map(|n| n.mean_side_force)
            .sum();
        let has_guide = |a: f64, b: f64| {
            nodes
                .iter()
                .any(|n| n.body == ContactBody::Guide && n.x > a && n.x < b)
        };
        let guided = has_guide(above, xc) && has_guide(xc, below);
        out.push(CouplingLoad {
            number: k + 1,
            x: xc,
            mean_md: nodes[i].mean_md,
            side_load,
            max_force_per_length: nodes[i].max_force_per_length,
            contact_fraction: nodes[i].contact_fraction,
            radial_loss_per_year: nodes[i].coupling_radial_loss_per_year,
            guided,
            rod_above_top: above,
            rod_below_bottom: below,
        });
    }
    out
}

/// An interval to guide, in rod coordinate (MD at the bottom of the stroke), m.
#[derive(Debug, Clone, PartialEq)]
pub struct GuideInterval {
    pub from_x: f64,
    pub to_x: f64,
    /// Couplings in it above the threshold.
    pub couplings: usize,
    /// Largest side load per coupling in it, N.
    pub max_side_load: f64,
}

/// Where guides would help, and the guide that is proposed.
#[derive(Debug, Clone, PartialEq)]
pub struct GuideRecommendation {
    /// Threshold used, N.
    pub threshold: f64,
    pub intervals: Vec<GuideInterval>,
    /// The guide specs to add (one per interval).
    pub guides: Vec<GuideSpec>,
}

/// The guide proposed: rodwear_well's guide defaults (4 per rod, 4 in long, tubing wear factor
/// 2e-11 1/psi: molded polymer on steel, a tenth of steel on steel; calibrate for the material
/// used), with an outer diameter 60 % of the way from the largest coupling OD to the tubing ID,
/// so that it stands the couplings off the wall and still passes the tubing.
pub fn proposed_guide(well: &Well, from_x: f64, to_x: f64) -> GuideSpec {
    let coupling_od = well
        .rods
        .iter()
        .map(|r| r.coupling_diameter)
        .fold(0.0_f64, f64::max);
    let id = well.tubing.inner_diameter;
    GuideSpec {
        from_md: from_x,
        to_md: to_x,
        per_rod: defaults::GUIDES_PER_ROD,
        outer_diameter: coupling_od + 0.6 * (id - coupling_od),
        length: defaults::GUIDE_LENGTH,
        wear_factor: defaults::GUIDE_WEAR_FACTOR,
    }
}

/// Recommend guides over the joints whose side load exceeds `threshold` (N) and whose rods
/// carry no guides yet (guides from well.toml stay as they are; the report lists guided joints
/// still above the threshold separately).
pub fn recommend(well: &Well, loads: &[CouplingLoad], threshold: f64) -> GuideRecommendation {
    let mut intervals: Vec<GuideInterval> = Vec::new();
    for c in loads
        .iter()
        .filter(|c| c.side_load > threshold && !c.guided)
    {
        let (a, b) = (c.rod_above_top, c.rod_below_bottom);
        match intervals.last_mut() {
            Some(last) if a <= last.to_x + 1e-9 => {
                last.to_x = last.to_x.max(b);
                last.couplings += 1;
                last.max_side_load = last.max_side_load.max(c.side_load);
            }
            _ => intervals.push(GuideInterval {
                from_x: a,
                to_x: b,
                couplings: 1,
                max_side_load: c.side_load,
            }),
        }
    }
    let guides = intervals
        .iter()
        .map(|i| proposed_guide(well, i.from_x, i.to_x))
        .collect();
    GuideRecommendation {
        threshold,
        intervals,
        guides,
    }
}
