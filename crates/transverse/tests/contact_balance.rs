//! Momentum balance of the contact force with couplings (erratum 7, Physical rule).
//!
//! A straight section inclined at 30 degrees, 22 mm rods in 9 m joints with 46 mm couplings
//! in 62 mm tubing, model 1 pumping (3 m stroke, 6 spm, tension swinging 10-30 kN). The rod
//! body sags between the couplings and chatters on the wall, thousands of impacts a cycle.
//! In a periodic state the radial momentum the wall removes per cycle equals the time integral
//! of the load it carries (the nodes' momentum returns to its value a cycle earlier), so the
//! time-mean contact force of a stretch far from both ends equals the normal component of its
//! buoyant weight, couplings' excess mass included, up to (i) the mean shear carried across the
//! ends of the stretch (zero by symmetry in a uniform straight section, small compared with
//! the weight of 14 joints) and (ii) the change of the stretch's radial momentum between the
//! start and the end of the averaging window (at most m v ~ 1e-3 of the load for v ~ 1 cm/s
//! over 20 s) and the small angular spread of the contact points about the low side (the
//! force magnitude exceeds the low-side component by 1 - cos of that spread).

#![allow(clippy::unwrap_used)] // tests may unwrap

use rodwear_transverse::stats::NodeStatsRecorder;
use rodwear_transverse::{
    GeometrySample, GeometryTable, Mesh, NodalAxial, StepFrame, StepObserver, TransverseSolver,
};
use rodwear_well::{ContactBody, ContactForceRule, RodKind, RodTaper, TransverseModel};

fn taper(length: f64) -> RodTaper {
    RodTaper {
        kind: RodKind::Rod,
        diameter: 0.022,
        length,
        rod_length: 9.0,
        coupling_diameter: 0.046,
        coupling_length: 0.1,
        density: 7800.0,
        elastic_modulus: 210e9,
        grade: rodwear_well::RodGrade::D,
    }
}

struct Balance {
    /// Time-mean of the summed contact force magnitudes, N.
    magnitude: f64,
    /// Time-mean of the summed low-side components, N.
    low_side: f64,
    /// Normal component of the stretch's buoyant weight, N.
    load: f64,
    impacts_per_cycle: f64,
}

fn pumping_balance(rule: ContactForceRule, dt_factor: f64) -> Balance {
    let len = 306.0;
    let a = 30_f64.to_radians();
    let mesh = Mesh::build(&[taper(len)], &[], 0.062, 900.0, 0.5).unwrap();
    assert!(mesh.nodes().iter().any(|p| p.body == ContactBody::Coupling));
    let n = mesh.len();
    let geometry = GeometryTable::constant(
        len + 10.0,
        GeometrySample {
            down1: a.sin(),
            ..Default::default()
        },
    );
    let xs: Vec<f64> = mesh.nodes().iter().map(|p| p.x).collect();
    let w_axial = mesh.nodes().iter().map(|p| p.buoyant_weight).sum::<f64>() / len * a.cos();
    let stroke = 3.0;
    let period = 10.0;
    let p = rodwear_transverse::TransverseParams {
        model: TransverseModel::One,
        stroke,
        damping: 0.5,
        contact_rule: rule,
        ..Default::default()
    };
    let axial = |t: f64| {
        let w = 2.0 * std::f64::consts::PI / period;
        let mut s = NodalAxial::uniform(n, t, 0.5 * stroke * (1.0 - (w * t).cos()), 0.0);
        // Tension falling down the string by the axial component of its weight, the bottom
        // going into slight compression on the downstroke.
        let top = 1.2e4 - 0.6e4 * (w * t).cos();
        for (f, &x) in s.force.iter_mut().zip(&xs) {
            *f = top - w_axial * x;
        }
        s.polished_rod_velocity = 0.5 * stroke * w * (w * t).sin();
        s.axial_velocity.fill(s.polished_rod_velocity);
        s
    };
    let mut s = TransverseSolver::new(mesh, geometry, p, &axial(0.0)).unwrap();
    let dt = dt_factor * s.stable_time_step(1.8e4);
    // Whole joints from coupling 5 (45 m) to coupling 27 (243 m): far from the wellhead clamp
    // and from the pump clamp at 306 m.
    const X0: f64 = 45.0;
    const X1: f64 = 243.0;
    let nodes = s.mesh().nodes().to_vec();
    let idx: Vec<usize> = (0..n)
        .filter(|&i| nodes[i].x > X0 - 0.1 && nodes[i].x < X1 + 0.1)
        .collect();
    // Ends of the stretch: half of each end coupling node belongs to it.
    let share = |i: usize| {
        if (nodes[i].x - X0).abs() < 0.1 || (nodes[i].x - X1).abs() < 0.1 {
            0.5
        } else {
            1.0
        }
    };
    let load: f64 = idx
        .iter()
        .map(|&i| share(i) * nodes[i].buoyant_weight * a.sin())
        .sum();
    let warm = 1.0;
    let cycles = 2.0;
    let (mut mag, mut low, mut time) = (0.0, 0.0, 0.0);
    let mut impacts0 = 0;
    let samples = ((warm + cycles) * period / 0.01).round() as usize;
    for k in 1..=samples {
        let t = k as f64 * 0.01;
        if (t - warm * period).abs() < 1e-9 {
            impacts0 = s.impacts();
        }
        let mut obs = |f: &rodwear_transverse::StepFrame<'_>| {
            if f.time > warm * period + 1e-9 {
                for &i in &idx {
                    let fi = share(i) * f.force_per_length[i] * nodes[i].tributary_length;
                    mag += fi * f.dt;
                    // The low side is at 180 degrees from the high side.
                    low += -fi * f.angle_from_high_side[i].cos() * f.dt;
                }
                time += f.dt;
            }
        };
        s.advance(&axial(t), dt, &mut obs).unwrap();
    }
    Balance {
        magnitude: mag / time,
        low_side: low / time,
        load,
        impacts_per_cycle: (s.impacts() - impacts0) as f64 / cycles,
    }
}

#[test]
fn contact_impulse_balances_the_weight_with_couplings_while_pumping() {
    let b = pumping_balance(ContactForceRule::Physical, 1.0);
    let err_mag = b.magnitude / b.load - 1.0;
    let err_low = b.low_side / b.load - 1.0;
    println!(
        "couplings, pumping: time-mean contact force {:.3} N (low-side component {:.3} N) vs \
         buoyant weight normal component {:.3} N: rel err {err_mag:+.3e} ({err_low:+.3e}); \
         impacts per cycle {:.0}",
        b.magnitude, b.low_side, b.load, b.impacts_per_cycle
    );
    assert!(
        b.impacts_per_cycle > 100.0,
        "the test must exercise chatter"
    );
    assert!(err_low.abs() < 1e-3, "{err_low}");
    assert!(err_mag.abs() < 1e-3, "{err_mag}");
}

/// `advance` over spans that are whole multiples of the step up to rounding (sample times
/// `k * 0.005` s, step `0.005 / 2`) takes exactly that many equal steps: an extra, shorter
/// step would alternate step lengths, which showed as a 10 % sawtooth in resting forces.
#[test]
fn advance_takes_whole_steps_without_an_extra_short_one() {
    let mesh = Mesh::build(&[taper(27.0)], &[], 0.062, 900.0, 0.5).unwrap();
    let n = mesh.len();
    let geometry = GeometryTable::constant(30.0, GeometrySample::default());
    let init = NodalAxial::uniform(n, 0.0, 0.0, 1e4);
    let mut s = TransverseSolver::new(mesh, geometry, Default::default(), &init).unwrap();
    let (sample, sub) = (0.005, 2usize);
    let dt = sample / sub as f64;
    let mut steps = Vec::new();
    for k in 1..=1000 {
        let end = NodalAxial::uniform(n, k as f64 * sample, 0.0, 1e4);
        s.advance(&end, dt, &mut |f| steps.push(f.dt)).unwrap();
    }
    assert_eq!(steps.len(), 1000 * sub);
    let worst = steps
        .iter()
        .map(|h| (h / dt - 1.0).abs())
        .fold(0.0, f64::max);
    println!(
        "advance: {} steps, largest relative deviation from dt {worst:.1e}",
        steps.len()
    );
    assert!(worst < 1e-9, "{worst}");
}

// Step observers: an observer handed to `advance_observed` sees every RK4 step once, in
// order, whether it is a struct, a closure, or an optional recorder; the recorders of `stats`
// are observers.

/// Counts the steps and adds up their lengths; checks they follow each other.
#[derive(Default)]
struct Count {
    steps: usize,
    time: f64,
    last_end: Option<f64>,
    gaps: usize,
}

impl StepObserver for Count {
    fn observe(&mut self, frame: &StepFrame<'_>) {
        if let Some(t) = self.last_end {
            if ((frame.time - frame.dt) - t).abs() > 1e-9 {
                self.gaps += 1;
            }
        }
        self.steps += 1;
        self.time += frame.dt;
        self.last_end = Some(frame.time);
    }
}

fn small_solver() -> (TransverseSolver, usize) {
    let mesh = Mesh::build(&[taper(27.0)], &[], 0.062, 900.0, 0.5).unwrap();
    let n = mesh.len();
    let geometry = GeometryTable::constant(30.0, GeometrySample::default());
    let init = NodalAxial::uniform(n, 0.0, 0.0, 1e4);
    let s = TransverseSolver::new(mesh, geometry, Default::default(), &init).unwrap();
    (s, n)
}

#[test]
fn an_observer_sees_every_step_of_a_cycle() {
    let (mut s, n) = small_solver();
    // One 10 s cycle in 5 ms samples, 3 RK4 steps per sample.
    let (period, sample, sub) = (10.0, 0.005, 3usize);
    let samples = (period / sample) as usize;
    let dt = sample / sub as f64;
    let mut count = Count::default();
    let mut closure_steps = 0usize;
    let mut maybe: Option<Count> = Some(Count::default());
    let mut absent: Option<Count> = None;
    let mut stats = NodeStatsRecorder::new(s.mesh(), 0.0, period);
    for k in 1..=samples {
        let end = NodalAxial::uniform(n, k as f64 * sample, 0.0, 1e4);
        // Several observers at once, as the sim driver's recording does.
        let mut all = |f: &StepFrame<'_>| {
            count.observe(f);
            maybe.observe(f);
            absent.observe(f);
            stats.observe(f);
            closure_steps += 1;
        };
        s.advance_observed(&end, dt, &mut all).unwrap();
    }
    assert_eq!(count.steps, samples * sub);
    assert_eq!(closure_steps, samples * sub);
    assert_eq!(count.gaps, 0);
    assert!((count.time - period).abs() < 1e-9, "{}", count.time);
    assert!((s.time() - period).abs() < 1e-9);
    assert_eq!(maybe.as_ref().map(|c| c.steps), Some(samples * sub));
    assert!(absent.is_none());
    assert!(
        (stats.duration() - period).abs() < 1e-9,
        "{}",
        stats.duration()
    );
}

#[test]
fn advance_with_a_closure_and_advance_observed_take_the_same_steps() {
    let (mut a, n) = small_solver();
    let (mut b, _) = small_solver();
    let dt = 0.002;
    let mut times_a = Vec::new();
    let mut times_b = Count::default();
    for k in 1..=50 {
        let end = NodalAxial::uniform(n, k as f64 * 0.005, 0.0, 1e4);
        a.advance(&end, dt, &mut |f| times_a.push(f.time)).unwrap();
        b.advance_observed(&end, dt, &mut times_b).unwrap();
    }
    assert_eq!(times_a.len(), times_b.steps);
    assert_eq!(a.u(), b.u());
    assert_eq!(a.velocity_w(), b.velocity_w());
}
