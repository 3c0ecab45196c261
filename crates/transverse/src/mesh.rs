//! The discretised rod string: transverse nodes along the rod coordinate `x` (distance from the
//! top of the string, the polished-rod clamp), with their mass, buoyant weight, bending
//! stiffness and the clearance of the body that touches the tubing there.
//!
//! Placement (issue 4): every rod joint carries a coupling node (clearance `R - r_c`), every
//! rod is cut into `n = round(rod_length / spacing)` equal intervals (so couplings fall on
//! nodes and the spacing is uniform inside a taper), rod-body nodes have clearance `R - r_r`,
//! and rod guides are placed on the nearest rod-body node to their nominal position (their
//! polymer mass lumped there, density [`GUIDE_DENSITY`]). Spacing
//! changes only at taper changes, where the finite-difference stencils are non-uniform.
//!
//! A last rod shorter than half a node spacing (the remainder of a taper length that is not
//! a multiple of the rod length) is merged with the rod above, so no interval is tiny (a tiny
//! interval would shrink the explicit time step as `h^2`); the coupling of the merged joint
//! is lumped on the node at the bottom of the merged rod (less than half a spacing away), so
//! the string's mass is kept. Every interval in a taper is then at least
//! `min(spacing, rod_length, taper length) / 2` (property-tested, tests/mesh_props.rs), and
//! every other joint has its coupling node exactly at the joint.

use rodwear_well::{ContactBody, GuideSpec, RodTaper};

use crate::error::TransverseError;

/// Standard gravity, m/s2 (the one definition is in `rodwear_well::units`).
pub use rodwear_well::units::GRAVITY;

/// Density of rod-guide material for the guide's lumped mass, kg/m3 (glass-filled polyamide
/// and PPS guides are 1.3-1.6 g/cm3; GuideSpec carries no mass).
pub const GUIDE_DENSITY: f64 = 1400.0;

/// One transverse node.
#[derive(Debug, Clone, PartialEq)]
pub struct TransverseNode {
    /// Rod coordinate: distance along the rod from its top, m. At the bottom of the stroke this
    /// equals the node's MD (eq. 16 with u_s = S).
    pub x: f64,
    /// What touches the tubing here.
    pub body: ContactBody,
    /// Radius of that body, m.
    pub radius: f64,
    /// Radial clearance to the tubing wall, R - r_i (eq. 23), m.
    pub clearance: f64,
    /// Length of rod this node stands for (half the intervals on each side), m. Contact
    /// forces per length (N/m, as the seed's tables) are node forces divided by this.
    pub tributary_length: f64,
    /// Length of the contacting body along the rod: the tributary length for a rod node, the
    /// coupling or guide length for a coupling or guide node, m.
    pub body_length: f64,
    /// Lumped mass: rod body over the tributary length plus the coupling's excess mass, kg.
    pub mass: f64,
    /// Buoyant weight of that mass, (rho - rho_l) g V, N (erratum 2: acts along +down).
    pub buoyant_weight: f64,
    /// Bending stiffness EI at the node (length-weighted harmonic mean of the two sides at a
    /// taper change), N m2.
    pub bending_stiffness: f64,
    /// Index of the taper (0-based) the node belongs to (the upper one at a taper change).
    pub taper: usize,
    /// Rod number, 1-based from the top, of the rod whose body holds this node; for a coupling
    /// node, the rod above it.
    pub rod: usize,
    /// Coupling number, 1-based from the top (coupling k joins rods k and k+1).
    pub coupling: Option<usize>,
    /// For a guide node: index of its [`GuideSpec`] in the list given to [`Mesh::build`]
    /// (the spec whose interval holds the middle of the guided rod), so consumers (wear
    /// factors) need not look the spec up again by depth.
    pub guide: Option<usize>,
}

/// The transverse mesh: nodes and the interval lengths between them.
#[derive(Debug, Clone)]
pub struct Mesh {
    nodes: Vec<TransverseNode>,
    /// Interval lengths h_i = x_{i+1} - x_i, len = nodes - 1.
    h: Vec<f64>,
    /// Number of rods.
    rods: usize,
    /// Rod-body mass per length of each node's taper (for the stability estimate), kg/m.
    mass_per_length: Vec<f64>,
}

impl Mesh {
    /// Build the mesh of a tapered string in tubing of inner diameter `tubing_id`, filled with
    /// liquid of density `fluid_density`, with target node spacing `spacing`.
    pub fn build(
        tapers: &[RodTaper],
        guides: &[GuideSpec],
        tubing_id: f64,
        fluid_density: f64,
        spacing: f64,
    ) -> Result<Mesh, TransverseError> {
        if tapers.is_empty() {
            return Err(TransverseError::EmptyString {
                taper: 0,
                length_m: 0.0,
            });
        }
        if !(spacing.is_finite() && spacing > 0.0) {
            return Err(TransverseError::BadParameter {
                name: "node_spacing",
                value: spacing,
                expected: "> 0 m",
            });
        }
        let big_r = tubing_id / 2.0;
        // Rod list: (taper, top x, length, joints merged into its bottom).
        let mut rods: Vec<(usize, f64, f64, usize)> = Vec::new();
        let mut top = 0.0;
        for (t, taper) in tapers.iter().enumerate() {
            if !(taper.length.is_finite() && taper.length > 0.0) {
                return Err(TransverseError::EmptyString {
                    taper: t,
                    length_m: taper.length,
                });
            }
            let lr = if taper.rod_length > 0.0 && taper.rod_length.is_finite() {
                taper.rod_length.min(taper.length)
            } else {
                taper.length
            };
            let mut n_rods = (taper.length / lr - 1e-9).ceil().max(1.0) as usize;
            let mut last = taper.length - (n_rods - 1) as f64 * lr;
            let mut merged = 0;
            if n_rods > 1 && last < 0.5 * spacing.min(lr) {
                n_rods -= 1;
                last += lr;
                merged = 1;
            }
            for k in 0..n_rods {
                let bottom = k + 1 == n_rods;
                let len = if bottom { last } else { lr };
                rods.push((t, top + k as f64 * lr, len, if bottom { merged } else { 0 }));
            }
            top += taper.length;
        }
        for (t, taper) in tapers.iter().enumerate() {
            for (body, d) in [
                ("rod body", taper.diameter),
                ("coupling", taper.coupling_diameter),
            ] {
                if d / 2.0 >= big_r {
                    return Err(TransverseError::NoClearance {
                        body,
                        diameter_m: d,
                        x_m: tapers[..t].iter().map(|r| r.length).sum(),
                        tubing_id_m: tubing_id,
                    });
                }
            }
        }
        let mut nodes: Vec<TransverseNode> = Vec::new();
        let n_rods = rods.len();
        // Node at the bottom of each rod that carries merged joints, and how many.
        let mut merged_joints: Vec<(usize, usize)> = Vec::new();
        for (r, &(t, rtop, len, merged)) in rods.iter().enumerate() {
            let taper = &tapers[t];
            let n_sub = ((len / spacing).round() as usize).max(1);
            let h = len / n_sub as f64;
            if r == 0 {
                nodes.push(rod_node(taper, t, 1, 0.0, big_r));
            }
            for j in 1..=n_sub {
                let x = rtop + j as f64 * h;
                let x = if j == n_sub { rtop + len } else { x };
                if j == n_sub && r + 1 < n_rods {
                    // Joint: coupling between rod r+1 and r+2 (1-based).
                    let mut node = rod_node(taper, t, r + 1, x, big_r);
                    node.body = ContactBody::Coupling;
                    node.radius = taper.coupling_diameter / 2.0;
                    node.clearance = big_r - node.radius;
                    node.body_length = taper.coupling_length;
                    node.coupling = Some(r + 1);
                    nodes.push(node);
                } else {
                    nodes.push(rod_node(taper, t, r + 1, x, big_r));
                }
            }
            if merged > 0 {
                merged_joints.push((nodes.len() - 1, merged));
            }
        }
        let h: Vec<f64> = nodes.windows(2).map(|p| p[1].x - p[0].x).collect();
        if let Some(i) = h.iter().position(|&v| !(v > 0.0 && v.is_finite())) {
            // Cannot happen with the rod list above (every rod is at least half a spacing or
            // a whole taper long); kept so a zero interval can never reach the solver.
            return Err(TransverseError::BadParameter {
                name: "mesh interval",
                value: h[i],
                expected: "> 0 m between consecutive nodes",
            });
        }
        // Masses, weights, stiffness from the intervals on each side.
        let interval_taper: Vec<usize> = (0..h.len())
            // The interval belongs to the rod of its lower node (a coupling node carries the
            // number of the rod above it).
            .map(|i| rods[nodes[i + 1].rod - 1].0)
            .collect();
        let n = nodes.len();
        let mut mass_per_length = vec![0.0; n];
        for i in 0..n {
            let mut trib = 0.0;
            let mut mass = 0.0;
            let mut volume = 0.0;
            let mut ei = 0.0;
            let mut ei_w = 0.0;
            let mut mpl: f64 = f64::INFINITY;
            for (iv, side) in [(i.wrapping_sub(1), i > 0), (i, i + 1 < n)] {
                if !side {
                    continue;
                }
                let tp = &tapers[interval_taper[iv]];
                let half = h[iv] / 2.0;
                trib += half;
                mass += tp.density * tp.area() * half;
                volume += tp.area() * half;
                ei += half / (tp.elastic_modulus * tp.second_moment());
                ei_w += half;
                mpl = mpl.min(tp.density * tp.area());
            }
            let node = &mut nodes[i];
            let tp = &tapers[node.taper];
            // A joint merged into this rod's bottom (pony rod shorter than half a spacing)
            // lumps its coupling here, less than half a spacing from where it is.
            let couplings = usize::from(node.body == ContactBody::Coupling)
                + merged_joints
                    .iter()
                    .find(|&&(j, _)| j == i)
                    .map_or(0, |&(_, k)| k);
            let extra = couplings as f64 * tp.coupling_extra_mass();
            mass += extra;
            volume += extra / tp.density;
            node.tributary_length = trib;
            if node.body == ContactBody::Rod {
                node.body_length = trib;
            }
            node.mass = mass;
            let density = if volume > 0.0 {
                mass / volume
            } else {
                tp.density
            };
            node.buoyant_weight = (density - fluid_density) * GRAVITY * volume;
            // Length-weighted harmonic mean: the nodal curvature (second difference) averages
            // the one-sided curvatures M/EI over the half intervals, so this EI makes the
            // nodal moment equal the continuous M at a taper change (second-order
            // convergence of a stepped beam, tested; the arithmetic mean stalls at ~3e-4).
            node.bending_stiffness = if ei > 0.0 { ei_w / ei } else { 0.0 };
            mass_per_length[i] = mpl;
        }
        let mut mesh = Mesh {
            nodes,
            h,
            rods: n_rods,
            mass_per_length,
        };
        mesh.place_guides(guides, big_r, fluid_density)?;
        Ok(mesh)
    }

    /// Put guides on the nearest rod-body node of each guided rod.
    fn place_guides(
        &mut self,
        guides: &[GuideSpec],
        big_r: f64,
        fluid_density: f64,
    ) -> Result<(), TransverseError> {
        for (gi, g) in guides.iter().enumerate() {
            if g.per_rod == 0 {
                continue;
            }
            if g.outer_diameter / 2.0 >= big_r {
                return Err(TransverseError::NoClearance {
                    body: "rod guide",
                    diameter_m: g.outer_diameter,
                    x_m: g.from_md,
                    tubing_id_m: 2.0 * big_r,
                });
            }
            // Rod extents from the node list.
            let mut rod_start = 0usize;
            while rod_start + 1 < self.nodes.len() {
                let rod = self.nodes[rod_start + 1].rod;
                let mut rod_end = rod_start + 1;
                while rod_end + 1 < self.nodes.len() && self.nodes[rod_end].coupling.is_none() {
                    rod_end += 1;
                }
                let (xa, xb) = (self.nodes[rod_start].x, self.nodes[rod_end].x);
                let mid = 0.5 * (xa + xb);
                if mid >= g.from_md && mid <= g.to_md {
                    for j in 1..=g.per_rod {
                        let xg = xa + (xb - xa) * j as f64 / (g.per_rod + 1) as f64;
                        let best = (rod_start + 1..rod_end)
                            .filter(|&i| self.nodes[i].body == ContactBody::Rod)
                            .min_by(|&a, &b| {
                                (self.nodes[a].x - xg)
                                    .abs()
                                    .total_cmp(&(self.nodes[b].x - xg).abs())
                            });
                        if let Some(i) = best {
                            let node = &mut self.nodes[i];
                            // Lumped guide mass: the polymer annulus around the rod.
                            let volume = std::f64::consts::PI / 4.0
                                * (g.outer_diameter.powi(2) - (2.0 * node.radius).powi(2)).max(0.0)
                                * g.length;
                            node.mass += GUIDE_DENSITY * volume;
                            node.buoyant_weight +=
                                (GUIDE_DENSITY - fluid_density) * GRAVITY * volume;
                            node.body = ContactBody::Guide;
                            node.radius = g.outer_diameter / 2.0;
                            node.clearance = big_r - node.radius;
                            node.body_length = g.length;
                            node.guide = Some(gi);
                        }
                    }
                }
                let _ = rod;
                rod_start = rod_end;
            }
        }
        Ok(())
    }

    /// A uniform single-taper mesh for tests and studies: `n_intervals` equal intervals over
    /// `length`, every node a rod node with clearance `clearance`, mass per length `rho_a`,
    /// buoyant weight per length `weight_per_length`, bending stiffness `ei`.
    pub fn uniform(
        length: f64,
        n_intervals: usize,
        rho_a: f64,
        ei: f64,
        clearance: f64,
        weight_per_length: f64,
    ) -> Mesh {
        let n_int = n_intervals.max(2);
        let h = length / n_int as f64;
        let nodes: Vec<TransverseNode> = (0..=n_int)
            .map(|i| {
                let trib = if i == 0 || i == n_int { h / 2.0 } else { h };
                TransverseNode {
                    x: i as f64 * h,
                    body: ContactBody::Rod,
                    radius: 0.011,
                    clearance,
                    tributary_length: trib,
                    body_length: trib,
                    mass: rho_a * trib,
                    buoyant_weight: weight_per_length * trib,
                    bending_stiffness: ei,
                    taper: 0,
                    rod: 1,
                    coupling: None,
                    guide: None,
                }
            })
            .collect();
        let n = nodes.len();
        Mesh {
            nodes,
            h: vec![h; n_int],
            rods: 1,
            mass_per_length: vec![rho_a; n],
        }
    }

    /// A mesh from nodes given in order of increasing `x` (studies, tests: stepped beams,
    /// graded spacing). Node masses, weights, stiffnesses and tributary lengths are taken as
    /// given; the rod-body mass per length for the stability estimate is `mass / tributary`.
    pub fn from_nodes(nodes: Vec<TransverseNode>) -> Result<Mesh, TransverseError> {
        if nodes.len() < 3 {
            return Err(TransverseError::EmptyString {
                taper: 0,
                length_m: 0.0,
            });
        }
        let h: Vec<f64> = nodes.windows(2).map(|p| p[1].x - p[0].x).collect();
        if let Some(i) = h.iter().position(|&v| !(v > 0.0 && v.is_finite())) {
            return Err(TransverseError::BadParameter {
                name: "node spacing",
                value: h[i],
                expected: "node x strictly increasing",
            });
        }
        let mass_per_length = nodes
            .iter()
            .map(|p| p.mass / p.tributary_length.max(f64::MIN_POSITIVE))
            .collect();
        let rods = nodes.iter().map(|p| p.rod).max().unwrap_or(1);
        Ok(Mesh {
            nodes,
            h,
            rods,
            mass_per_length,
        })
    }

    /// Replace nodes (tests: make one node a coupling, change a clearance).
    pub fn nodes_mut(&mut self) -> &mut [TransverseNode] {
        &mut self.nodes
    }

    pub fn nodes(&self) -> &[TransverseNode] {
        &self.nodes
    }
    pub fn len(&self) -> usize {
        self.nodes.len()
    }
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }
    /// Interval lengths between consecutive nodes, m.
    pub fn intervals(&self) -> &[f64] {
        &self.h
    }
    /// String length, m.
    pub fn length(&self) -> f64 {
        self.nodes.last().map(|n| n.x).unwrap_or(0.0)
    }
    /// Number of rods (couplings = rods - 1).
    pub fn rod_count(&self) -> usize {
        self.rods
    }
    /// Rod-body mass per length at each node (the lightest side), kg/m.
    pub fn mass_per_length(&self) -> &[f64] {
        &self.mass_per_length
    }
    /// Index of the node nearest to rod coordinate `x`.
    pub fn nearest_node(&self, x: f64) -> usize {
        let i = self.nodes.partition_point(|n| n.x < x);
        if i == 0 {
            0
        } else if i >= self.nodes.len() {
            self.nodes.len() - 1
        } else if (self.nodes[i].x - x).abs() < (x - self.nodes[i - 1].x).abs() {
            i
        } else {
            i - 1
        }
    }
}

/// Indices of the nodes of one kind of body (couplings, rod bodies or guides), top to bottom.
pub fn nodes_of_body(nodes: &[TransverseNode], body: ContactBody) -> Vec<usize> {
    nodes
        .iter()
        .enumerate()
        .filter(|(_, p)| p.body == body)
        .map(|(i, _)| i)
        .collect()
}

fn rod_node(taper: &RodTaper, t: usize, rod: usize, x: f64, big_r: f64) -> TransverseNode {
    TransverseNode {
        x,
        body: ContactBody::Rod,
        radius: taper.diameter / 2.0,
        clearance: big_r - taper.diameter / 2.0,
        tributary_length: 0.0,
        body_length: 0.0,
        mass: 0.0,
        buoyant_weight: 0.0,
        bending_stiffness: 0.0,
        taper: t,
        rod,
        coupling: None,
        guide: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rodwear_well::RodKind;

    fn taper(length: f64, d: f64) -> RodTaper {
        RodTaper {
            kind: RodKind::Rod,
            diameter: d,
            length,
            rod_length: 9.0,
            coupling_diameter: 0.046,
            coupling_length: 0.1,
            density: 7800.0,
            elastic_modulus: 210e9,
            grade: rodwear_well::RodGrade::D,
        }
    }

    #[test]
    fn couplings_fall_on_nodes_and_mass_adds_up() {
        let tapers = [taper(1305.0, 0.022)];
        let mesh = Mesh::build(&tapers, &[], 0.062, 900.0, 0.5).unwrap();
        assert_eq!(mesh.len(), 2611);
        assert_eq!(mesh.rod_count(), 145);
        let couplings: Vec<&TransverseNode> = mesh
            .nodes()
            .iter()
            .filter(|n| n.body == ContactBody::Coupling)
            .collect();
        assert_eq!(couplings.len(), 144);
        for (k, c) in couplings.iter().enumerate() {
            assert!((c.x - 9.0 * (k + 1) as f64).abs() < 1e-9);
            assert_eq!(c.coupling, Some(k + 1));
            assert!((c.clearance - (0.031 - 0.023)).abs() < 1e-12);
        }
        assert!(mesh.intervals().iter().all(|&h| (h - 0.5).abs() < 1e-9));
        let total: f64 = mesh.nodes().iter().map(|n| n.mass).sum();
        let exact =
            tapers[0].density * tapers[0].area() * 1305.0 + 144.0 * tapers[0].coupling_extra_mass();
        assert!((total - exact).abs() < 1e-9 * exact, "{total} vs {exact}");
        let trib: f64 = mesh.nodes().iter().map(|n| n.tributary_length).sum();
        assert!((trib - 1305.0).abs() < 1e-9);
    }

    #[test]
    fn taper_changes_give_non_uniform_intervals_without_tiny_ones() {
        // 7/8 in over 3/4 in, lengths not multiples of the rod length.
        let tapers = [taper(400.5, 0.0222), taper(600.2, 0.0191)];
        let mesh = Mesh::build(&tapers, &[], 0.062, 900.0, 0.5).unwrap();
        let hmin = mesh
            .intervals()
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min);
        assert!(hmin > 0.25, "{hmin}");
        assert!((mesh.length() - 1000.7).abs() < 1e-9);
        // A coupling at the taper change.
        assert!(mesh
            .nodes()
            .iter()
            .any(|n| n.body == ContactBody::Coupling && (n.x - 400.5).abs() < 1e-9));
    }

    #[test]
    fn guides_sit_on_rod_nodes_of_guided_rods() {
        let tapers = [taper(90.0, 0.022)];
        let guides = [GuideSpec {
            from_md: 30.0,
            to_md: 60.0,
            per_rod: 2,
            outer_diameter: 0.056,
            length: 0.15,
            wear_factor: 1e-15,
        }];
        let mesh = Mesh::build(&tapers, &guides, 0.062, 900.0, 0.5).unwrap();
        let g: Vec<f64> = mesh
            .nodes()
            .iter()
            .filter(|n| n.body == ContactBody::Guide)
            .map(|n| n.x)
            .collect();
        // Rods 4..=6 (27-36, 36-45, 45-54 have centres 31.5, 40.5, 49.5; 54-63 has 58.5).
        assert_eq!(g.len(), 8);
        assert!(g.iter().all(|&x| x > 27.0 && x < 63.0));
    }

    #[test]
    fn a_coupling_wider_than_the_tubing_is_an_error() {
        let mut t = taper(90.0, 0.022);
        t.coupling_diameter = 0.07;
        assert!(matches!(
            Mesh::build(&[t], &[], 0.062, 900.0, 0.5),
            Err(TransverseError::NoClearance { .. })
        ));
    }
}
