//! Members of a trajectory (`--members`): member 0 is the run without
//! members, bit for bit; a member run alone equals the same member inside
//! the batch (CPU); member i's largest step is scaled by 1 + 0.001·i (the
//! sign alternating), which from the design profile scales the first step
//! exactly; `--member-seeds` gives members other irregularities; the
//! forecast's exports carry every member and the spread of each
//! wheelset's next event.

use railwear::backend::CpuBackend;
use railwear::export::Values;
use railwear::fleet::forecast::{ForecastParameters, forecast, standard_track};
use railwear::fleet::inputs::Fleet;
use railwear::fleet::route::Route;
use railwear::fleet::wear_loop::{LoopParameters, Members, WearLoop, run_members, step_factor};

mod fleet_data;
use fleet_data::{r150, scratch, write_fleet};

#[test]
fn member_zero_is_the_run_and_a_member_alone_is_the_member_in_the_batch() {
    let (fleet, params) = r150(&scratch("members", "loop"));
    let v = &fleet.vehicle_types[0].vehicle;
    let route = &fleet.routes[1].route;
    let track = standard_track().unwrap();
    let members = Members::checked(3, false).unwrap();
    let loops = members.loops(v, route, &track, &params).unwrap();
    let mut seen = [0usize; 3];
    let batch = run_members(&loops, &CpuBackend, |m, _, _| {
        seen[m] += 1;
        Ok(())
    })
    .unwrap();
    // Member 0: the loop without members.
    let plain = WearLoop::new(v, route, track.clone(), params.clone())
        .unwrap()
        .run(&CpuBackend, |_, _| Ok(()))
        .unwrap();
    assert!(plain.steps.len() > 2, "{} steps", plain.steps.len());
    assert_eq!(batch[0].steps, plain.steps);
    assert_eq!(batch[0].forecast, plain.forecast);
    // Every member's every step went to the callback once.
    for (m, e) in batch.iter().enumerate() {
        assert_eq!(seen[m], e.steps.len(), "member {m}");
    }
    // Member 2 alone.
    let alone = run_members(&loops[2..], &CpuBackend, |_, _, _| Ok(())).unwrap();
    assert_eq!(alone[0].steps, batch[2].steps);
    // From the design profile the wear rate is the same for every member:
    // the first step's distance scales with the step depth, to rounding.
    let first = |m: usize| batch[m].steps[1].distance;
    for m in 1..3 {
        let ratio = first(m) / first(0);
        assert!(
            (ratio / step_factor(m) - 1.0).abs() < 1e-9,
            "member {m}: first step × {ratio}, expected × {}",
            step_factor(m)
        );
    }
    // The members reach a limit, within a few per cent of member 0.
    let km = |m: usize| batch[m].forecast.as_ref().expect("a limit").distance;
    for m in 1..3 {
        assert!(
            (km(m) / km(0) - 1.0).abs() < 0.1,
            "member {m}: {} km against {} km",
            km(m) / 1e3,
            km(0) / 1e3
        );
    }
}

#[test]
fn member_seeds_draw_other_irregularities() {
    let dir = scratch("members", "seeds");
    let (fleet, mut params) = r150(&dir);
    params.max_steps = 1;
    let v = &fleet.vehicle_types[0].vehicle;
    let text = std::fs::read_to_string(dir.join("r150.toml")).unwrap();
    let text = text.replace(
        "name = \"R150\"",
        "name = \"R150\"\nirregularities = \"medium\"\nseed = 3",
    );
    let route = Route::from_toml(&text, "r150-irregular.toml").unwrap();
    assert!(route.sections[1].irregularities.is_some());
    let track = standard_track().unwrap();
    let run = |seeds: bool| {
        let loops = Members::checked(2, seeds)
            .unwrap()
            .loops(v, &route, &track, &params)
            .unwrap();
        run_members(&loops, &CpuBackend, |_, _, _| Ok(())).unwrap()
    };
    let (same, own) = (run(false), run(true));
    assert_eq!(same[0].steps, own[0].steps, "member 0 keeps its seed");
    // Another realisation of the curve's irregularities: another wear
    // distribution, so another deepest wear and step length than the step
    // factor alone gives.
    let d = |e: &railwear::fleet::wear_loop::Evolution| e.steps[1].distance;
    let by_step = d(&same[1]) / d(&same[0]);
    let by_seed = d(&own[1]) / d(&own[0]);
    assert!((by_step / step_factor(1) - 1.0).abs() < 1e-9);
    assert!(
        (by_seed / step_factor(1) - 1.0).abs() > 1e-4,
        "a member on other irregularities stepped × {by_seed}"
    );
}

#[test]
fn forecast_members_carry_the_run_and_the_spread() {
    let dir = scratch("members", "forecast");
    let fleet = Fleet::from_file(&write_fleet(&dir)).unwrap();
    let plain = forecast(&fleet, &ForecastParameters::default(), &CpuBackend, |_| {}).unwrap();
    let params = ForecastParameters {
        members: Members::checked(3, false).unwrap(),
        ..ForecastParameters::default()
    };
    let f = forecast(&fleet, &params, &CpuBackend, |_| {}).unwrap();
    // Member 0 is the run without members.
    for (a, b) in plain.trajectories.iter().zip(&f.trajectories) {
        assert_eq!(a.steps, b.steps, "{}", a.id);
        assert_eq!(a.profiles, b.profiles, "{}", a.id);
        assert_eq!(b.members.len(), 2);
    }
    for (a, b) in plain.wheelsets.iter().zip(&f.wheelsets) {
        assert_eq!(a.next, b.next);
        assert_eq!(a.events, b.events);
        assert_eq!(b.members_next.len(), 3);
        assert_eq!(
            b.members_next[0],
            b.next.as_ref().map(|e| (e.distance_from_start, e.date))
        );
    }
    assert_eq!(plain.rails, f.rails);
    // The exports: every member's steps, and each wheelset's spread around member 0.
    let tables = railwear::export::forecast::tables(&fleet, &f).unwrap();
    let table = |name: &str| tables.iter().find(|t| t.schema.name == name).unwrap();
    let evolution = table("evolution");
    let rows: usize = f
        .trajectories
        .iter()
        .map(|t| t.steps.len() + t.members.iter().map(|m| m.steps.len()).sum::<usize>())
        .sum();
    assert_eq!(evolution.len(), rows);
    let floats = |t: &railwear::export::Table, c: &str| match t.column(c) {
        Some(Values::Float(v)) => v.clone(),
        _ => panic!("no float column {c}"),
    };
    let w = table("wheelsets");
    let (next, lo, mid, hi) = (
        floats(w, "next_reprofiling_in_km"),
        floats(w, "next_in_km_low"),
        floats(w, "next_in_km_median"),
        floats(w, "next_in_km_high"),
    );
    let mut spread_seen = false;
    for i in 0..w.len() {
        let (Some(n), Some(l), Some(m), Some(h)) = (next[i], lo[i], mid[i], hi[i]) else {
            continue;
        };
        assert!(
            l <= n && n <= h && l <= m && m <= h,
            "row {i}: {l} {m} {h} around {n}"
        );
        spread_seen |= h > l;
    }
    assert!(spread_seen, "the members all fell due at one distance");
}

/// The fast settings against the reference on the test
/// fleet's R 150 m routes, dry and lubricated, five members each: member 0's
/// first limit within the reference members' range widened by 3 % of
/// their median, on the same limit, and the fast members' spread no wider
/// than 1.5 × the reference's + 2 % (issue 23's criterion; the full
/// comparison on `mainline`, `mountain` and the demo is the `--ignored`
/// test `tests/settings.rs`).
#[test]
fn fast_settings_lie_inside_the_reference_spread_on_short_routes() {
    use railwear::fleet::wear_loop::{Settings, SpreadCheck};
    let (fleet, params) = r150(&scratch("members", "settings"));
    let v = &fleet.vehicle_types[0].vehicle;
    let track = standard_track().unwrap();
    let members = Members::checked(5, false).unwrap();
    for r in [0, 1] {
        let route = &fleet.routes[r].route;
        let first_limits = |s: Settings| {
            members
                .first_limits(v, route, &track, &s.applied(params.clone()), &CpuBackend)
                .unwrap()
        };
        let check = SpreadCheck::of(
            &first_limits(Settings::Reference),
            &first_limits(Settings::Fast),
        )
        .expect("every member reaches a limit");
        let name = &fleet.routes[r].name;
        println!("{name}: {check:?}");
        assert!(check.passes(), "{name}: {check:?}");
    }
}

/// The trapezoidal update carries a prediction from step to
/// step (the profiles the next passes run on, the rate that predicted
/// them): a trajectory restored from its state after two steps goes on
/// bit for bit as the one that was never stopped, and its first step is
/// Euler's.
#[test]
fn a_trapezoid_trajectory_restored_from_its_state_goes_on_as_before() {
    use railwear::fleet::wear_loop::{ProfileUpdate, advance};
    let (fleet, params) = r150(&scratch("members", "trapezoid"));
    let v = &fleet.vehicle_types[0].vehicle;
    let route = &fleet.routes[1].route;
    let track = standard_track().unwrap();
    let fast = LoopParameters {
        update: ProfileUpdate::Trapezoid,
        staggered_samples: true,
        wear_interval: 0.5,
        ..params.clone()
    };
    let wl = WearLoop::new(v, route, track.clone(), fast.clone()).unwrap();
    let mut whole = wl.trajectory().unwrap();
    for _ in 0..2 {
        advance(&mut [(&wl, &mut whole)], &CpuBackend).unwrap();
    }
    let state = whole.state();
    assert!(state.predicted.is_some(), "no prediction after two steps");
    let mut restored = wl.trajectory().unwrap();
    restored.restore(state.clone()).unwrap();
    assert_eq!(restored.state(), state);
    for _ in 0..2 {
        advance(&mut [(&wl, &mut whole)], &CpuBackend).unwrap();
        advance(&mut [(&wl, &mut restored)], &CpuBackend).unwrap();
    }
    assert_eq!(restored.state(), whole.state());
    // The first step: Euler's from the same passes.
    let euler = LoopParameters {
        update: ProfileUpdate::Euler,
        ..fast
    };
    let wl_euler = WearLoop::new(v, route, track, euler).unwrap();
    let mut first = wl_euler.trajectory().unwrap();
    advance(&mut [(&wl_euler, &mut first)], &CpuBackend).unwrap();
    let (a, b) = (&first.steps[1], &whole.steps[1]);
    assert_eq!((a.distance, a.max_depth), (b.distance, b.max_depth));
    assert_eq!(a.wheels, b.wheels);
}
