//! Fingerprints keep their values across implementations of SHA-256: a batch written by an
//! earlier build of the same run-folder layout still resumes (its runs are reused, not
//! recomputed). Folders of an older layout are recomputed: see `framework.rs`.
#![allow(clippy::unwrap_used)]

use std::path::Path;

use rodwear_batch::exec::fingerprint;
use rodwear_batch::hash::sha256_hex;
use rodwear_batch::Manifest;

fn repo() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

/// The FIPS 180-4 one-block example.
#[test]
fn known_sha256_vector() {
    assert_eq!(
        sha256_hex(b"abc"),
        "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
    );
}

/// `tests/data/paper-example-inputs.txt` is the `inputs.txt` of run 1 (`pe`) of
/// `rodwear batch batches/field.csv` written by rodwear 0.1.0 before `sha2` replaced the
/// hand-written SHA-256; the hash is that run's `run.json` `inputs_sha256`. (A new program
/// version changes every run's fingerprint on purpose: then this value changes too.)
#[test]
fn an_existing_runs_fingerprint_is_unchanged() {
    let inputs = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/paper-example-inputs.txt"),
    )
    .unwrap();
    let manifest = Manifest::load(&repo().join("batches/field.csv")).unwrap();
    let pe = &manifest.runs[0];
    assert_eq!(pe.id, "pe");
    assert_eq!(
        fingerprint(pe, &inputs),
        "6add33999224546fa05528a1996a064f7600018fe3d3109644e660ce3144ae28"
    );
}

/// batch.json's `manifest_fingerprint` of `batches/field.csv`, as written before the change.
#[test]
fn an_existing_manifests_fingerprint_is_unchanged() {
    let manifest = Manifest::load(&repo().join("batches/field.csv")).unwrap();
    assert_eq!(
        manifest.fingerprint, "d3915f90b7f6ae3978552922f9495c821116f2251ac503d58eab08425a334295",
        "batches/field.csv or the manifest fingerprint changed"
    );
}
