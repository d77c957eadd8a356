//! Hertz's normal contact against the exact m, n, r coefficients
//! (`../shared/reference/hertz_m_n_r_vs_theta.csv`, skipped where absent)
//! and the classical worked example embedded here.

mod reference;

use railwear::contact::hertz::{Elastic, contact_modulus, hertz};

/// For each θ (cos θ = (B − A)/(A + B)) the semi-axes and approach give
/// m, n, r: a = m·c, b = n·c with c = [3N/(4E*(A+B))]^(1/3), δ = r·[(3N/(4E*))²(A+B)]^(1/3).
/// The implementation is exact (elliptic integrals); it meets the table
/// (given to 5–6 digits) within 1e-4 relative, far inside the 0.5 % the
/// issue allows an approximation.
#[test]
fn m_n_r_table() {
    let Some(dir) = reference::reference_dir() else {
        return;
    };
    let text = std::fs::read_to_string(dir.join("hertz_m_n_r_vs_theta.csv")).unwrap();
    let (n, es) = (100e3, 1.2e11);
    let mut rows = 0;
    for r in reference::csv_rows(&text) {
        let v: Vec<f64> = r.iter().map(|f| f.parse().unwrap()).collect();
        let (ratio, m, nn, rr) = (v[1], v[2], v[3], v[4]);
        let a_coef = 1.0;
        let b_coef = ratio;
        let p = hertz(a_coef, b_coef, n, es).unwrap();
        let c = (3.0 * n / (4.0 * es * (a_coef + b_coef))).cbrt();
        let d = ((3.0 * n / (4.0 * es)).powi(2) * (a_coef + b_coef)).cbrt();
        assert!(
            (p.a / c / m - 1.0).abs() < 1e-4,
            "θ {}: m {} vs {m}",
            v[0],
            p.a / c
        );
        assert!(
            (p.b / c / nn - 1.0).abs() < 1e-4,
            "θ {}: n {} vs {nn}",
            v[0],
            p.b / c
        );
        assert!(
            (p.approach / d / rr - 1.0).abs() < 1e-4,
            "θ {}: r {} vs {rr}",
            v[0],
            p.approach / d
        );
        rows += 1;
    }
    assert!(rows >= 18);
}

/// The classical table's entry θ = 30°: m = 2.731, n = 0.493 (e.g.
/// Timoshenko & Goodier), to its three digits; and A > B swaps the axes.
#[test]
fn classical_entry_and_axis_swap() {
    let ratio = (1.0 + 30f64.to_radians().cos()) / (1.0 - 30f64.to_radians().cos());
    let p = hertz(1.0, ratio, 1e4, 1e11).unwrap();
    let c = (3.0 * 1e4 / (4.0 * 1e11 * (1.0 + ratio))).cbrt();
    assert!((p.a / c - 2.731).abs() < 5e-4 && (p.b / c - 0.493).abs() < 5e-4);
    let q = hertz(ratio, 1.0, 1e4, 1e11).unwrap();
    assert!((q.a - p.b).abs() < 1e-15 && (q.b - p.a).abs() < 1e-15);
}

/// Worked example (reference file's header): a 460 mm wheel on the R300
/// rail crown, 100 kN, steel E = 210 GPa, ν = 0.3: a = 7.162 mm,
/// b = 5.387 mm, p0 = 1238 MPa, to the 4 digits given.
#[test]
fn wheel_on_rail_crown() {
    let es = contact_modulus(Elastic::STEEL, Elastic::STEEL);
    let p = hertz(0.5 / 0.46, 0.5 / 0.3, 100e3, es).unwrap();
    assert!((p.a * 1e3 - 7.162).abs() < 2e-3, "a {}", p.a * 1e3);
    assert!((p.b * 1e3 - 5.387).abs() < 2e-3, "b {}", p.b * 1e3);
    assert!((p.p0 / 1e6 - 1238.0).abs() < 1.0, "p0 {}", p.p0 / 1e6);
}
