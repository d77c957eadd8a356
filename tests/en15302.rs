//! EN 15302 Annex E benchmark: the equivalent conicity computed from the
//! standard's nine reference Δr functions must lie inside the reference
//! tolerance band (Annex F: ref ± min(0.05, 0.5·ref)) at every tabulated
//! amplitude where the oscillation stays inside the tabulated Δr (±6.8 mm;
//! the benchmark's larger amplitudes need Δr beyond its own tables).
//! Reads `../shared/reference/` and skips where it is absent.

mod reference;

use railwear::contact::conicity::{KinematicWheelset, equivalent_conicity};
use std::collections::BTreeMap;

#[test]
fn annex_e_reference_cases() {
    let Some(dir) = reference::reference_dir() else {
        return;
    };
    let dr_text = std::fs::read_to_string(dir.join("en15302_annexE_delta_r.csv")).unwrap();
    let ref_text =
        std::fs::read_to_string(dir.join("en15302_annexE_reference_conicity.csv")).unwrap();
    let mut functions: BTreeMap<String, Vec<(f64, f64)>> = BTreeMap::new();
    for r in reference::csv_rows(&dr_text) {
        functions.entry(r[0].clone()).or_default().push((
            r[1].parse::<f64>().unwrap() * 1e-3,
            r[2].parse::<f64>().unwrap() * 1e-3,
        ));
    }
    let mut checked = 0;
    let mut skipped = 0;
    let mut worst: f64 = 0.0;
    for r in reference::csv_rows(&ref_text) {
        let case = &r[0];
        let amp: f64 = r[1].parse().unwrap();
        let (reference, upper, lower): (f64, f64, f64) = (
            r[2].parse().unwrap(),
            r[3].parse().unwrap(),
            r[4].parse().unwrap(),
        );
        let dr = &functions[case];
        let Ok(c) = equivalent_conicity(dr, amp * 1e-3, KinematicWheelset::default()) else {
            // The tabulated Δr ends near ±7 mm; larger oscillations need data the benchmark does not give.
            assert!(
                amp > 5.0,
                "{case} at {amp} mm should lie inside the tabulated Δr"
            );
            skipped += 1;
            continue;
        };
        assert!(
            c.conicity <= upper + 1e-9 && c.conicity >= lower - 1e-9,
            "{case} at {amp} mm: γe {:.4} outside [{lower}, {upper}] (reference {reference})",
            c.conicity
        );
        worst = worst.max((c.conicity - reference).abs());
        checked += 1;
    }
    println!(
        "{checked} Annex E points inside the tolerance band ({skipped} beyond the tabulated Δr); largest |γe − ref| = {worst:.4}"
    );
    // Beyond the standard's band: the references are rounded to 0.001 and
    // this integration meets them within 0.0062 (E5, 1.5 mm); 0.008 guards it.
    assert!(worst < 0.008, "largest deviation {worst:.4}");
    assert!(checked > 450, "only {checked} points checked");
}
