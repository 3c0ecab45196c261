//! The SVG plots of `rodwear simulate`, in the manner of the seed's Figs. 5-13: contact
//! force and distance from the borehole axis against depth (cycle statistics and at each
//! snapshot), against time at each monitored depth, and the depth-time map of the contact
//! force.

use std::fmt::Write as _;

use rodwear_plot::{Heatmap, LinePlot};
use rodwear_sim::{ContactBody, MonitorSeries, RunResult, Snapshot};

fn series(r: &RunResult, body: ContactBody, f: impl Fn(usize) -> f64) -> Vec<(f64, f64)> {
    r.nodes
        .iter()
        .enumerate()
        .filter(|(_, n)| n.body == body)
        .map(|(i, n)| (n.x, f(i)))
        .collect()
}

/// Contact force (mean and max over the cycle) against depth, per kind of node.
pub fn depth_plot(r: &RunResult) -> String {
    let mut p = LinePlot::new(
        &format!("Contact force over one cycle, model {}", r.model.number()),
        "Contact force (N/m)",
        "Measured depth at bottom of stroke (m)",
    )
    .invert_y();
    for body in [ContactBody::Coupling, ContactBody::Rod, ContactBody::Guide] {
        let max = series(r, body, |i| r.node_stats[i].max_force_n_per_m);
        if max.is_empty() {
            continue;
        }
        let mean = series(r, body, |i| r.node_stats[i].mean_force_n_per_m);
        p = p
            .markers(&format!("{} max", body.as_str()), swap(max))
            .line(&format!("{} mean", body.as_str()), swap(mean));
    }
    p.to_svg()
}

fn swap(v: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    v.into_iter().map(|(a, b)| (b, a)).collect()
}

/// Distance from the borehole axis (mean and max over the cycle) against depth.
pub fn distance_plot(r: &RunResult) -> String {
    let mut p = LinePlot::new(
        &format!(
            "Distance from the borehole axis over one cycle, model {}",
            r.model.number()
        ),
        "Distance from borehole axis (mm)",
        "Measured depth at bottom of stroke (m)",
    )
    .invert_y();
    for body in [ContactBody::Coupling, ContactBody::Rod] {
        let max = series(r, body, |i| 1e3 * r.node_stats[i].max_distance_m);
        let mean = series(r, body, |i| 1e3 * r.node_stats[i].mean_distance_m);
        if max.is_empty() {
            continue;
        }
        p = p
            .line(&format!("{} max", body.as_str()), swap(max))
            .line(&format!("{} mean", body.as_str()), swap(mean));
    }
    p.to_svg()
}

/// Contact force and distance from the axis against depth at one snapshot.
pub fn snapshot_plot(r: &RunResult, s: &Snapshot) -> String {
    let mut p = LinePlot::new(
        &format!(
            "Contact force at t = {:.2} s, model {}",
            s.requested_time_s,
            r.model.number()
        ),
        "Contact force (N/m)",
        "Measured depth at bottom of stroke (m)",
    )
    .invert_y();
    let mut d = LinePlot::new(
        &format!(
            "Distance from the borehole axis at t = {:.2} s, model {}",
            s.requested_time_s,
            r.model.number()
        ),
        "Distance from borehole axis (mm)",
        "Measured depth at bottom of stroke (m)",
    )
    .invert_y();
    for body in [ContactBody::Coupling, ContactBody::Rod, ContactBody::Guide] {
        let v = series(r, body, |i| s.force_n_per_m[i]);
        if !v.is_empty() {
            p = p.markers(body.as_str(), swap(v));
            let dist = series(r, body, |i| 1e3 * s.distance_m[i]);
            d = d.markers(body.as_str(), swap(dist));
        }
    }
    stack(&[p.to_svg(), d.to_svg()])
}

/// Contact force and distance from the axis against time at one monitored node.
pub fn monitor_plot(r: &RunResult, m: &MonitorSeries) -> String {
    let pts: Vec<(f64, f64)> = m
        .time_s
        .iter()
        .zip(&m.force_n_per_m)
        .map(|(&t, &f)| (t, f))
        .collect();
    let dist: Vec<(f64, f64)> = m
        .time_s
        .iter()
        .zip(&m.distance_m)
        .map(|(&t, &d)| (t, 1e3 * d))
        .collect();
    let clearance = r.nodes[m.node].clearance * 1e3;
    let a = LinePlot::new(
        &format!(
            "{} node at {:.1} m, model {}: contact force",
            m.body.as_str(),
            m.x_m,
            r.model.number()
        ),
        "Time in cycle (s)",
        "Contact force (N/m)",
    )
    .line("contact force", pts)
    .to_svg();
    let b = LinePlot::new(
        &format!(
            "{} node at {:.1} m, model {}: distance from axis",
            m.body.as_str(),
            m.x_m,
            r.model.number()
        ),
        "Time in cycle (s)",
        "Distance from borehole axis (mm)",
    )
    .line("distance", dist)
    .hline(clearance, "clearance")
    .to_svg();
    stack(&[a, b])
}

/// Two SVGs one above the other in one document.
fn stack(parts: &[String]) -> String {
    let mut body = String::new();
    let mut y = 0.0;
    let mut width: f64 = 0.0;
    for p in parts {
        let (w, h) = svg_size(p);
        let _ = write!(body, "<g transform=\"translate(0,{y})\">{p}</g>");
        y += h;
        width = width.max(w);
    }
    format!("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width}\" height=\"{y}\" viewBox=\"0 0 {width} {y}\">{body}</svg>")
}

fn svg_size(svg: &str) -> (f64, f64) {
    let attr = |name: &str| -> f64 {
        svg.find(&format!("{name}=\""))
            .and_then(|i| {
                let rest = &svg[i + name.len() + 2..];
                rest.find('"').and_then(|j| rest[..j].parse::<f64>().ok())
            })
            .unwrap_or(420.0)
    };
    (attr("width"), attr("height"))
}

/// The depth-time map of the contact force (largest in each cell).
pub fn map_plot(r: &RunResult) -> String {
    let (times, xs, values) = r.contact_map.downsample(250, 300);
    Heatmap::new(
        &format!(
            "Contact force (largest in each cell), model {}",
            r.model.number()
        ),
        "Time in cycle (s)",
        "Measured depth at bottom of stroke (m)",
        "Contact force (N/m)",
        times,
        xs,
        values,
    )
    .invert_y()
    .to_svg()
}

/// Mean coupling contact force against depth, one line per model.
pub fn models_plot(results: &[RunResult]) -> String {
    let mut p = LinePlot::new(
        "Mean coupling contact force over one cycle, models 1-3",
        "Contact force (N/m)",
        "Measured depth at bottom of stroke (m)",
    )
    .invert_y();
    for r in results {
        let v = series(r, ContactBody::Coupling, |i| {
            r.node_stats[i].mean_force_n_per_m
        });
        p = p.line(&format!("model {}", r.model.number()), swap(v));
    }
    p.to_svg()
}
