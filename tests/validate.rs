//! Every `railwear validate` case as a test: a row inside its band passes;
//! a row the case marks as a known miss must still miss (when it starts to
//! pass, the mark and the README's reason are out of date). Heavy cases
//! (time-domain runs of minutes) are behind `--ignored`.

use railwear::validate::{Context, case};

fn check(name: &str) {
    let c = case(name).unwrap_or_else(|| panic!("no case {name}"));
    let dir = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/reference");
    let ctx = Context {
        reference_dir: dir.is_dir().then_some(dir),
    };
    if c.needs_reference && ctx.reference_dir.is_none() {
        println!(
            "skipped: {name} needs the reference data folder ../shared/reference, absent here"
        );
        return;
    }
    let rows = (c.run)(&ctx).unwrap_or_else(|e| panic!("{name}: {e}"));
    assert!(!rows.is_empty(), "{name}: no rows");
    let mut wrong = Vec::new();
    for r in &rows {
        eprintln!(
            "{name}: {} — published {} ours {} ({}), band {}: {}",
            r.quantity,
            r.published_text(),
            r.ours,
            r.comparison(),
            r.band_text(),
            if r.pass() { "pass" } else { "miss" }
        );
        match (r.pass(), r.known_miss) {
            (false, None) => wrong.push(format!("{} misses its band", r.quantity)),
            (true, Some(_)) => wrong.push(format!(
                "{} now passes: drop its known-miss mark and the README's reason",
                r.quantity
            )),
            _ => {}
        }
    }
    assert!(wrong.is_empty(), "{name}: {wrong:#?}");
}

macro_rules! cases {
    ($($test:ident = $name:literal $(, $ignore:ident)?;)*) => {
        $(
            #[test]
            $(#[$ignore])?
            fn $test() {
                check($name);
            }
        )*

        /// Every registered case has a test here.
        #[test]
        fn every_case_is_tested() {
            let tested = [$($name),*];
            for c in railwear::validate::CASES {
                assert!(tested.contains(&c.name), "case {} has no test", c.name);
            }
        }
    };
}

cases! {
    en15302_annex_e = "en15302-annex-e";
    hertz = "hertz";
    kalker_linear = "kalker-linear";
    fastsim_spin = "fastsim-spin";
    traction_forces_contact_klingel = "traction-forces-contact-klingel";
    lubricants_2022_linear_critical_speed = "lubricants-2022-linear-critical-speed";
    lubricants_2022_nonlinear_critical_speed = "lubricants-2022-nonlinear-critical-speed", ignore;
    lubricants_2022_wear = "lubricants-2022-wear";
    lubricants_2022_bearing = "lubricants-2022-bearing";
    friction_modifiers_mining_wear_ratio = "friction-modifiers-mining-wear-ratio";
    friction_modifiers_mining_jointless = "friction-modifiers-mining-jointless";
    melnik_2020_coating = "melnik-2020-coating";
    flange_thickness_curves_radius = "flange-thickness-curves-radius";
    wear_field_bands = "wear-field-bands", ignore;
}
