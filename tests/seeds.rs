//! Curving passes against the seed papers' published results, each with
//! a band and the seed named. The vehicles are the built-in files; where
//! a file assumes a value the paper does not give, it says so.

use railwear::contact::Side;
use railwear::contact::friction::Friction;
use railwear::contact::geometry::Track;
use railwear::pass::{PassParameters, PassSetup};
use railwear::profile::rail::RailHead;
use railwear::track::{Direction, Layout};
use railwear::vehicle::Vehicle;

fn track() -> Track {
    Track::symmetric(RailHead::Uic60.inclined(Some(40.0)).unwrap(), 1.435)
}

/// The outer wheel of the leading wheelset, curving right (outer = left):
/// its arc wear number [J/m] (with spin), its flange wear number [J/m],
/// and its arc wear number without the spin term, as seeds 001 and 004 define it.
fn outer_leading(
    vehicle: &str,
    layout: &Layout,
    speed_kmh: f64,
    friction: Friction,
) -> (f64, f64, f64) {
    let v = Vehicle::built_in(vehicle).unwrap();
    let setup = PassSetup::new(&v, layout, &track()).unwrap();
    let s = setup
        .run(&PassParameters::new(speed_kmh / 3.6, friction))
        .unwrap()
        .summary();
    assert!(!s.derailment, "{vehicle}: {:?}", s.derailment_reason);
    let w = s
        .wheels
        .iter()
        .find(|w| w.wheelset == 1 && w.side == Side::Left.name())
        .unwrap();
    (
        w.arc_wear_number_j_per_m.unwrap(),
        w.flange_wear_number_j_per_m,
        w.arc_wear_number_without_spin_j_per_m.unwrap(),
    )
}

/// Seed 004, Table 2: the loaded Y25 wagon with swing bolsters at
/// R 150 m (150 mm cant), 15 m/s, μ 0.4, wears the outer leading wheel at
/// 353 J/m (band 150–700); without swing bolster (primary stiffened) it
/// wears more (474 J/m), and empty wagons less than loaded ones (184, 254 J/m).
/// The wear number is the paper's, Tx γx + Ty γy, without spin.
#[test]
fn seed004_y25_wear_numbers() {
    let layout = Layout::curve(150.0, 0.15, 100.0, 50.0, 50.0, Direction::Right).unwrap();
    let mu = Friction::constant(0.4).unwrap();
    let wn = |v: &str| outer_leading(v, &layout, 54.0, mu).2;
    let (sb_loaded, sb_empty) = (
        wn("y25-swing-bolster-loaded"),
        wn("y25-swing-bolster-empty"),
    );
    let (nsb_loaded, nsb_empty) = (
        wn("y25-no-swing-bolster-loaded"),
        wn("y25-no-swing-bolster-empty"),
    );
    assert!(
        (150.0..=700.0).contains(&sb_loaded),
        "swing bolster, loaded: {sb_loaded:.0} J/m"
    );
    assert!(
        nsb_loaded > sb_loaded && nsb_empty > sb_empty,
        "no swing bolster {nsb_loaded:.0}/{nsb_empty:.0} vs {sb_loaded:.0}/{sb_empty:.0}"
    );
    assert!(sb_empty < sb_loaded && nsb_empty < nsb_loaded);
}

/// Seed 000: a friction modifier on the flange / gauge-face contact,
/// μ 0.25 → 0.05, cuts the flange wheel's wear number in a small-radius
/// curve 3.5–4.5× (test band 2.5–6×): the four-axle Y25 wagon, loaded, in
/// R 150 m with 100 mm cant at 30 km/h.
#[test]
fn seed000_flange_friction_modifier() {
    let layout = Layout::curve(150.0, 0.1, 100.0, 30.0, 20.0, Direction::Right).unwrap();
    let dry = outer_leading(
        "y25-swing-bolster-loaded",
        &layout,
        30.0,
        Friction::constant(0.25).unwrap(),
    )
    .0;
    let modified = outer_leading(
        "y25-swing-bolster-loaded",
        &layout,
        30.0,
        Friction::new(0.25, 0.05).unwrap(),
    )
    .0;
    let ratio = dry / modified;
    assert!(
        (2.5..=6.0).contains(&ratio),
        "dry {dry:.0} J/m, modified {modified:.0} J/m: {ratio:.2}×"
    );
}

/// Seed 003: the smaller the curve radius, the more flange wear — R 50 m
/// above R 100 m above R 200 m (the loaded Y25 wagon at 20 km/h, no cant).
#[test]
fn seed003_smaller_radius_more_flange_wear() {
    let wear = |r: f64| {
        let layout = Layout::curve(r, 0.0, 60.0, 20.0, 20.0, Direction::Right).unwrap();
        outer_leading(
            "y25-swing-bolster-loaded",
            &layout,
            20.0,
            Friction::constant(0.4).unwrap(),
        )
        .1
    };
    let (w50, w100, w200) = (wear(50.0), wear(100.0), wear(200.0));
    assert!(
        w50 > w100 && w100 > w200,
        "R50 {w50:.0}, R100 {w100:.0}, R200 {w200:.0} J/m"
    );
}

/// Seed 001 (self-lubricating flange coating, μ 0.4 tread / 0.1 flange,
/// eq. 11) on its S-curves (Table 2) with the laden two-axle wagon
/// (Table 1). Scenario 1, R 150 m at 30 km/h: the leading wheelset's
/// flange wear number falls at least 3× (paper: wheel wear up to ~10×
/// lower). Here the tread's saturated lateral creep at the rigid 5.2 m
/// wheelbase's 20 mrad angle of attack is untouched by the coating, so the
/// wheels' total falls only ~1.6×; that gap to the paper is open.
/// Scenario 2, R 1200 m at 80 km/h: the coating lowers the wear numbers too.
#[test]
fn seed001_flange_coating() {
    let v = Vehicle::built_in("two-axle-wagon").unwrap();
    let run = |file: &str, kmh: f64, friction: Friction| {
        let text = std::fs::read_to_string(format!(
            "{}/datasets/tracks/{file}",
            env!("CARGO_MANIFEST_DIR")
        ))
        .unwrap();
        let layout = Layout::from_toml(&text, file).unwrap();
        let setup = PassSetup::new(&v, &layout, &track()).unwrap();
        setup
            .run(&PassParameters::new(kmh / 3.6, friction))
            .unwrap()
            .summary()
    };
    let (dry, coated) = (
        Friction::constant(0.4).unwrap(),
        Friction::new(0.4, 0.1).unwrap(),
    );
    let leading = |s: &railwear::pass::results::PassSummary,
                   f: fn(&railwear::pass::results::WheelReport) -> f64|
     -> f64 { s.wheels.iter().filter(|w| w.wheelset == 1).map(f).sum() };
    let (a, b) = (
        run("seed001_scenario1.toml", 30.0, dry),
        run("seed001_scenario1.toml", 30.0, coated),
    );
    let ratio = leading(&a, |w| w.flange_wear_number_j_per_m)
        / leading(&b, |w| w.flange_wear_number_j_per_m);
    assert!(
        ratio >= 3.0,
        "scenario 1 flange wear falls only {ratio:.2}×"
    );
    let (a, b) = (
        run("seed001_scenario2.toml", 80.0, dry),
        run("seed001_scenario2.toml", 80.0, coated),
    );
    assert!(leading(&b, |w| w.wear_number_j_per_m) < leading(&a, |w| w.wear_number_j_per_m));
}

/// Seed 000: continuously welded instead of jointed track in a small-radius
/// curve cuts the lateral loads by 15–56 % (its joints: dips 8 mm deep over
/// 3 m vertically and 4 mm over 6 m laterally, eq. 13). The loaded Y25
/// wagon in R 250 m with 80 mm cant at 60 km/h: the outer leading wheel's
/// largest lateral force falls within that band.
#[test]
fn seed000_jointless_track_lowers_lateral_loads() {
    let v = Vehicle::built_in("y25-swing-bolster-loaded").unwrap();
    let layout = Layout::curve(250.0, 0.08, 150.0, 30.0, 20.0, Direction::Right).unwrap();
    let setup = PassSetup::new(&v, &layout, &track()).unwrap();
    let mut p = PassParameters::new(60.0 / 3.6, Friction::constant(0.4).unwrap());
    let y_max = |p: &PassParameters| setup.run(p).unwrap().summary().wheels[0].y_max_kn;
    let welded = y_max(&p);
    p.joints = Some(railwear::track::JointDips::seed000(0.008, 0.004).unwrap());
    let jointed = y_max(&p);
    let cut = 1.0 - welded / jointed;
    assert!(
        (0.15..=0.56).contains(&cut),
        "welded {welded:.1} kN vs jointed {jointed:.1} kN: {:.0} % lower",
        cut * 100.0
    );
}
