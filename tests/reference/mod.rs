//! Shared helpers of the integration tests.

use std::path::PathBuf;

/// The project's reference-data folder beside the checkout
/// (`../shared/reference`), or `None` with a printed reason where it is absent.
pub fn reference_dir() -> Option<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/reference");
    if dir.is_dir() {
        Some(dir)
    } else {
        println!(
            "skipped: reference data folder {} is absent (it ships beside the checkout, not with the crate)",
            dir.display()
        );
        None
    }
}

/// Data lines of a reference CSV (comments and the header dropped), split on commas.
pub fn csv_rows(text: &str) -> Vec<Vec<String>> {
    text.lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'))
        .skip(1)
        .map(|l| l.split(',').map(|f| f.trim().to_string()).collect())
        .collect()
}
