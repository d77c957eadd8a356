//! The wear loop's settings against its own numerical spread (heavy, run
//! with `cargo test --release --test settings -- --ignored --nocapture`;
//! tens of minutes per route on two cores): five members of `railwear
//! wear` on `mainline` and `mountain` at the reference settings, each
//! member's first limit equal to the numbers kept in docs/performance.md
//! (to their 1 km rounding), and the fast settings inside the reference
//! members' spread by issue 23's criterion ([`SpreadCheck`]). The short
//! routes' check runs in the default suite (`tests/members.rs`). The
//! numbers kept were measured with the wear on Hertz's ellipses, before
//! the non-Hertzian patches became the default, and are checked so
//! (`--wear-patches hertz`).

use railwear::backend::CpuBackend;
use railwear::fleet::forecast::standard_track;
use railwear::fleet::route::Route;
use railwear::fleet::wear_loop::{
    Forecast, LoopParameters, Members, Settings, SpreadCheck, WearPatches,
};
use railwear::vehicle::Vehicle;

const MEMBERS: usize = 5;

/// The first limit of each of five members of `railwear wear --route
/// ROUTE --wear-patches hertz` at `settings`.
fn first_limits(route: &str, settings: Settings) -> Vec<Option<Forecast>> {
    let vehicle = Vehicle::built_in("two-axle-wagon").unwrap();
    let route = Route::load(route).unwrap();
    let params = settings.applied(LoopParameters {
        patches: WearPatches::Hertz,
        ..LoopParameters::default()
    });
    Members::checked(MEMBERS, false)
        .unwrap()
        .first_limits(
            &vehicle,
            &route,
            &standard_track().unwrap(),
            &params,
            &CpuBackend,
        )
        .unwrap()
}

/// The members' first-limit km kept in docs/performance.md for `route` at `settings`.
fn kept(route: &str, settings: Settings) -> Vec<f64> {
    let page = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/performance.md"))
        .unwrap();
    let start = format!("| `{route}` | {} |", settings.name());
    let line = page
        .lines()
        .find(|l| l.starts_with(&start))
        .unwrap_or_else(|| panic!("docs/performance.md has no row `{start}`"));
    line.split('|')
        .nth(3)
        .unwrap()
        .split('·')
        .map(|km| km.replace([' ', '\u{202f}'], "").parse().unwrap())
        .collect()
}

fn check(route: &str) {
    let reference = first_limits(route, Settings::Reference);
    let km: Vec<f64> = reference
        .iter()
        .map(|f| f.as_ref().expect("a limit").distance / 1e3)
        .collect();
    println!("{route}, reference: {km:?}");
    let docs = kept(route, Settings::Reference);
    assert_eq!(docs.len(), km.len());
    for (m, (a, b)) in km.iter().zip(&docs).enumerate() {
        assert!(
            (a - b).abs() <= 0.5,
            "{route} member {m}: {a} km, the docs {b} km"
        );
    }
    let fast = first_limits(route, Settings::Fast);
    let c = SpreadCheck::of(&reference, &fast).expect("every member reaches a limit");
    println!("{route}, fast: {c:?}");
    assert!(c.passes(), "{route}: {c:?}");
}

#[test]
#[ignore = "heavy: five members of two settings on `mainline` (about an hour on two cores)"]
fn mainline_fast_inside_the_reference_spread() {
    check("mainline");
}

#[test]
#[ignore = "heavy: five members of two settings on `mountain` (about 40 minutes on two cores)"]
fn mountain_fast_inside_the_reference_spread() {
    check("mountain");
}
