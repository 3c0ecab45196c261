//! SHA-256 fingerprints of a run's resolved inputs and of a manifest.
//!
//! A fingerprint decides whether a finished run can be reused on a re-run, so it must be stable
//! across platforms, thread counts and program runs: Rust's `DefaultHasher` is not (it is
//! randomly seeded). The digest is the `sha2` crate's SHA-256 (maintained, audited, and
//! faster than the hand-written one it replaced); this module only fixes how fields are fed
//! to it ([`Sha256::field`]) and how the digest is written (64 lowercase hex digits), which is
//! what the fingerprints stored in `run.json` and `batch.json` depend on.

use sha2::Digest;

/// Incremental SHA-256.
#[derive(Clone, Default)]
pub struct Sha256 {
    inner: sha2::Sha256,
}

impl Sha256 {
    pub fn new() -> Self {
        Sha256::default()
    }

    /// Feed bytes.
    pub fn update(&mut self, data: &[u8]) {
        self.inner.update(data);
    }

    /// Feed a string field, prefixed by its length (8 bytes, little-endian), so that
    /// ("ab","c") and ("a","bc") differ.
    pub fn field(&mut self, s: &str) {
        self.update(&(s.len() as u64).to_le_bytes());
        self.update(s.as_bytes());
    }

    /// The digest as 64 lowercase hex digits.
    pub fn hex(self) -> String {
        use std::fmt::Write;
        let digest = self.inner.finalize();
        let mut out = String::with_capacity(64);
        for b in digest {
            let _ = write!(out, "{b:02x}");
        }
        out
    }
}

/// SHA-256 of a byte string, as hex.
pub fn sha256_hex(data: &[u8]) -> String {
    let mut h = Sha256::new();
    h.update(data);
    h.hex()
}

#[cfg(test)]
mod tests {
    use super::*;

    // FIPS 180-4 / NIST CSRC example vectors.
    #[test]
    fn nist_vectors() {
        assert_eq!(
            sha256_hex(b""),
            "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855"
        );
        assert_eq!(
            sha256_hex(b"abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
        assert_eq!(
            sha256_hex(b"abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1"
        );
        let million_a = vec![b'a'; 1_000_000];
        assert_eq!(
            sha256_hex(&million_a),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0"
        );
    }

    #[test]
    fn incremental_equals_one_shot() {
        let data: Vec<u8> = (0..1000u32).map(|i| (i * 7 + 3) as u8).collect();
        for split in [0, 1, 55, 56, 63, 64, 65, 127, 500, 1000] {
            let mut h = Sha256::new();
            h.update(&data[..split]);
            h.update(&data[split..]);
            assert_eq!(h.hex(), sha256_hex(&data), "split at {split}");
        }
    }

    /// Fields are length-prefixed: the digest of two fields is that of the bytes
    /// `len(a) as u64 LE ‖ a ‖ len(b) as u64 LE ‖ b` (what the stored fingerprints hash).
    #[test]
    fn fields_are_length_prefixed() {
        let mut h = Sha256::new();
        h.field("ab");
        h.field("c");
        let mut bytes = Vec::new();
        bytes.extend_from_slice(&2u64.to_le_bytes());
        bytes.extend_from_slice(b"ab");
        bytes.extend_from_slice(&1u64.to_le_bytes());
        bytes.extend_from_slice(b"c");
        assert_eq!(h.hex(), sha256_hex(&bytes));
        let mut other = Sha256::new();
        other.field("a");
        other.field("bc");
        assert_ne!(other.hex(), sha256_hex(&bytes));
    }
}
