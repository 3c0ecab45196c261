//! Timing of one run: `cargo run -p rodwear-sim --release --example timing -- WELL MODEL CYCLES`.
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let path = args
        .get(1)
        .map(String::as_str)
        .unwrap_or("wells/paper-example");
    let model = args.get(2).and_then(|m| m.parse::<i64>().ok()).unwrap_or(1);
    let cycles = args.get(3).and_then(|m| m.parse::<u32>().ok()).unwrap_or(1);
    let well = match rodwear_well::load_well(std::path::Path::new(path)) {
        Ok(w) => w,
        Err(e) => {
            eprintln!("{e}");
            return;
        }
    };
    debug_mesh(&well);
    let opts = rodwear_sim::SimOptions {
        model: rodwear_sim::TransverseModel::from_number(model),
        cycles,
        ..Default::default()
    };
    let t0 = std::time::Instant::now();
    let mut last = "";
    let r = rodwear_sim::run(&well, &opts, &mut |p| {
        if p.phase != last {
            eprintln!("{:.2} s: {}", t0.elapsed().as_secs_f64(), p.phase);
            last = p.phase;
        }
    });
    match r {
        Ok(r) => println!(
            "{} model {model}: {} nodes dt {:.3e} s; mean {:.3} max {:.1} N/m at {:.1} m t {:.3} s; impacts {}; transverse {:.2} s, total {:.2} s",
            well.name,
            r.nodes.len(),
            r.time_step_s,
            r.cycle_table.mean_force_n_per_m,
            r.cycle_table.max_force_n_per_m,
            r.cycle_table.max_x_m,
            r.cycle_table.max_time_s,
            r.impacts,
            r.transverse_seconds,
            t0.elapsed().as_secs_f64()
        ),
        Err(e) => eprintln!("error: {e}"),
    }
}

#[allow(dead_code)]
fn debug_mesh(well: &rodwear_well::Well) {
    let mesh = rodwear_transverse::Mesh::build(
        &well.rods,
        &well.guides,
        well.tubing.inner_diameter,
        well.fluid.density,
        well.transverse.node_spacing,
    )
    .expect("mesh");
    let h = mesh.intervals();
    let hmin = h.iter().copied().fold(f64::INFINITY, f64::min);
    let hmax = h.iter().copied().fold(0.0, f64::max);
    eprintln!("nodes {} hmin {hmin} hmax {hmax}", mesh.len());
}
