//! Wear rates against field ranges and friction-modifiers-mining's rail measurements (heavy:
//! wear loops on the demo routes, minutes each). Track: UIC60 1:40, 1435 mm.

use super::{Band, Context, Published, Row};
use crate::backend::CpuBackend;
use crate::contact::geometry::Track;
use crate::error::Result;
use crate::fleet::rail_loop::{RailLoop, RailParameters, RailTraffic, run_rails};
use crate::fleet::route::Route;
use crate::fleet::wear_loop::{Evolution, LoopParameters, WearLoop};
use crate::profile::rail::RailHead;
use crate::track::Direction;
use crate::vehicle::Vehicle;
use crate::wear::law::WearLaw;

fn run(vehicle: &str, route: &str, max_km: f64, law: WearLaw) -> Result<Evolution> {
    let v = Vehicle::built_in(vehicle)?;
    let route = Route::load(route)?;
    let track = Track::symmetric(RailHead::Uic60.inclined(Some(40.0))?, 1.435);
    WearLoop::new(
        &v,
        &route,
        track,
        LoopParameters {
            law,
            max_distance: max_km * 1e3,
            ..LoopParameters::default()
        },
    )?
    .run(&CpuBackend, |_, _| Ok(()))
}

/// Why the mainline's most worn high rail misses the field's side wear.
const SIDE_WEAR_ON_NEW_RAILS: &str = "a new wheel on new rails, the gauge corner's wear laid where the non-Hertzian patches lie (not stretched over the conformal band: 0.81 mm/MGT on Hertz's ellipses): the new rail's rate, before it wears into conformity (the rows over the rail's life below)";

/// The high rail's mean side wear per MGT over its life in each of the
/// mainline's curves of R ≤ 460 m: its rails worn under the two-axle wagon
/// on new wheels (USFD, 0.5 mm rail steps) to their renewal or 400 MGT,
/// the side wear then over the traffic then [m/MGT].
fn side_wear_over_rail_life() -> Result<Vec<f64>> {
    let v = Vehicle::built_in("two-axle-wagon")?;
    let route = Route::load("mainline")?;
    let track = Track::symmetric(RailHead::Uic60.inclined(Some(40.0))?, 1.435);
    let params = LoopParameters {
        law: WearLaw::Usfd,
        ..LoopParameters::default()
    };
    let wl = WearLoop::new(&v, &route, track, params)?;
    let traffic = [RailTraffic::on_new_wheels(&wl)];
    let curves: Vec<usize> = (0..route.sections.len())
        .filter(|&i| route.sections[i].radius.is_some_and(|r| r <= 460.0))
        .collect();
    let loops = curves
        .iter()
        .map(|&i| {
            RailLoop::new(
                i,
                &traffic,
                RailParameters {
                    max_step_depth: 0.5e-3,
                    max_mgt: 400.0,
                    ..RailParameters::default()
                },
            )
        })
        .collect::<Result<Vec<_>>>()?;
    let evolutions = run_rails(&loops, &CpuBackend, |_, _, _| Ok(()))?;
    Ok(curves
        .iter()
        .zip(evolutions)
        .filter_map(|(&i, ev)| {
            let high = match route.sections[i].direction? {
                Direction::Right => 0,
                Direction::Left => 1,
            };
            let last = ev.steps.last()?;
            Some(last.side_wear[high] / last.mgt)
        })
        .collect())
}

/// The two-axle wagon on `mainline` (BRR): its reprofiling interval
/// against the field range of goods wagons on mixed routes (50 000 to
/// 500 000 km), and its flange loss in the first 10 000 km (0.1–1 mm); rail
/// side wear by USFD (published for R8T on UIC60 900A) on the high rails of
/// the mainline's curves of R 270–460 m against friction-modifiers-mining's 0.189–0.308
/// mm/MGT on R 268–460 m (band 0.05–1), and in the sharpest curve of
/// `mining` under the Y25 against friction-modifiers-mining's 4–10 mm/MGT in mining curves (band 1–15);
/// and the high rails' side wear over their life, the rails worn from new.
pub(super) fn field_bands(_: &Context) -> Result<Vec<Row>> {
    let mut rows = Vec::new();
    let row = |source, quantity: &str, unit, published, ours, band| Row {
        case: "wear-field-bands",
        source,
        quantity: quantity.into(),
        unit,
        published,
        ours,
        band,
        known_miss: None,
    };
    let field = "field range, goods wagons on mixed routes";
    let evo = run("two-axle-wagon", "mainline", 2e6, WearLaw::Brr)?;
    let due = evo.forecast.as_ref().map_or(f64::NAN, |f| f.distance / 1e3);
    rows.push(row(
        field,
        "two-axle wagon on mainline: distance to reprofiling (BRR)",
        "km",
        Published::Range(50e3, 500e3),
        due,
        Band::Inside(50e3, 500e3),
    ));
    let first = evo
        .steps
        .iter()
        .take_while(|r| r.distance <= 10e6)
        .last()
        .map_or(f64::NAN, |r| {
            let loss = 0.0325 - r.wheels[0].sd.min(r.wheels[1].sd);
            loss / r.distance.max(1.0) * 1e7 * 1e3
        });
    rows.push(row(
        field,
        "two-axle wagon on mainline: flange thickness loss per 10 000 km, the more flanging wheel",
        "mm",
        Published::Range(0.1, 1.0),
        first,
        Band::Inside(0.1, 1.0),
    ));
    let evo = run("two-axle-wagon", "mainline", 2_000.0, WearLaw::Usfd)?;
    let side = evo
        .rails
        .iter()
        .filter(|r| r.radius.is_some_and(|x| x <= 460.0))
        .filter_map(|r| r.high_rail.map(|h| r.side_wear_per_mgt[h as usize]))
        .collect::<Vec<_>>();
    for (name, v, known_miss) in [
        (
            "least",
            side.iter().copied().fold(f64::INFINITY, f64::min),
            None,
        ),
        (
            "most",
            side.iter().copied().fold(0.0, f64::max),
            Some(SIDE_WEAR_ON_NEW_RAILS),
        ),
    ] {
        rows.push(Row {
            known_miss,
            ..row(
                "Friction modifiers in mining [friction-modifiers-mining], §3 (R 268–460 m)",
                &format!("high-rail side wear, mainline curves R ≤ 460 m, the {name} worn (USFD)"),
                "mm/MGT",
                Published::Range(0.189, 0.308),
                v * 1e3,
                Band::Inside(0.05, 1.0),
            )
        });
    }
    let over_life = side_wear_over_rail_life()?;
    for (name, v) in [
        (
            "least",
            over_life.iter().copied().fold(f64::INFINITY, f64::min),
        ),
        ("most", over_life.iter().copied().fold(0.0, f64::max)),
    ] {
        rows.push(row(
            "Friction modifiers in mining [friction-modifiers-mining], §3 (R 268–460 m)",
            &format!(
                "high-rail side wear over the rail's life (rails that wear), mainline curves R ≤ 460 m, the {name} worn (USFD)"
            ),
            "mm/MGT",
            Published::Range(0.189, 0.308),
            v * 1e3,
            Band::Inside(0.05, 1.0),
        ));
    }
    let evo = run("y25-swing-bolster-loaded", "mining", 300.0, WearLaw::Usfd)?;
    let worst = evo
        .rails
        .iter()
        .filter_map(|r| r.high_rail.map(|h| r.side_wear_per_mgt[h as usize]))
        .fold(0.0, f64::max);
    rows.push(row(
        "Friction modifiers in mining [friction-modifiers-mining], §3 (mining curves R 80–400 m)",
        "high-rail side wear, sharpest mining curve, Y25 (USFD)",
        "mm/MGT",
        Published::Range(4.0, 10.0),
        worst * 1e3,
        Band::Inside(1.0, 15.0),
    ));
    Ok(rows)
}
