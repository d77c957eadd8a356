//! Scenarios: the test fleet under a base scenario and with flange
//! lubrication (μ 0.1) on route r300, as one joined forecast. The base's
//! rows equal a plain forecast of the fleet exactly; the lubricated route's
//! reprofiling interval is longer by more than a tenth (the fleet test's
//! physics order) and its reprofilings fewer; the routes it leaves alone
//! are unchanged to the bit; `railwear compare` writes the table as
//! Parquet; a scenario naming a route the fleet lacks is refused by name.

use railwear::backend::CpuBackend;
use railwear::fleet::compare::{change, compare};
use railwear::fleet::forecast::{ForecastParameters, forecast};
use railwear::fleet::inputs::{Fleet, Scenario};
use std::process::Command;

mod fleet_data;
use fleet_data::write_fleet;

#[test]
fn lubrication_scenario_against_base() {
    let dir = std::env::temp_dir().join(format!("railwear-compare-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = write_fleet(&dir);
    let base = Scenario::from_toml("name = \"base\"\n", "base.toml").unwrap();
    let lub = Scenario::from_toml(
        "name = \"lubricated\"\ndescription = \"on-board flange lubrication on r300\"\n[routes.r300]\nflange_mu = 0.1\n",
        "lubricated.toml",
    )
    .unwrap();
    let fleets: Vec<(String, Fleet)> = [&base, &lub]
        .iter()
        .map(|s| {
            (
                s.name.clone(),
                Fleet::with_scenario(Some(&path), s).unwrap(),
            )
        })
        .collect();
    let params = ForecastParameters::default();
    let c = compare(&fleets, &params, &CpuBackend, |_| {}).unwrap();
    assert_eq!(c.rows.len(), 6, "{:#?}", c.rows);

    // The base equals the fleet's own forecast.
    let plain_fleet = Fleet::from_file(&path).unwrap();
    let plain = forecast(&plain_fleet, &params, &CpuBackend, |_| {}).unwrap();
    for row in c.rows.iter().filter(|r| r.scenario == "base") {
        let r = plain_fleet
            .routes
            .iter()
            .position(|x| x.name == row.route)
            .unwrap();
        let on: Vec<_> = plain
            .wheelsets
            .iter()
            .filter(|w| plain_fleet.wheelsets[w.wheelset].route == r)
            .collect();
        let d: Vec<f64> = on
            .iter()
            .filter_map(|w| plain.trajectories[w.group_trajectory].forecast.as_ref())
            .map(|f| f.distance)
            .collect();
        assert_eq!(row.wheelsets, on.len());
        assert_eq!(
            row.interval,
            Some(d.iter().sum::<f64>() / d.len() as f64),
            "{}",
            row.route
        );
        let events = on
            .iter()
            .flat_map(|w| &w.events)
            .filter(|e| e.kind.name() == "reprofile")
            .count();
        assert_eq!(
            row.reprofilings_per_year,
            events as f64 / plain_fleet.horizon_years
        );
        let rail = plain
            .rails
            .iter()
            .filter(|x| x.route == r && x.wear.years_to_limit.is_finite())
            .map(|x| x.wear.years_to_limit)
            .fold(f64::INFINITY, f64::min);
        assert_eq!(row.rail_life, Some(rail), "{} rail life", row.route);
    }
    // Lubrication lengthens r300's interval; the other routes are the base's to the bit.
    for row in c.rows.iter().filter(|r| r.scenario == "lubricated") {
        let b = c.base_of(row).unwrap();
        if row.route == "r300" {
            let gain = change(row.interval, b.interval).unwrap();
            assert!(gain > 10.0, "lubricated interval +{gain:.1} %");
            assert!(row.reprofilings_per_year < b.reprofilings_per_year);
        } else {
            assert_eq!(row.interval, b.interval, "{}", row.route);
            assert_eq!(row.reprofilings_per_year, b.reprofilings_per_year);
            assert_eq!(row.rail_life, b.rail_life);
        }
    }

    // The command: the table as Parquet, and a scenario of an unknown route refused.
    std::fs::write(dir.join("base.toml"), "name = \"base\"\n").unwrap();
    std::fs::write(
        dir.join("lub.toml"),
        "name = \"lubricated\"\n[routes.r300]\nflange_mu = 0.1\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("bad.toml"),
        "name = \"bad\"\n[routes.nowhere]\nspeed_factor = 0.9\n",
    )
    .unwrap();
    let bin = env!("CARGO_BIN_EXE_railwear");
    let out = Command::new(bin)
        .args(["compare", "--backend", "cpu", "--quiet", "--fleet"])
        .arg(&path)
        .arg("--scenario")
        .arg(dir.join("base.toml"))
        .arg("--scenario")
        .arg(dir.join("lub.toml"))
        .arg("--output-dir")
        .arg(dir.join("out"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("lubricated") && text.contains("r300"),
        "{text}"
    );
    let bytes = std::fs::read(dir.join("out/compare.parquet")).unwrap();
    let (t, _) =
        railwear::export::parquet::read(bytes, &railwear::export::compare::COMPARE, "compare")
            .unwrap();
    assert!(
        t == railwear::export::compare::table(&c),
        "the written table differs from the library's"
    );
    let out = Command::new(bin)
        .args(["compare", "--backend", "cpu", "--quiet", "--fleet"])
        .arg(&path)
        .arg("--scenario")
        .arg(dir.join("bad.toml"))
        .output()
        .unwrap();
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && e.contains("routes.nowhere"), "{e}");
}
