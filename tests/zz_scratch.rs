use railwear::contact::friction::Friction;
use railwear::contact::geometry::Track;
use railwear::pass::results::PassSummary;
use railwear::pass::{PassParameters, PassSetup};
use railwear::profile::rail::RailHead;
use railwear::track::{FraClass, Layout};
use railwear::vehicle::Vehicle;
#[test]
fn scratch() {
    let track = Track::symmetric(RailHead::Uic60.inclined(Some(40.0)).unwrap(), 1.435);
    let text = std::fs::read_to_string("datasets/tracks/seed001_scenario1.toml").unwrap();
    let layout = Layout::from_toml(&text, "s1").unwrap();
    for (label, kx, shift, irr) in [("base", 12e6, false, false), ("shift switch", 12e6, true, false), ("irregular", 12e6, false, true), ("shift+irr", 12e6, true, true), ("soft kx 1.2e6", 1.2e6, false, false), ("soft+shift", 1.2e6, true, false)] {
        let mut v = Vehicle::built_in("two-axle-wagon").unwrap();
        for c in v.connections.iter_mut() { c.k_yaw *= kx / 12e6; }
        let mut setup = PassSetup::new(&v, &layout, &track).unwrap();
        if irr { setup = setup.with_irregularities(FraClass::from_name("medium").unwrap(), 1).unwrap(); }
        let run = |f: Friction| -> PassSummary { let f = if shift { f.switched_by_shift() } else { f }; setup.run(&PassParameters::new(30.0/3.6, f)).unwrap().summary() };
        let (a, b) = (run(Friction::constant(0.4).unwrap()), run(Friction::new(0.4, 0.1).unwrap()));
        let lead = |s: &PassSummary, f: fn(&railwear::pass::results::WheelReport) -> f64| -> f64 { s.wheels.iter().filter(|w| w.wheelset == 1).map(f).sum() };
        let tot = lead(&a, |w| w.wear_number_j_per_m) / lead(&b, |w| w.wear_number_j_per_m);
        let fl = lead(&a, |w| w.flange_wear_number_j_per_m) / lead(&b, |w| w.flange_wear_number_j_per_m);
        let nospin = lead(&a, |w| w.arc_wear_number_without_spin_j_per_m.unwrap()) / lead(&b, |w| w.arc_wear_number_without_spin_j_per_m.unwrap());
        let withspin_arc = lead(&a, |w| w.arc_wear_number_j_per_m.unwrap()) / lead(&b, |w| w.arc_wear_number_j_per_m.unwrap());
        let all = a.wheels.iter().map(|w| w.wear_number_j_per_m).sum::<f64>() / b.wheels.iter().map(|w| w.wear_number_j_per_m).sum::<f64>();
        let tread = (lead(&a, |w| w.wear_number_j_per_m) - lead(&a, |w| w.flange_wear_number_j_per_m)) / (lead(&b, |w| w.wear_number_j_per_m) - lead(&b, |w| w.flange_wear_number_j_per_m));
        println!("{label}: leading total {tot:.2}×, flange {fl:.2}×, tread {tread:.2}×, arc no-spin {nospin:.2}×, arc with spin {withspin_arc:.2}×, whole wagon {all:.2}×; dry lead {:.0} J/m (flange {:.0}), attack {:.1} mrad",
            lead(&a, |w| w.wear_number_j_per_m), lead(&a, |w| w.flange_wear_number_j_per_m), a.axles[0].attack_angle_max_mrad);
    }
}
