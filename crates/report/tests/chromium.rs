//! The report opens in headless Chromium without errors and is not blank.

#![allow(clippy::unwrap_used)]

mod common;

use common::chromium;

#[test]
fn mock_report_renders_in_headless_chromium() {
    let Some(browser) = chromium::require("mock_report_renders_in_headless_chromium") else {
        return;
    };
    let input = common::mock_input(true);
    let files = rodwear_report::build(&input).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let html = dir.path().join("report.html");
    let bytes = &files
        .files
        .iter()
        .find(|(n, _)| n == "report.html")
        .unwrap()
        .1;
    std::fs::write(&html, bytes).unwrap();
    let png = dir.path().join("shot.png");
    let log = chromium::screenshot(&browser, &html, &png);
    let errors = chromium::page_errors(&log);
    assert!(errors.is_empty(), "page errors: {errors:?}");
    let (w, h, inked, dark) = chromium::ink(&png);
    assert_eq!((w, h), (1200, 3000));
    // A blank page is all white; the report's first 3000 px hold text, tables and four plots.
    assert!(
        inked > 0.02,
        "only {:.2} % of pixels are not white",
        100.0 * inked
    );
    assert!(
        dark > 0.002,
        "only {:.3} % of pixels are dark (text)",
        100.0 * dark
    );
}

#[test]
fn a_blank_page_is_detected_as_blank() {
    // The check itself must be able to fail: an empty page gives no ink.
    let Some(browser) = chromium::require("a_blank_page_is_detected_as_blank") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let html = dir.path().join("blank.html");
    std::fs::write(&html, "<!DOCTYPE html><html><body></body></html>").unwrap();
    let png = dir.path().join("blank.png");
    chromium::screenshot(&browser, &html, &png);
    let (_, _, inked, dark) = chromium::ink(&png);
    assert!(inked < 1e-4 && dark < 1e-4, "blank page: {inked} {dark}");
}
