//! Statistics between the models of one well (the seed's "standard deviation of the
//! difference with model 1").

use rodwear_transverse::stats::std_of_difference;
use rodwear_well::{ContactBody, TransverseModel};

use crate::result::{ModelComparison, ModelDifference, RunResult};

/// Statistics of each result against the model-1 result among `results` (the seed's
/// "standard deviation of the difference with model 1"). Results must come from the same
/// well and options. Without a model-1 result, the first result is the reference.
pub fn compare(results: &[RunResult]) -> ModelComparison {
    let Some(reference) = results
        .iter()
        .find(|r| r.model == TransverseModel::One)
        .or(results.first())
    else {
        return ModelComparison {
            differences: Vec::new(),
        };
    };
    let mut differences = Vec::new();
    for r in results {
        if std::ptr::eq(r, reference) {
            continue;
        }
        let cycle_std = std_of_difference(
            &r.contact_map.force_n_per_m,
            &reference.contact_map.force_n_per_m,
        );
        let mut snapshot_std = Vec::new();
        let mut state_diff = Vec::new();
        for (sa, sb) in r.snapshots.iter().zip(&reference.snapshots) {
            for body in [ContactBody::Coupling, ContactBody::Rod, ContactBody::Guide] {
                let idx = rodwear_transverse::mesh::nodes_of_body(&r.nodes, body);
                if idx.is_empty() {
                    continue;
                }
                let a: Vec<f64> = idx.iter().map(|&i| sa.force_n_per_m[i]).collect();
                let b: Vec<f64> = idx.iter().map(|&i| sb.force_n_per_m[i]).collect();
                snapshot_std.push((
                    sa.requested_time_s,
                    body.as_str().to_string(),
                    std_of_difference(&a, &b),
                ));
            }
            let couplings = r
                .nodes
                .iter()
                .enumerate()
                .filter(|(i, p)| {
                    p.body == ContactBody::Coupling && sa.in_contact[*i] != sb.in_contact[*i]
                })
                .count();
            let rods_a = rods_in_contact(&r.nodes, &sa.in_contact);
            let rods_b = rods_in_contact(&reference.nodes, &sb.in_contact);
            let rods = rods_a.iter().zip(&rods_b).filter(|(x, y)| x != y).count();
            state_diff.push((sa.requested_time_s, couplings, rods));
        }
        let nx = r.contact_map.x_m.len();
        let nt = r
            .contact_map
            .times_s
            .len()
            .min(reference.contact_map.times_s.len());
        let monitor_std = r
            .monitors
            .iter()
            .map(|m| {
                let a: Vec<f64> = (0..nt)
                    .map(|k| r.contact_map.force_n_per_m[k * nx + m.node] as f64)
                    .collect();
                let b: Vec<f64> = (0..nt)
                    .map(|k| reference.contact_map.force_n_per_m[k * nx + m.node] as f64)
                    .collect();
                (m.x_m, std_of_difference(&a, &b))
            })
            .collect();
        differences.push(ModelDifference {
            model: r.model.number(),
            cycle_std_n_per_m: cycle_std,
            snapshot_std,
            monitor_std,
            snapshot_state_differences: state_diff,
        });
    }
    ModelComparison { differences }
}

fn rods_in_contact(nodes: &[rodwear_transverse::TransverseNode], contact: &[bool]) -> Vec<bool> {
    let rods = nodes.iter().map(|p| p.rod).max().unwrap_or(0);
    let mut out = vec![false; rods + 1];
    for (p, &c) in nodes.iter().zip(contact) {
        if c && p.body == ContactBody::Rod {
            out[p.rod] = true;
        }
    }
    out
}
