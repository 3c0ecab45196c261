//! The example manifests in batches/ parse, name wells that exist, and use only keys the
//! well parser knows (each key tried on the first run that sets it).
#![allow(clippy::unwrap_used)]

use std::path::Path;

use rodwear_batch::{Manifest, Runner, SimRunner};

#[test]
fn example_manifests_are_valid() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../batches");
    let mut n = 0;
    for e in std::fs::read_dir(&dir).unwrap() {
        let p = e.unwrap().path();
        let ext = p.extension().and_then(|x| x.to_str()).unwrap_or("");
        if ext != "toml" && ext != "csv" {
            continue;
        }
        let m = Manifest::load(&p).unwrap_or_else(|e| panic!("{e}"));
        for r in &m.runs {
            assert!(r.well.exists(), "{}: {}", p.display(), r.well.display());
        }
        SimRunner::new().check(&m).unwrap_or_else(|e| panic!("{e}"));
        // Every run resolves through the well parser (cheap: no simulation).
        for r in &m.runs {
            if let Err(e) = SimRunner::new().prepare(r) {
                panic!("{}: run {}: {e}", p.display(), r.id);
            }
        }
        n += 1;
    }
    assert!(n >= 3, "{n} manifests");
}
