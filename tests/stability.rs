//! Linear stability (`railwear::stability`) against theory and the time
//! domain: Klingel's kinematic wavelength of a free wheelset (traction-forces-contact),
//! the critical speed falling as conicity rises,
//! and the quasi-linear critical speed of a suspended wheelset against
//! the limit cycles of the nonlinear pass model.

use railwear::contact::friction::Friction;
use railwear::contact::geometry::{Track, Wheelset};
use railwear::pass::{PassContact, PassParameters, PassSetup, WearWindow};
use railwear::profile::rail::RailHead;
use railwear::stability::{LinearContact, LinearVehicle, klingel_wavelength};
use railwear::track::Layout;
use railwear::vehicle::Vehicle;

/// A cone wheelset's contact: conicity λ, equal longitudinal and lateral
/// creep coefficients of a 10 t wheelset and no gravitational or spin
/// terms, as Klingel's bogie formula assumes (with f22 ≠ f11 its a²/e²
/// term is weighted by f22/f11).
fn cone(conicity: f64, half_distance: f64, rolling_radius: f64) -> LinearContact {
    LinearContact {
        conicity,
        half_distance,
        rolling_radius,
        f11: 10e6,
        f22: 10e6,
        f23: 0.0,
        f33: 0.0,
        gravitational_stiffness: 0.0,
        spin_slope: 0.0,
    }
}

/// The wavelength [m] of the slowest oscillatory mode at 1 m/s, where the
/// creep forces dwarf inertia and the motion is kinematic.
fn kinematic_wavelength(v: &Vehicle, c: LinearContact) -> f64 {
    let lv = LinearVehicle::new(v, c).unwrap();
    lv.modes(1.0)
        .unwrap()
        .iter()
        .filter(|m| m.angular_frequency > 0.0)
        .map(|m| m.wavelength)
        .fold(0.0, f64::max)
}

/// traction-forces-contact, eq. 18: a free wheelset runs a sine of wavelength
/// 2π √(r0 e / γ), 27.06 m at γ 0.025 with r0 0.61 m, e 0.76 m; the
/// linear model at 1 m/s within 1 %. (The rigid bogie of eq. 19 is the
/// `traction-forces-contact-klingel` validation case.)
#[test]
fn klingel_wavelength_of_a_free_wheelset() {
    let free = Vehicle::from_toml(
        &railwear::vehicle::BUILT_IN[1]
            .1
            .replace("kx_n_per_m = 12e6", "kx_n_per_m = 0")
            .replace("ky_n_per_m = 640e3", "ky_n_per_m = 0"),
        "free wheelset",
    )
    .unwrap();
    let c = cone(0.025, 0.76, 0.61);
    let ours = kinematic_wavelength(&free, c);
    let theory = klingel_wavelength(0.61, 0.76, 0.025, 0.0);
    assert!((theory - 27.06).abs() < 0.01, "{theory}");
    assert!((ours / theory - 1.0).abs() < 0.01, "{ours} vs {theory}");
}

/// A wheelset in a fixed frame on soft axleboxes (1 MN/m both ways):
/// the critical speed falls as the conicity rises (Wickens: ∝ 1/√λ for a
/// yaw-restrained wheelset).
#[test]
fn critical_speed_falls_as_conicity_rises() {
    let v = soft_wheelset();
    let speeds: Vec<f64> = [0.05, 0.1, 0.2, 0.4]
        .iter()
        .map(|&l| {
            LinearVehicle::new(&v, cone(l, 0.75, 0.46))
                .unwrap()
                .critical_speed(1.0, 200.0, 1.0)
                .unwrap()
                .expect("unstable below 200 m/s")
        })
        .collect();
    assert!(speeds.windows(2).all(|w| w[1] < w[0]), "{speeds:?}");
}

fn soft_wheelset() -> Vehicle {
    Vehicle::from_toml(
        &railwear::vehicle::BUILT_IN[1]
            .1
            .replace("kx_n_per_m = 12e6", "kx_n_per_m = 1e6")
            .replace("ky_n_per_m = 640e3", "ky_n_per_m = 1e6"),
        "soft wheelset",
    )
    .unwrap()
}

/// The single suspended wheelset (S1002 on UIC60 1:40, soft axleboxes)
/// in the time domain: kicked by 1 mm on straight track at 40 and 50 m/s
/// it settles on a limit cycle. Linearised with the conicity and contact
/// angles of that cycle's amplitude (the quasi-linear model), its critical
/// speed is the speed of the run within 10 %; and below the onset (20 m/s)
/// the kick dies away.
#[test]
fn quasi_linear_critical_speed_matches_the_time_domain() {
    let v = soft_wheelset();
    let track = Track::symmetric(RailHead::Uic60.inclined(Some(40.0)).unwrap(), 1.435);
    let ws = Wheelset::symmetric(
        railwear::profile::s1002::s1002(),
        v.flange_back_spacing,
        v.wheel_radius,
    );
    let contact = PassContact::build(&ws, &track).unwrap();
    let layout = Layout::straight(250.0).unwrap();
    let setup = PassSetup::with_contact(&v, &layout, &contact);
    let late_amplitude = |speed: f64| {
        let mut p = PassParameters::new(speed, Friction::constant(0.4).unwrap());
        p.initial_shift = 1e-3;
        p.record_timeseries = true;
        p.wear_window = Some(WearWindow {
            from: 0.0,
            to: 0.0,
            wheelsets: 0,
        });
        let r = setup.run(&p).unwrap();
        assert!(r.derailment().is_none());
        r.timeseries
            .iter()
            .filter(|t| t.s > 200.0)
            .map(|t| t.wheelsets[0].0.abs())
            .fold(0.0, f64::max)
    };
    assert!(
        late_amplitude(20.0) < 1e-5,
        "the kick should die away at 20 m/s"
    );
    for speed in [40.0, 50.0] {
        let amplitude = late_amplitude(speed);
        assert!(amplitude > 2e-4, "no limit cycle at {speed} m/s");
        let linear =
            LinearContact::from_contact(&contact, v.static_wheel_load(), amplitude).unwrap();
        let vc = LinearVehicle::new(&v, linear)
            .unwrap()
            .critical_speed(1.0, 150.0, 1.0)
            .unwrap()
            .unwrap();
        assert!(
            (vc / speed - 1.0).abs() < 0.10,
            "limit cycle {:.2} mm at {speed} m/s; quasi-linear critical speed {vc:.1} m/s",
            amplitude * 1e3
        );
    }
}
