//! The finite-difference grid of a tapered rod string (Everitt & Jennings style: nodes with
//! lumped mass, elastic segments between them).
//!
//! Each taper is cut into `ceil(L_j / segment_length)` equal segments, so taper ends fall on
//! nodes. A segment carries the rod body's axial stiffness `E A / dx`. Couplings are smeared:
//! each rod joint's coupling mass in excess of the rod body it replaces
//! ([`RodTaper::coupling_extra_mass`]) is spread over the rod length, adding to the mass and the
//! displaced volume per metre (so it is weighed and buoyed). Their axial stiffness (shorter and
//! stiffer than the rod) is neglected. Node masses are half of each adjacent segment.

use rodwear_well::{InputError, RodTaper};

/// The discretised rod string. Index i: nodes (0 = polished rod clamp), j: segments
/// (segment j joins nodes j and j + 1).
#[derive(Debug, Clone, PartialEq)]
pub struct RodGrid {
    /// Rod coordinate of each node from the top, m (unstretched).
    pub x: Vec<f64>,
    /// Segment lengths, m.
    pub seg_length: Vec<f64>,
    /// Segment stiffness E A / dx, N/m.
    pub seg_stiffness: Vec<f64>,
    /// Rod body cross-section of each segment, m2.
    pub seg_area: Vec<f64>,
    /// Taper index of each segment.
    pub seg_taper: Vec<usize>,
    /// Lumped mass of each node (rod + smeared couplings), kg.
    pub node_mass: Vec<f64>,
    /// Lumped steel volume of each node, m3 (for buoyancy).
    pub node_volume: Vec<f64>,
    /// Lumped length of each node, m (half of each adjacent segment).
    pub node_length: Vec<f64>,
    /// One-way travel time of an axial wave along the string, s: sum of L_j / a_j with
    /// a_j = sqrt(E A / m) of each taper (m including the smeared couplings).
    pub travel_time: f64,
}

impl RodGrid {
    /// Build the grid. `source` is named in error messages.
    pub fn new(
        rods: &[RodTaper],
        segment_length: f64,
        source: &std::path::Path,
    ) -> Result<Self, InputError> {
        if rods.is_empty() {
            return Err(InputError::new(source, "no rod tapers: [[rods]] is empty").field("rods"));
        }
        if !(segment_length.is_finite() && segment_length > 0.0) {
            return Err(InputError::new(
                source,
                format!("{segment_length} m must be greater than zero (and finite)"),
            )
            .field("longitudinal.segment_length"));
        }
        let mut x = vec![0.0];
        let mut seg_length = Vec::new();
        let mut seg_stiffness = Vec::new();
        let mut seg_area = Vec::new();
        let mut seg_taper = Vec::new();
        let mut seg_mass = Vec::new();
        let mut seg_volume = Vec::new();
        let mut travel_time = 0.0;
        for (j, r) in rods.iter().enumerate() {
            let field = |f: &str| format!("rods[{j}].{f}");
            for (name, v, unit) in [
                ("diameter", r.diameter, "m"),
                ("length", r.length, "m"),
                ("rod_length", r.rod_length, "m"),
                ("density", r.density, "kg/m3"),
                ("elastic_modulus", r.elastic_modulus, "Pa"),
            ] {
                if !(v.is_finite() && v > 0.0) {
                    return Err(InputError::new(
                        source,
                        format!("{v} {unit} must be greater than zero (and finite)"),
                    )
                    .field(field(name)));
                }
            }
            let area = r.area();
            let extra_mass_per_m = r.coupling_extra_mass() / r.rod_length;
            let mass_per_m = r.density * area + extra_mass_per_m;
            let volume_per_m = mass_per_m / r.density;
            let n = (r.length / segment_length).ceil().max(1.0) as usize;
            let dx = r.length / n as f64;
            let start = *x.last().unwrap_or(&0.0);
            for k in 0..n {
                x.push(start + (k + 1) as f64 * dx);
                seg_length.push(dx);
                seg_stiffness.push(r.elastic_modulus * area / dx);
                seg_area.push(area);
                seg_taper.push(j);
                seg_mass.push(mass_per_m * dx);
                seg_volume.push(volume_per_m * dx);
            }
            travel_time += r.length / (r.elastic_modulus * area / mass_per_m).sqrt();
        }
        let nn = x.len();
        let mut node_mass = vec![0.0; nn];
        let mut node_volume = vec![0.0; nn];
        let mut node_length = vec![0.0; nn];
        for j in 0..seg_length.len() {
            for i in [j, j + 1] {
                node_mass[i] += 0.5 * seg_mass[j];
                node_volume[i] += 0.5 * seg_volume[j];
                node_length[i] += 0.5 * seg_length[j];
            }
        }
        Ok(RodGrid {
            x,
            seg_length,
            seg_stiffness,
            seg_area,
            seg_taper,
            node_mass,
            node_volume,
            node_length,
            travel_time,
        })
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// Always false (a grid has at least two nodes).
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// String length, m.
    pub fn length(&self) -> f64 {
        *self.x.last().unwrap_or(&0.0)
    }

    /// Largest stable time step of the explicit central-difference scheme with an extra
    /// spring `bottom_stiffness` (N/m) on the last node: `2 / omega_max` with the Gershgorin
    /// bound `omega_max^2 <= max_i 2 (k_{i-1} + k_i) / M_i` (for a uniform rod this is the
    /// Courant limit dt = dx / a).
    pub fn stable_time_step(&self, bottom_stiffness: f64) -> f64 {
        let n = self.len();
        let mut w2max: f64 = 0.0;
        for i in 0..n {
            let mut k = 0.0;
            if i > 0 {
                k += self.seg_stiffness[i - 1];
            }
            if i + 1 < n {
                k += self.seg_stiffness[i];
            }
            if i + 1 == n {
                k += bottom_stiffness;
            }
            w2max = w2max.max(2.0 * k / self.node_mass[i]);
        }
        2.0 / w2max.sqrt()
    }
}
