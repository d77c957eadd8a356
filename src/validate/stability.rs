//! Hunting stability against seeds 002 and 004: Klingel's wavelength of a
//! rigid bogie from the linear model, and the Y25 wagons' linear critical
//! speeds (lubricants-2022, Table 1).

use super::{Band, Context, Published, Row};
use crate::backend::{Backend, CpuBackend, PassBatch};
use crate::contact::geometry::{Track, Wheelset};
use crate::error::Result;
use crate::pass::PassContact;
use crate::profile::rail::RailHead;
use crate::stability::nonlinear::{Hunting, HuntingParameters};
use crate::stability::{EN15302_AMPLITUDE, LinearContact, LinearVehicle};
use crate::vehicle::Vehicle;

/// traction-forces-contact's bogie (TEP70: r0 0.61 m, e 0.76 m, half wheelbase 2.34 m) as
/// a rigid frame: two wheelsets on axleboxes of 10 GN/m.
const RIGID_BOGIE: &str = r#"name = "rigid bogie"
description = "two wheelsets in a rigid frame (traction-forces-contact's TEP70 geometry)"
[wheels]
profile = "s1002"
radius_m = 0.61
flange_back_mm = 1360
[body]
mass_kg = 8000
yaw_inertia_kg_m2 = 20000
cg_height_m = 1.0
[wheelset]
mass_kg = 2000
yaw_inertia_kg_m2 = 1000
positions_m = [2.34, -2.34]
[primary]
kx_n_per_m = 1e10
ky_n_per_m = 1e10
semi_spacing_m = 1.0
"#;

/// traction-forces-contact, eq. 19: the rigid bogie's kinematic wavelength at conicity
/// 0.025, 0.05 and 0.1 (87.6, 61.9, 43.8 m), from the slowest mode of the
/// linear model at 1 m/s (creep forces dwarf inertia; equal f11 and f22,
/// no gravitational or spin terms, as Klingel assumes).
pub(super) fn traction_forces_contact_klingel(_: &Context) -> Result<Vec<Row>> {
    let bogie = Vehicle::from_toml(RIGID_BOGIE, "<rigid bogie>")?;
    let mut rows = Vec::new();
    for (conicity, published) in [(0.025, 87.6), (0.05, 61.9), (0.1, 43.8)] {
        let contact = LinearContact {
            conicity,
            half_distance: 0.76,
            rolling_radius: 0.61,
            f11: 10e6,
            f22: 10e6,
            f23: 0.0,
            f33: 0.0,
            gravitational_stiffness: 0.0,
            spin_slope: 0.0,
        };
        let wavelength = LinearVehicle::new(&bogie, contact)?
            .modes(1.0)?
            .iter()
            .filter(|m| m.angular_frequency > 0.0)
            .map(|m| m.wavelength)
            .fold(0.0, f64::max);
        rows.push(Row {
            case: "traction-forces-contact-klingel",
            source: "Traction forces in wheel/rail contact [traction-forces-contact], eq. 19",
            quantity: format!("kinematic wavelength of a rigid bogie, conicity {conicity}"),
            unit: "m",
            published: Published::Value(published),
            ours: wavelength,
            band: Band::Relative(0.01),
            known_miss: None,
        });
    }
    Ok(rows)
}

/// A built-in vehicle and the contact model of its new S1002 wheels on UIC60 1:40, 1435 mm.
fn on_new_wheels(name: &str) -> Result<(Vehicle, PassContact)> {
    let v = Vehicle::built_in(name)?;
    let track = Track::symmetric(RailHead::Uic60.inclined(Some(40.0))?, 1.435);
    let ws = Wheelset::symmetric(
        crate::profile::s1002::s1002(),
        v.flange_back_spacing,
        v.wheel_radius,
    );
    let contact = PassContact::build(&ws, &track)?;
    Ok((v, contact))
}

/// lubricants-2022, Table 1, linear critical speeds [m/s] of the four Y25 wagons
/// on new S1002 / UIC60 1:40, conicity and contact angles at EN 15302's
/// 3 mm; band ±15 %.
pub(super) fn lubricants_2022_linear(_: &Context) -> Result<Vec<Row>> {
    let mut rows = Vec::new();
    for (name, published, known_miss) in [
        ("y25-no-swing-bolster-empty", 33.0, Some(NO_SWING_MISS)),
        ("y25-no-swing-bolster-loaded", 35.0, None),
        ("y25-swing-bolster-empty", 49.0, Some(SWING_MISS)),
        ("y25-swing-bolster-loaded", 49.0, Some(SWING_MISS)),
    ] {
        let (v, contact) = on_new_wheels(name)?;
        let linear =
            LinearContact::from_contact(&contact, v.static_wheel_load(), EN15302_AMPLITUDE)?;
        let vc = LinearVehicle::new(&v, linear)?.critical_speed(1.0, 100.0, 1.0)?;
        rows.push(Row {
            case: "lubricants-2022-linear-critical-speed",
            source: "Lubricants 2022 [lubricants-2022], Table 1",
            quantity: format!("linear critical speed, {name}"),
            unit: "m/s",
            published: Published::Value(published),
            ours: vc.unwrap_or(f64::INFINITY),
            band: Band::Relative(0.15),
            known_miss,
        });
    }
    Ok(rows)
}

/// lubricants-2022, Table 1, nonlinear critical speeds [m/s] by the paper's
/// procedure (50 m/s down in 1 m/s steps, kicks of 1–7 mm on a 1 m wave
/// after 30 m), all runs of a wagon one batch on the CPU backend; band ±15 %.
pub(super) fn lubricants_2022_nonlinear(_: &Context) -> Result<Vec<Row>> {
    let hunting = Hunting::new(HuntingParameters::default())?;
    let mut rows = Vec::new();
    for (name, published, known_miss) in [
        (
            "y25-no-swing-bolster-empty",
            27.0,
            Some(NONLINEAR_EMPTY_MISS),
        ),
        ("y25-no-swing-bolster-loaded", 33.0, None),
        ("y25-swing-bolster-empty", 39.0, Some(SWING_MISS)),
        ("y25-swing-bolster-loaded", 47.0, Some(SWING_MISS)),
    ] {
        let (v, contact) = on_new_wheels(name)?;
        let setups = hunting.setups(&v, &contact);
        let passes = hunting.jobs(&setups, &v)?;
        let results = CpuBackend.integrate_pass(&PassBatch { passes })?;
        let vc = hunting.table(&results)?.critical_speed();
        rows.push(Row {
            case: "lubricants-2022-nonlinear-critical-speed",
            source: "Lubricants 2022 [lubricants-2022], Table 1",
            quantity: format!("nonlinear critical speed, {name}"),
            unit: "m/s",
            published: Published::Value(published),
            ours: vc.unwrap_or(f64::NAN),
            band: Band::Relative(0.15),
            known_miss,
        });
    }
    Ok(rows)
}

const NONLINEAR_EMPTY_MISS: &str =
    "the empty wagon's limit cycles end higher than the paper's: friction and inertias are assumed";
const SWING_MISS: &str = "a car-body mode on the swing bolster (1.6 Hz, 11 m) loses its damping first; with the body held the bogies hunt at 48.7 m/s (loaded)";
const NO_SWING_MISS: &str = "the empty wagon's bogie hunting starts higher than the paper's: friction and inertias are assumed";
