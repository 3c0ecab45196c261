//! rodwear-wear: contact work -> tubing wear (White-Dawson / Archard), groove depth from the
//! crescent geometry, wear life and remaining burst strength.
//!
//! # What it does
//!
//! The coupled driver (rodwear-sim) calls [`WearAccumulator::observe`] once per transverse time
//! step with a [`ContactFrame`]: for every node its contact force per length `q` (N/m), its MD
//! `s_w(t)` and its axial sliding speed `v`. The frictional work of node `i` in the step is
//!
//! ```text
//! dW_i = q_i * L_i * |v_i| * dt          (J; L_i: the node's length, ContactNode::length)
//! ```
//!
//! and it is laid on the tubing where the node rubs it, spread evenly over the MD swept in the
//! step, `[s_w - v dt, s_w]` (a coupling at rod position x rubs the tubing over its whole
//! stroke), into the cell (MD bin, angular sector from the high side) of the contact angle.
//!
//! # Wear law (White-Dawson / Archard)
//!
//! Worn tubing volume = WF x frictional energy, so per unit length of tubing
//! `groove area = WF x (side force per length) x sliding distance`. WF is the tubing wear
//! factor of the pair, 1/Pa (`ContactNode::tubing_wear_factor`: the coupling/tubing,
//! rod-body/tubing or guide/tubing value, see [`tubing_wear_factor`]). Handbook values are of
//! order 1e-10 1/psi = 1.4504e-14 1/Pa and need field calibration; rodwear's defaults are in
//! rodwear_well::WearSettings (2e-10 1/psi for steel on tubing).
//!
//! # From area to depth and life
//!
//! The groove cross-section area in a cell grows linearly in time (the clearance, and so the
//! dynamics, are kept fixed: the groove is NOT grown and the dynamics NOT re-run). The depth of
//! a crescent of that area cut by a body of radius `r` into the bore of radius `R` is found by
//! inverting the exact lens area ([`crescent`]). The wear life of an MD bin is the time until
//! its groove reaches the allowed depth `allowed_wall_loss x (OD - ID)/2`:
//! `life = A(r, R, d_allowed) / (dA/dt)`, exact under linear area growth.
//!
//! Details and choices (documented in [`WearAccumulator::finish`]): the groove radius of a bin
//! is the area-weighted radius of the bodies that wore it; a groove is wider than one angular
//! sector, so the area of a bin is the largest sum over a window of adjacent sectors as wide as
//! the groove at the allowed depth.
//!
//! The equations, with the life and burst criteria, are also in `docs/physics.md` (section 6).
//!
//! # Example
//!
//! The crescent a 46 mm coupling cuts 2.75 mm deep into 62 mm tubing is its disk minus the
//! circle-circle intersection with the bore; [`crescent::groove_depth`] inverts it, and
//! Barlow gives the burst pressure of the wall left:
//!
//! ```
//! use rodwear_wear::{crescent, life};
//! let (r, big_r, d) = (0.023, 0.031, 0.00275); // coupling radius, bore radius, depth (m)
//! let area = crescent::groove_area(r, big_r, d);
//!
//! let e = big_r - r + d; // centre distance
//! let lens = r * r * ((e * e + r * r - big_r * big_r) / (2.0 * e * r)).acos()
//!     + big_r * big_r * ((e * e + big_r * big_r - r * r) / (2.0 * e * big_r)).acos()
//!     - 0.5 * ((-e + r + big_r) * (e + r - big_r) * (e - r + big_r) * (e + r + big_r)).sqrt();
//! let pi_r2 = std::f64::consts::PI * r * r;
//! assert!((area - (pi_r2 - lens)).abs() < 1e-9 * area);
//! assert!((crescent::groove_depth(r, big_r, area) - d).abs() < 1e-9);
//!
//! // 73 mm OD, 5.5 mm wall, J-55 (55 ksi = 379.2 MPa): half the wall gone halves the burst pressure.
//! let y = 55e3 * 6_894.757;
//! let new = life::barlow_burst_pressure(y, 0.0055, 0.073);
//! assert!((life::barlow_burst_pressure(y, 0.0055 - d, 0.073) - 0.5 * new).abs() < 1e-6 * new);
//! ```

pub mod crescent;
pub mod life;

pub use rodwear_well::ContactBody;
use rodwear_well::{GuideSpec, Tubing, WearSettings};

use std::f64::consts::PI;

/// A transverse node as the wear model sees it (fixed for a run).
#[derive(Debug, Clone, PartialEq)]
pub struct ContactNode {
    /// Rod material coordinate (distance along the rod from its top), m.
    pub x: f64,
    pub body: ContactBody,
    /// Length of rod this node stands for (tributary length), m; for a coupling or guide
    /// node, the length of the coupling or guide. Whatever the choice, the contract is that
    /// `ContactFrame::force_per_length[i] * length` is the node's contact force, N.
    pub length: f64,
    /// Length of the body itself along the rod, m: the coupling's (or guide's) own length,
    /// the tributary length for a rod-body node. The coupling's own wear is spread over its
    /// lateral surface `pi D body_length` (not over `length`, which for a coupling node is
    /// the tributary length of the mesh, e.g. 0.5 m against a 0.1 m coupling).
    pub body_length: f64,
    /// Radius of the body touching the tubing, m.
    pub radius: f64,
    /// Wear factor of the tubing against this body, 1/Pa.
    pub tubing_wear_factor: f64,
}

/// The contact state of every node over one transverse time step, in node order.
#[derive(Debug, Clone, Copy)]
pub struct ContactFrame<'a> {
    /// Time at the end of the step, s.
    pub time: f64,
    /// Step length, s.
    pub dt: f64,
    /// MD of each node at this time (s_w = x - (S - u_s(t))), m.
    pub md: &'a [f64],
    /// Contact force per length, N/m, averaged over the step (impulses spread over dt; the
    /// physical rule of docs/physics.md, erratum 7). Zero when not in contact.
    pub force_per_length: &'a [f64],
    /// Contact angle from the high side of the hole, rad, in [0, 2 pi).
    pub angle_from_high_side: &'a [f64],
    /// Axial sliding speed of each node against the tubing, m/s (signed, positive down).
    pub axial_velocity: &'a [f64],
}

/// The tubing wear factor (1/Pa) of the pair a body forms with the tubing: couplings use
/// `settings.tubing_wear_factor`, rod bodies `settings.rod_body_wear_factor`, guides the
/// guide's own `GuideSpec::wear_factor` (falling back to the coupling value without a spec).
pub fn tubing_wear_factor(
    body: ContactBody,
    settings: &WearSettings,
    guide: Option<&GuideSpec>,
) -> f64 {
    match body {
        ContactBody::Coupling => settings.tubing_wear_factor,
        ContactBody::Rod => settings.rod_body_wear_factor,
        ContactBody::Guide => guide.map_or(settings.tubing_wear_factor, |g| g.wear_factor),
    }
}

/// Why a wear model could not be set up.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum WearError {
    /// The tubing or the wear settings fail the well's checks ([`Tubing::validate`],
    /// [`WearSettings::validate`]); the error names the field.
    #[error("{0}")]
    Invalid(rodwear_well::InputError),
    #[error("wear grid: bin length {bin_length} m, {bins} bins and {sectors} sectors (need bin length > 0, at least one bin and one sector)")]
    BadGrid {
        bin_length: f64,
        bins: usize,
        sectors: usize,
    },
    #[error("node {index} ({body} at x = {x} m): radius {radius} m must be positive and smaller than the tubing bore radius {bore_radius} m")]
    BadNodeRadius {
        index: usize,
        body: &'static str,
        x: f64,
        radius: f64,
        bore_radius: f64,
    },
    #[error("node {index} ({body} at x = {x} m): length {length} m and wear factor {wear_factor} 1/Pa must be finite and not negative")]
    BadNode {
        index: usize,
        body: &'static str,
        x: f64,
        length: f64,
        wear_factor: f64,
    },
}

/// The tubing surface on which wear is collected: MD bins from the wellhead down, times
/// angular sectors counted from the high side of the hole.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TubingGrid {
    /// Length of one MD bin, m.
    pub bin_length: f64,
    /// Number of MD bins; bin `k` covers `[k, k+1) x bin_length`.
    pub bins: usize,
    /// Number of angular sectors of `2 pi / sectors` each, sector 0 starting at the high side.
    pub sectors: usize,
}

impl TubingGrid {
    /// Bins of `bin_length` covering `[0, md_bottom]`, and `sectors` angular sectors.
    pub fn new(md_bottom: f64, bin_length: f64, sectors: usize) -> Result<Self, WearError> {
        let bins = if bin_length > 0.0 && md_bottom.is_finite() && md_bottom > 0.0 {
            (md_bottom / bin_length).ceil() as usize
        } else {
            0
        };
        let grid = TubingGrid {
            bin_length,
            bins,
            sectors,
        };
        if !(bin_length > 0.0 && bin_length.is_finite()) || bins == 0 || sectors == 0 {
            return Err(WearError::BadGrid {
                bin_length,
                bins,
                sectors,
            });
        }
        Ok(grid)
    }

    /// The default grid: 0.5 m bins (the seed's node spacing) and 36 sectors of 10 degrees.
    pub fn standard(md_bottom: f64) -> Result<Self, WearError> {
        TubingGrid::new(md_bottom, 0.5, 36)
    }

    /// MD of the bottom of the last bin, m.
    pub fn md_bottom(&self) -> f64 {
        self.bins as f64 * self.bin_length
    }

    /// MD of the centre of bin `k`, m.
    pub fn bin_center(&self, k: usize) -> f64 {
        (k as f64 + 0.5) * self.bin_length
    }

    /// Angular width of a sector, rad.
    pub fn sector_width(&self) -> f64 {
        2.0 * PI / self.sectors as f64
    }

    /// Angle of the centre of sector `j` from the high side, rad.
    pub fn sector_center(&self, j: usize) -> f64 {
        (j as f64 + 0.5) * self.sector_width()
    }

    fn sector_of(&self, angle: f64) -> usize {
        let a = if (0.0..2.0 * PI).contains(&angle) {
            angle
        } else {
            angle.rem_euclid(2.0 * PI)
        };
        ((a * (self.sectors as f64 / (2.0 * PI))) as usize).min(self.sectors - 1)
    }
}

/// Collects contact work over a run, step by step (an observer of the transverse driver).
#[derive(Debug, Clone)]
pub struct WearAccumulator {
    nodes: Vec<ContactNode>,
    grid: TubingGrid,
    tubing: Tubing,
    settings: WearSettings,
    /// Frictional energy per cell, J, row-major `[bin * sectors + sector]`.
    cell_energy: Vec<f64>,
    /// Groove area per cell, m2 (WF x energy / bin length).
    cell_area: Vec<f64>,
    /// Sum of (groove area x body radius) per cell, m3, for the groove radius.
    cell_area_radius: Vec<f64>,
    /// Groove area per MD bin by body: [rod, coupling, guide], m2.
    bin_area_by_body: Vec<[f64; 3]>,
    node_work: Vec<f64>,
    node_impulse: Vec<f64>,
    node_contact_time: Vec<f64>,
    node_max_force: Vec<f64>,
    node_max_time: Vec<f64>,
    /// Sum of md x dt per node (for the time-mean MD), m s.
    node_md_time: Vec<f64>,
    observed_time: f64,
    steps: u64,
    work_outside_grid: f64,
    skipped_samples: u64,
}

impl WearAccumulator {
    /// Set up an accumulator for `nodes` (in the order of every [`ContactFrame`]'s slices).
    pub fn new(
        nodes: Vec<ContactNode>,
        tubing: &Tubing,
        settings: &WearSettings,
        grid: TubingGrid,
    ) -> Result<Self, WearError> {
        tubing.validate().map_err(WearError::Invalid)?;
        settings.validate().map_err(WearError::Invalid)?;
        let id = tubing.inner_diameter;
        if !(grid.bin_length > 0.0 && grid.bins > 0 && grid.sectors > 0) {
            return Err(WearError::BadGrid {
                bin_length: grid.bin_length,
                bins: grid.bins,
                sectors: grid.sectors,
            });
        }
        let bore_radius = 0.5 * id;
        for (index, n) in nodes.iter().enumerate() {
            if !(n.radius > 0.0 && n.radius < bore_radius) {
                return Err(WearError::BadNodeRadius {
                    index,
                    body: n.body.as_str(),
                    x: n.x,
                    radius: n.radius,
                    bore_radius,
                });
            }
            if !(n.length >= 0.0
                && n.length.is_finite()
                && n.body_length >= 0.0
                && n.body_length.is_finite()
                && n.tubing_wear_factor >= 0.0
                && n.tubing_wear_factor.is_finite())
            {
                return Err(WearError::BadNode {
                    index,
                    body: n.body.as_str(),
                    x: n.x,
                    length: n.length,
                    wear_factor: n.tubing_wear_factor,
                });
            }
        }
        let cells = grid.bins * grid.sectors;
        let n = nodes.len();
        Ok(WearAccumulator {
            nodes,
            grid,
            tubing: tubing.clone(),
            settings: settings.clone(),
            cell_energy: vec![0.0; cells],
            cell_area: vec![0.0; cells],
            cell_area_radius: vec![0.0; cells],
            bin_area_by_body: vec![[0.0; 3]; grid.bins],
            node_work: vec![0.0; n],
            node_impulse: vec![0.0; n],
            node_contact_time: vec![0.0; n],
            node_max_force: vec![0.0; n],
            node_max_time: vec![0.0; n],
            node_md_time: vec![0.0; n],
            observed_time: 0.0,
            steps: 0,
            work_outside_grid: 0.0,
            skipped_samples: 0,
        })
    }

    /// The nodes, in frame order.
    pub fn nodes(&self) -> &[ContactNode] {
        &self.nodes
    }

    /// The grid.
    pub fn grid(&self) -> &TubingGrid {
        &self.grid
    }

    /// Total time observed so far (sum of the frames' dt), s.
    pub fn observed_time(&self) -> f64 {
        self.observed_time
    }

    /// Add one transverse step. Nodes beyond the frame's slices are ignored; non-finite
    /// samples are skipped (and counted in [`WearResult::skipped_samples`]), never
    /// accumulated.
    pub fn observe(&mut self, frame: &ContactFrame) {
        let dt = frame.dt;
        if !(dt > 0.0 && dt.is_finite()) {
            self.skipped_samples += 1;
            return;
        }
        self.observed_time += dt;
        self.steps += 1;
        let n = self
            .nodes
            .len()
            .min(frame.md.len())
            .min(frame.force_per_length.len())
            .min(frame.angle_from_high_side.len())
            .min(frame.axial_velocity.len());
        for i in 0..n {
            if frame.md[i].is_finite() {
                self.node_md_time[i] += frame.md[i] * dt;
            }
            let q = frame.force_per_length[i];
            if q == 0.0 {
                continue;
            }
            let (md, v, angle) = (
                frame.md[i],
                frame.axial_velocity[i],
                frame.angle_from_high_side[i],
            );
            if !(q > 0.0 && q.is_finite() && md.is_finite() && v.is_finite() && angle.is_finite()) {
                self.skipped_samples += 1;
                continue;
            }
            let node = &self.nodes[i];
            let side_force = q * node.length;
            self.node_impulse[i] += side_force * dt;
            self.node_contact_time[i] += dt;
            if q > self.node_max_force[i] {
                self.node_max_force[i] = q;
                self.node_max_time[i] = frame.time;
            }
            let work = side_force * v.abs() * dt;
            if work <= 0.0 {
                continue;
            }
            self.node_work[i] += work;
            let (wf, r) = (node.tubing_wear_factor, node.radius);
            let body = body_index(node.body);
            let sector = self.grid.sector_of(angle);
            let start = md - v * dt;
            self.deposit(start.min(md), start.max(md), work, sector, (wf, r, body));
        }
    }

    /// Spread `work` evenly over the MD interval `[lo, hi]`.
    /// `pair` = (tubing wear factor, body radius, body index).
    fn deposit(&mut self, lo: f64, hi: f64, work: f64, sector: usize, pair: (f64, f64, usize)) {
        let bl = self.grid.bin_length;
        let span = hi - lo;
        // Bin indices as integers, clamped to one bin beyond either end of the grid (anything
        // there is outside the grid anyway).
        let limit = self.grid.bins as f64 + 1.0;
        let first = (lo / bl).floor().clamp(-1.0, limit) as i64;
        let last = (hi / bl).floor().clamp(-1.0, limit) as i64;
        if span <= 1e-12 * bl || first == last {
            self.deposit_bin(first, work, sector, pair);
            return;
        }
        for k in first..=last {
            let a = lo.max(k as f64 * bl);
            let b = hi.min((k + 1) as f64 * bl);
            if b > a {
                self.deposit_bin(k, work * (b - a) / span, sector, pair);
            }
        }
    }

    fn deposit_bin(
        &mut self,
        bin: i64,
        work: f64,
        sector: usize,
        (wf, r, body): (f64, f64, usize),
    ) {
        if bin < 0 || bin >= self.grid.bins as i64 {
            self.work_outside_grid += work;
            return;
        }
        let c = bin as usize * self.grid.sectors + sector;
        let area = wf * work / self.grid.bin_length;
        self.cell_energy[c] += work;
        self.cell_area[c] += area;
        self.cell_area_radius[c] += area * r;
        self.bin_area_by_body[bin as usize][body] += area;
    }

    /// Scale from observed work to one operating year.
    fn year_scale(&self, simulated_time: f64) -> f64 {
        let time = if simulated_time > 0.0 && simulated_time.is_finite() {
            simulated_time
        } else {
            self.observed_time
        };
        let operating = life::SECONDS_PER_YEAR * self.settings.runtime_fraction;
        if time > 0.0 {
            operating / time
        } else {
            0.0
        }
    }

    fn allowed_depth(&self) -> f64 {
        self.settings.allowed_wall_loss
            * life::wall_thickness(self.tubing.inner_diameter, self.tubing.outer_diameter)
    }

    /// Groove radius and the worst window of sectors of bin `k` (total area `area`, area x
    /// radius `area_r`): (radius, window area, first sector, width in sectors).
    fn groove_window(
        &self,
        k: usize,
        area: f64,
        area_r: f64,
        allowed_depth: f64,
    ) -> (f64, f64, usize, usize) {
        let ns = self.grid.sectors;
        let bore_radius = 0.5 * self.tubing.inner_diameter;
        let r_g = area_r / area;
        let phi = crescent::groove_half_angle(r_g, bore_radius, allowed_depth);
        let width = ((2.0 * phi / self.grid.sector_width()).ceil() as usize).clamp(1, ns);
        let cells = &self.cell_area[k * ns..(k + 1) * ns];
        // Sliding circular window; the best one is summed afresh at the end.
        let (mut best, mut best_start) = (-1.0, 0);
        let mut running: f64 = cells[..width].iter().sum();
        for start in 0..ns {
            if start > 0 {
                running += cells[(start + width - 1) % ns] - cells[start - 1];
            }
            if running > best {
                best = running;
                best_start = start;
            }
        }
        let best: f64 = (0..width).map(|m| cells[(best_start + m) % ns]).sum();
        (r_g, best, best_start, width)
    }

    /// The wear of MD bin `k` (see [`WearAccumulator::finish`] for the rules).
    fn bin_wear(&self, k: usize, scale: f64, allowed_depth: f64) -> BinWear {
        let grid = &self.grid;
        let ns = grid.sectors;
        let bore_radius = 0.5 * self.tubing.inner_diameter;
        let row = k * ns..(k + 1) * ns;
        let energy: f64 = self.cell_energy[row.clone()].iter().sum();
        let area: f64 = self.cell_area[row.clone()].iter().sum();
        let area_r: f64 = self.cell_area_radius[row.clone()].iter().sum();
        let md = grid.bin_center(k);
        if area <= 0.0 {
            return BinWear {
                md,
                energy_per_year: energy * scale,
                area_per_year: 0.0,
                angle_from_high_side: 0.0,
                groove_radius: 0.0,
                dominant_body: None,
                depth_after_one_year: 0.0,
                life_years: None,
            };
        }
        let (r_g, best, best_start, width) = self.groove_window(k, area, area_r, allowed_depth);
        let cells = &self.cell_area[row];
        let (mut cx, mut cy) = (0.0, 0.0);
        for m in 0..width {
            let j = (best_start + m) % ns;
            let a = grid.sector_center(j);
            cx += cells[j] * a.cos();
            cy += cells[j] * a.sin();
        }
        let angle = cy.atan2(cx).rem_euclid(2.0 * PI);
        let rate = best * scale;
        let allowed_area = crescent::groove_area(r_g, bore_radius, allowed_depth);
        BinWear {
            md,
            energy_per_year: energy * scale,
            area_per_year: rate,
            angle_from_high_side: angle,
            groove_radius: r_g,
            dominant_body: dominant_body(&self.bin_area_by_body[k]),
            depth_after_one_year: crescent::groove_depth(r_g, bore_radius, rate),
            life_years: if rate > 0.0 {
                Some(allowed_area / rate)
            } else {
                None
            },
        }
    }

    /// The deepest groove after `years` operating years at the wear rate observed so far, and
    /// its MD: `(depth m, md m)`, `(0, 0)` without wear. Cheaper than [`WearAccumulator::finish`]
    /// (no per-node results, no copies of the cell maps): for live outputs (FMU).
    pub fn deepest_groove_after(&self, years: f64, simulated_time: f64) -> (f64, f64) {
        let scale = self.year_scale(simulated_time);
        let allowed = self.allowed_depth();
        let bore_radius = 0.5 * self.tubing.inner_diameter;
        let ns = self.grid.sectors;
        let mut best = (0.0, 0.0);
        for k in 0..self.grid.bins {
            if self.bin_area_by_body[k].iter().all(|a| *a <= 0.0) {
                continue;
            }
            let row = k * ns..(k + 1) * ns;
            let area: f64 = self.cell_area[row.clone()].iter().sum();
            let area_r: f64 = self.cell_area_radius[row].iter().sum();
            let (r_g, window, _, _) = self.groove_window(k, area, area_r, allowed);
            let d = crescent::groove_depth(r_g, bore_radius, window * scale * years.max(0.0));
            if d > best.0 {
                best = (d, self.grid.bin_center(k));
            }
        }
        best
    }

    /// Turn the accumulated work into wear rates, groove depths and lives.
    ///
    /// `simulated_time` is the time the observed frames stand for (normally a whole number of
    /// pumping cycles, so that the rates are those of the periodic state); the rates are scaled
    /// to one operating year of `365.25 d x runtime_fraction`. If `simulated_time` is not
    /// positive, the observed time is used.
    ///
    /// Per MD bin:
    /// - groove radius `r_g` = area-weighted radius of the bodies that wore it (a coupling of
    ///   23 mm and a rod body of 11 mm both rub most bins of a stroke; the one that removes more
    ///   metal shapes the groove);
    /// - the groove at the allowed depth spans `2 phi` on the bore ([`crescent::groove_half_angle`]),
    ///   wider than a 10-degree sector: the bin's groove area is the largest sum of areas over
    ///   `ceil(2 phi / sector width)` adjacent sectors (all of it if the contact angle never
    ///   moves); its angle is the area-weighted circular mean of that window;
    /// - depth after Y years = crescent depth of area `Y x dA/dt`; life = area at the allowed
    ///   depth / `dA/dt`.
    ///
    /// Coupling wear (of the coupling itself): volume per year = coupling_wear_factor x the
    /// coupling's frictional energy per year, reported also as a uniform radial loss
    /// `V / (pi D L)`, L the coupling's own length ([`ContactNode::body_length`]) (couplings turn as the rods rotate, so their OD wears all round).
    pub fn finish(&self, simulated_time: f64) -> WearResult {
        let grid = self.grid;
        let time = if simulated_time > 0.0 && simulated_time.is_finite() {
            simulated_time
        } else {
            self.observed_time
        };
        let operating = life::SECONDS_PER_YEAR * self.settings.runtime_fraction;
        let scale = self.year_scale(simulated_time);
        let bore_radius = 0.5 * self.tubing.inner_diameter;
        let wall = life::wall_thickness(self.tubing.inner_diameter, self.tubing.outer_diameter);
        let allowed_depth = self.allowed_depth();

        let bins: Vec<BinWear> = (0..grid.bins)
            .map(|k| self.bin_wear(k, scale, allowed_depth))
            .collect();

        let cycles_scale = if time > 0.0 { 1.0 / time } else { 0.0 };
        let nodes = self
            .nodes
            .iter()
            .enumerate()
            .map(|(i, n)| {
                let work_per_year = self.node_work[i] * scale;
                let coupling_volume = if n.body == ContactBody::Coupling {
                    self.settings.coupling_wear_factor * work_per_year
                } else {
                    0.0
                };
                let lateral_area = PI * 2.0 * n.radius * n.body_length;
                NodeWear {
                    x: n.x,
                    mean_md: if self.observed_time > 0.0 {
                        self.node_md_time[i] / self.observed_time
                    } else {
                        n.x
                    },
                    body: n.body,
                    length: n.length,
                    radius: n.radius,
                    mean_side_force: self.node_impulse[i] * cycles_scale,
                    max_force_per_length: self.node_max_force[i],
                    time_of_max: self.node_max_time[i],
                    contact_fraction: self.node_contact_time[i] * cycles_scale,
                    work_rate: self.node_work[i] * cycles_scale,
                    work_per_year,
                    coupling_wear_volume_per_year: coupling_volume,
                    coupling_radial_loss_per_year: if lateral_area > 0.0 {
                        coupling_volume / lateral_area
                    } else {
                        0.0
                    },
                }
            })
            .collect();

        let critical_index = bins
            .iter()
            .enumerate()
            .filter_map(|(k, b)| b.life_years.map(|l| (k, l)))
            .fold(None::<(usize, f64)>, |acc, (k, l)| match acc {
                Some((_, best)) if best <= l => acc,
                _ => Some((k, l)),
            })
            .map(|(k, _)| k);
        let y = self.tubing.yield_strength;
        let od = self.tubing.outer_diameter;
        let critical = critical_index.map(|k| {
            let b: &BinWear = &bins[k];
            CriticalDepth {
                bin: k,
                md: b.md,
                angle_from_high_side: b.angle_from_high_side,
                life_years: b.life_years.unwrap_or(f64::INFINITY),
                depth_after_one_year: b.depth_after_one_year,
                groove_radius: b.groove_radius,
                body: b.dominant_body,
                burst_pressure_new: life::barlow_burst_pressure(y, wall, od),
                burst_pressure_after_one_year: life::barlow_burst_pressure(
                    y,
                    wall - b.depth_after_one_year,
                    od,
                ),
                burst_pressure_end_of_life: life::barlow_burst_pressure(
                    y,
                    wall - allowed_depth,
                    od,
                ),
            }
        });

        WearResult {
            grid,
            simulated_time: time,
            operating_seconds_per_year: operating,
            bore_radius,
            wall_thickness: wall,
            allowed_depth,
            outer_diameter: od,
            yield_strength: y,
            cell_energy_per_year: self.cell_energy.iter().map(|e| e * scale).collect(),
            cell_area_per_year: self.cell_area.iter().map(|a| a * scale).collect(),
            tubing_life_years: critical.as_ref().map(|c| c.life_years),
            critical,
            bins,
            nodes,
            work_outside_grid_per_year: self.work_outside_grid * scale,
            skipped_samples: self.skipped_samples,
            steps: self.steps,
        }
    }
}

fn body_index(body: ContactBody) -> usize {
    match body {
        ContactBody::Rod => 0,
        ContactBody::Coupling => 1,
        ContactBody::Guide => 2,
    }
}

fn dominant_body(area: &[f64; 3]) -> Option<ContactBody> {
    let bodies = [ContactBody::Rod, ContactBody::Coupling, ContactBody::Guide];
    let (k, a) = area.iter().enumerate().fold(
        (0, 0.0),
        |best, (k, &a)| if a > best.1 { (k, a) } else { best },
    );
    (a > 0.0).then_some(bodies[k])
}

/// Wear of one MD bin of the tubing.
#[derive(Debug, Clone, PartialEq)]
pub struct BinWear {
    /// MD of the bin centre, m.
    pub md: f64,
    /// Frictional energy deposited per operating year, all sectors, J.
    pub energy_per_year: f64,
    /// Groove area growth per operating year in the worst groove window, m2.
    pub area_per_year: f64,
    /// Angle of the groove from the high side, rad.
    pub angle_from_high_side: f64,
    /// Radius of the body that cuts the groove (area-weighted), m. 0 without wear.
    pub groove_radius: f64,
    /// The kind of body that removed the most tubing here. None without wear.
    pub dominant_body: Option<ContactBody>,
    /// Groove depth after one operating year, m.
    pub depth_after_one_year: f64,
    /// Years until the groove reaches the allowed depth. None: no wear here.
    pub life_years: Option<f64>,
}

impl BinWear {
    /// Groove depth after `years` operating years, m (clearance kept fixed).
    pub fn depth_after(&self, years: f64, bore_radius: f64) -> f64 {
        if self.area_per_year <= 0.0 {
            return 0.0;
        }
        crescent::groove_depth(
            self.groove_radius,
            bore_radius,
            self.area_per_year * years.max(0.0),
        )
    }
}

/// Contact statistics and wear of one node (over the observed time).
#[derive(Debug, Clone, PartialEq)]
pub struct NodeWear {
    /// Rod coordinate, m.
    pub x: f64,
    /// Time-mean MD of the node over the observed frames, m.
    pub mean_md: f64,
    pub body: ContactBody,
    pub length: f64,
    pub radius: f64,
    /// Time-mean side force (contact force per length x node length), N.
    pub mean_side_force: f64,
    /// Largest contact force per length seen, N/m.
    pub max_force_per_length: f64,
    /// Time of that maximum, s.
    pub time_of_max: f64,
    /// Share of the time in contact.
    pub contact_fraction: f64,
    /// Mean frictional power against the tubing, W.
    pub work_rate: f64,
    /// Frictional energy per operating year, J.
    pub work_per_year: f64,
    /// Volume worn off a coupling per operating year, m3 (0 for other bodies).
    pub coupling_wear_volume_per_year: f64,
    /// That volume as a uniform loss of coupling radius per year, m.
    pub coupling_radial_loss_per_year: f64,
}

/// The first place to wear through.
#[derive(Debug, Clone, PartialEq)]
pub struct CriticalDepth {
    /// Index of the MD bin.
    pub bin: usize,
    /// MD, m.
    pub md: f64,
    /// Groove angle from the high side, rad.
    pub angle_from_high_side: f64,
    /// Years to the allowed wall loss.
    pub life_years: f64,
    /// Groove depth after one year, m.
    pub depth_after_one_year: f64,
    /// Groove radius, m.
    pub groove_radius: f64,
    /// The kind of body that wore it most.
    pub body: Option<ContactBody>,
    /// Barlow burst pressure of the new tubing, Pa.
    pub burst_pressure_new: f64,
    /// Barlow burst pressure with the wall left after one year, Pa.
    pub burst_pressure_after_one_year: f64,
    /// Barlow burst pressure at the end of life (allowed loss reached), Pa.
    pub burst_pressure_end_of_life: f64,
}

/// Everything the wear model predicts for a run.
#[derive(Debug, Clone, PartialEq)]
pub struct WearResult {
    pub grid: TubingGrid,
    /// Time the observations stand for, s.
    pub simulated_time: f64,
    /// Pumping seconds per operating year (365.25 d x runtime fraction).
    pub operating_seconds_per_year: f64,
    /// Tubing bore radius ID/2, m.
    pub bore_radius: f64,
    /// New wall thickness (OD - ID)/2, m.
    pub wall_thickness: f64,
    /// Groove depth at end of life, m.
    pub allowed_depth: f64,
    pub outer_diameter: f64,
    pub yield_strength: f64,
    /// Frictional energy per year per cell, J, `[bin * sectors + sector]`.
    pub cell_energy_per_year: Vec<f64>,
    /// Groove area per year per cell, m2.
    pub cell_area_per_year: Vec<f64>,
    /// One entry per MD bin.
    pub bins: Vec<BinWear>,
    /// One entry per node, in node order.
    pub nodes: Vec<NodeWear>,
    /// The bin with the shortest life (None: no wear anywhere).
    pub critical: Option<CriticalDepth>,
    /// Shortest life, years.
    pub tubing_life_years: Option<f64>,
    /// Work done outside the grid (above the wellhead or below its last bin), J per year.
    pub work_outside_grid_per_year: f64,
    /// Non-finite samples skipped.
    pub skipped_samples: u64,
    /// Frames observed.
    pub steps: u64,
}

impl WearResult {
    /// Up to `n` bins with the shortest lives, at least `min_separation` m apart (the local
    /// worst of each worn interval first), sorted by life.
    pub fn most_critical(&self, n: usize, min_separation: f64) -> Vec<&BinWear> {
        let mut order: Vec<&BinWear> = self
            .bins
            .iter()
            .filter(|b| b.life_years.is_some())
            .collect();
        order.sort_by(|a, b| {
            let la = a.life_years.unwrap_or(f64::INFINITY);
            let lb = b.life_years.unwrap_or(f64::INFINITY);
            la.total_cmp(&lb).then(a.md.total_cmp(&b.md))
        });
        let mut picked: Vec<&BinWear> = Vec::new();
        for b in order {
            if picked.len() >= n {
                break;
            }
            if picked.iter().all(|p| (p.md - b.md).abs() >= min_separation) {
                picked.push(b);
            }
        }
        picked
    }

    /// Groove depth of every bin after `years` operating years, m.
    pub fn depths_after(&self, years: f64) -> Vec<f64> {
        self.bins
            .iter()
            .map(|b| b.depth_after(years, self.bore_radius))
            .collect()
    }
}
