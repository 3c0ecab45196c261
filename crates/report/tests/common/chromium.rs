//! Headless Chromium screenshots of an HTML file, and a PNG blankness check.
//!
//! Used by crates/report/tests/chromium.rs and crates/cli/tests/report_cli.rs (via #[path]).
//! When `CI=true` a missing Chromium is a failure (.ci/run installs Debian's `chromium`);
//! elsewhere the caller skips with a message written straight to stderr (not captured).

#![allow(dead_code)]

use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// The Chromium binary: `$RODWEAR_CHROMIUM`, else the first of chromium, chromium-browser,
/// google-chrome on PATH.
pub fn find() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("RODWEAR_CHROMIUM") {
        return Some(PathBuf::from(p));
    }
    let path = std::env::var_os("PATH")?;
    for dir in std::env::split_paths(&path) {
        for name in ["chromium", "chromium-browser", "google-chrome"] {
            let p = dir.join(name);
            if p.is_file() {
                return Some(p);
            }
        }
    }
    None
}

/// Chromium, or None after telling the user the test is skipped. Panics when CI=true.
pub fn require(test: &str) -> Option<PathBuf> {
    match find() {
        Some(p) => Some(p),
        None => {
            let ci = std::env::var("CI").is_ok_and(|v| v == "true");
            assert!(
                !ci,
                "{test}: CI=true but no chromium on PATH (.ci/run installs Debian's chromium)"
            );
            let _ = writeln!(
                std::io::stderr(),
                "SKIPPED {test}: no chromium on PATH (apt-get install chromium, or set RODWEAR_CHROMIUM); mandatory when CI=true"
            );
            None
        }
    }
}

/// Screenshot `html` (a file) into `png` at 1200 x 3000; returns Chromium's stderr.
pub fn screenshot(chromium: &Path, html: &Path, png: &Path) -> String {
    let profile = tempfile::tempdir().unwrap();
    let url = format!("file://{}", html.canonicalize().unwrap().display());
    let mut child = Command::new(chromium)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--enable-logging=stderr",
            "--v=0",
        ])
        .arg(format!("--user-data-dir={}", profile.path().display()))
        .arg(format!("--screenshot={}", png.display()))
        .arg("--window-size=1200,3000")
        .arg(&url)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    loop {
        if child.try_wait().unwrap().is_some() {
            break;
        }
        if start.elapsed() > Duration::from_secs(90) {
            let _ = child.kill();
            panic!("chromium did not finish within 90 s");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    let out = child.wait_with_output().unwrap();
    assert!(
        out.status.success(),
        "chromium failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// (width, height, share of pixels that are not near-white, share that are dark).
pub fn ink(png_path: &Path) -> (u32, u32, f64, f64) {
    let decoder = png::Decoder::new(std::fs::File::open(png_path).unwrap());
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    let channels = info.color_type.samples();
    assert_eq!(info.bit_depth, png::BitDepth::Eight);
    let bytes = &buf[..info.buffer_size()];
    let (mut inked, mut dark, mut total) = (0u64, 0u64, 0u64);
    for px in bytes.chunks(channels) {
        let rgb = &px[..3.min(channels)];
        let min = *rgb.iter().min().unwrap();
        let max = *rgb.iter().max().unwrap();
        total += 1;
        if min < 235 {
            inked += 1;
        }
        if max < 100 {
            dark += 1;
        }
    }
    (
        info.width,
        info.height,
        inked as f64 / total as f64,
        dark as f64 / total as f64,
    )
}

/// Problems Chromium logged while loading the page (console errors, failed loads).
pub fn page_errors(log: &str) -> Vec<String> {
    log.lines()
        .filter(|l| {
            (l.contains("CONSOLE") && (l.contains("Error") || l.contains("Uncaught")))
                || l.contains("net::ERR_")
                || l.contains("Failed to load resource")
        })
        .map(str::to_string)
        .collect()
}
