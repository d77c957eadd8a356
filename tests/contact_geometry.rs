//! Contact geometry of the S1002 wheelset on 60E1 rails: symmetry, the
//! flange contact, rolling radii against the analytic profile, and a cone
//! wheelset whose Δr is known in closed form.

use railwear::contact::Side;
use railwear::contact::conicity::{KinematicWheelset, equivalent_conicity};
use railwear::contact::geometry::{ContactSearch, SearchParameters, Track, Wheelset};
use railwear::contact::table::ContactTable;
use railwear::profile::rail::RailHead;
use railwear::profile::s1002;

fn standard(inclination: f64) -> (Wheelset, Track) {
    let w = s1002::s1002();
    let r = RailHead::Uic60.inclined(Some(inclination)).unwrap();
    (
        Wheelset::symmetric(w, 1.360, 0.46),
        Track::symmetric(r, 1.435),
    )
}

/// A symmetric wheelset: Δr(0) = 0 and Δr(−y) = −Δr(y) to 1e-9 m; the
/// right wheel at −y mirrors the left wheel at +y.
#[test]
fn symmetric_wheelset_gives_odd_delta_r() {
    let (ws, tr) = standard(40.0);
    let table =
        ContactTable::build(&ws, &tr, -0.008, 0.008, 0.0005, SearchParameters::default()).unwrap();
    let rows = table.rows();
    let n = rows.len();
    assert!(rows[n / 2].y.abs() < 1e-12 && rows[n / 2].delta_r().abs() < 1e-9);
    for k in 0..n {
        let (p, m) = (&rows[k], &rows[n - 1 - k]);
        assert!(
            (p.delta_r() + m.delta_r()).abs() < 1e-9,
            "Δr({}) = {}, Δr({}) = {}",
            p.y,
            p.delta_r(),
            m.y,
            m.delta_r()
        );
        assert!((p.roll + m.roll).abs() < 1e-9);
        if p.y.abs() > 1e-9 {
            let (l, r) = (&p.left.primary, &m.right.primary);
            assert!(
                (l.y_wheel - r.y_wheel).abs() < 1e-7
                    && (l.rolling_radius - r.rolling_radius).abs() < 1e-9
            );
        }
    }
}

/// Rolling radii match the analytic S1002 definition at the contact points
/// (1 µm), and wheel and rail share their tangent there.
#[test]
fn rolling_radii_match_the_profile() {
    let (ws, tr) = standard(40.0);
    let search = ContactSearch::new(&ws, &tr, SearchParameters::default()).unwrap();
    for k in -20..=20 {
        let y = k as f64 * 5e-4;
        let c = search.solve(y).unwrap();
        for side in Side::BOTH {
            let p = c.side(side).primary;
            let expected = 0.46 + s1002::height_mm(p.y_wheel * 1e3) * 1e-3;
            assert!(
                (p.rolling_radius - expected).abs() < 1e-6,
                "y {y} {side:?}: r {} vs {}",
                p.rolling_radius,
                expected
            );
            // Common tangent: the rail's contact angle is the wheel's own
            // (from the analytic profile) turned by the roll, +φ on the left
            // and −φ on the mirrored right side.
            let h = 1e-4;
            let slope = (s1002::height_mm(p.y_wheel * 1e3 + h)
                - s1002::height_mm(p.y_wheel * 1e3 - h))
                / (2.0 * h);
            let wheel_angle = (-slope).atan();
            assert!(
                (p.contact_angle - (wheel_angle + side.sign() * c.roll)).abs() < 2e-4,
                "y {y} {side:?}: δ {} vs wheel {} + roll {}",
                p.contact_angle,
                wheel_angle,
                c.roll
            );
        }
        assert!((c.axle_height - 0.46).abs() < 0.02);
    }
}

/// S1002 on 60E1 1:40, gauge 1435 mm, back-to-back 1360 mm: the contact
/// moves onto the flange (contact angle above 60°) between 5 and 7 mm of
/// shift (the flangeway clearance is (1435 − 1360 − 2·32.5)/2 = 5 mm at
/// the gauge points), and stays on the tread (below 10°) up to 4 mm.
#[test]
fn flange_contact_starts_between_5_and_7_mm() {
    let (ws, tr) = standard(40.0);
    let table =
        ContactTable::build(&ws, &tr, 0.0, 0.010, 0.0001, SearchParameters::default()).unwrap();
    let onset = table
        .rows()
        .iter()
        .find(|r| r.left.primary.contact_angle > 60f64.to_radians())
        .expect("flange contact within 10 mm")
        .y;
    assert!(
        onset > 0.005 && onset < 0.007,
        "flange contact at {:.2} mm",
        onset * 1e3
    );
    for r in table.rows().iter().filter(|r| r.y <= 0.004) {
        assert!(
            r.left.primary.contact_angle < 10f64.to_radians()
                && r.right.primary.contact_angle < 10f64.to_radians()
        );
    }
    // The flange runs against the rail's R13 gauge corner: rail curvature 1/13 mm.
    let flange = table
        .rows()
        .iter()
        .find(|r| r.y > onset + 0.0005)
        .unwrap()
        .left
        .primary;
    assert!(
        (flange.curv_rail_lat - 1.0 / 0.013).abs() < 0.5,
        "{flange:?}"
    );
}

/// Cone wheels of taper 1:40 on 1:40-inclined rails touch at the crown
/// (rail y = 0) when centred, and Δr = 2γy up to the roll correction
/// γ·R_crown/e0 ≈ 1 %: the equivalent conicity is 0.025 within 3 %.
#[test]
fn cone_wheelset_has_its_taper_as_conicity() {
    let gamma = 1.0 / 40.0;
    let cone = railwear::profile::conical(gamma).unwrap();
    let (mut ws, tr) = standard(40.0);
    ws.left = cone.clone();
    ws.right = cone;
    let table =
        ContactTable::build(&ws, &tr, -0.004, 0.004, 0.0001, SearchParameters::default()).unwrap();
    let centre = &table.rows()[40];
    assert!(
        centre.left.primary.y_rail.abs() < 1e-4,
        "contact at rail y {}",
        centre.left.primary.y_rail
    );
    let c = equivalent_conicity(&table.delta_r(), 0.003, KinematicWheelset::default()).unwrap();
    assert!((c.conicity / gamma - 1.0).abs() < 0.03, "γe {}", c.conicity);
}

/// Wheels of unequal radius (left 0.1 mm larger, as with 920.2/920 mm
/// diameters) on the cone wheelset: Δr(y) ≈ 2γy + ΔR, so the wheelset
/// oscillates about y = −ΔR/(2γ) = −2 mm (within 0.1 mm) with the same
/// conicity (3 %).
#[test]
fn unequal_radii_shift_the_running_centre() {
    let gamma = 1.0 / 40.0;
    let cone = railwear::profile::conical(gamma).unwrap();
    let (_, tr) = standard(40.0);
    let ws = Wheelset {
        left: cone.clone(),
        right: cone,
        flange_back_spacing: 1.36,
        left_radius: 0.4601,
        right_radius: 0.46,
    };
    let table =
        ContactTable::build(&ws, &tr, -0.006, 0.002, 0.0001, SearchParameters::default()).unwrap();
    let c = equivalent_conicity(&table.delta_r(), 0.003, KinematicWheelset::default()).unwrap();
    assert!(
        (c.centre + 0.002).abs() < 1e-4,
        "centre {} mm",
        c.centre * 1e3
    );
    assert!((c.conicity / gamma - 1.0).abs() < 0.03, "γe {}", c.conicity);
}
