//! The sweep of Hertzian cases — a/b from 0.2 to 5, creepage from
//! 1e-6 to full slip, with and without spin — through every method: the
//! curves must be physically sensible (forces oppose the creepage, grow
//! monotonically without spin, never exceed μN and reach it at full slip;
//! the slip fraction grows from 0 to 1).

use railwear::contact::CreepInput;
use railwear::contact::creep::{CreepMethod, PolachParameters};
use railwear::contact::fastsim::FastsimParameters;

fn methods() -> [(&'static str, CreepMethod); 4] {
    [
        (
            "fastsim",
            CreepMethod::Fastsim(FastsimParameters::default()),
        ),
        ("she", CreepMethod::ShenHedrickElkins),
        ("polach", CreepMethod::Polach(PolachParameters::default())),
        ("eq1", CreepMethod::RootLaw),
    ]
}

#[test]
fn saturated_curves_are_physical() {
    let c = 5e-3;
    // Directions (ξ, η, φ·c): pure longitudinal, pure lateral, combined, combined with spin.
    let directions = [
        (1.0, 0.0, 0.0),
        (0.0, 1.0, 0.0),
        (0.6, 0.8, 0.0),
        (0.5, 0.5, 0.7),
    ];
    for ratio in [0.2f64, 0.5, 1.0, 2.0, 5.0] {
        let (a, b) = (c * ratio.sqrt(), c / ratio.sqrt());
        for (name, method) in methods() {
            for (dx, dy, dp) in directions {
                let mut prev_f = 0.0;
                let mut prev_slip = 0.0;
                for k in 0..=60 {
                    let s = 1e-6 * 10f64.powf(k as f64 / 10.0);
                    let inp = CreepInput {
                        a,
                        b,
                        fn_: 80e3,
                        mu: 0.3,
                        cksi: s * dx,
                        ceta: s * dy,
                        cphi: s * dp / c,
                        g: 8.08e10,
                        nu: 0.28,
                    };
                    let f = method.evaluate(&inp);
                    let mag = f.fx.hypot(f.fy);
                    let bound = inp.traction_bound();
                    let tag = format!("{name} a/b {ratio} dir ({dx},{dy},{dp}) creepage {s:.2e}");
                    assert!(mag <= bound * (1.0 + 1e-9), "{tag}: |F| {mag} > μN {bound}");
                    // Without spin the curve must rise monotonically. With spin the
                    // local slip directions fan out over the patch and the resultant
                    // may dip by a few per cent before full slip; Polach's spin force
                    // fades to zero as the patch saturates, a hump of 10–20 % that is
                    // his model's, so his spin curves are held to the bounds only.
                    if dp == 0.0 {
                        assert!(
                            mag >= prev_f * (1.0 - 1e-6),
                            "{tag}: |F| fell from {prev_f} to {mag}"
                        );
                    } else if name != "polach" {
                        assert!(
                            mag >= prev_f * 0.95,
                            "{tag}: |F| fell from {prev_f} to {mag}"
                        );
                    }
                    assert!(f.fx * dx <= 0.0, "{tag}: Fx {} does not oppose ξ", f.fx);
                    if dp == 0.0 {
                        assert!(f.fy * dy <= 0.0, "{tag}: Fy {} does not oppose η", f.fy);
                    }
                    assert!(
                        (0.0..=1.0).contains(&f.slip_fraction)
                            && f.slip_fraction >= prev_slip - 0.02,
                        "{tag}: slip {}",
                        f.slip_fraction
                    );
                    prev_f = mag;
                    prev_slip = f.slip_fraction;
                    if s >= 0.999 {
                        // At full slip the resultant is μN without spin, and less with
                        // it, as spin turns traction into the moment. Polach keeps the
                        // share s/s_C of μN (s_C adding φa to the lateral creepage).
                        let floor = if dp == 0.0 {
                            0.97
                        } else if name == "polach" {
                            let s_c = dx.hypot(dy + dp / c * a);
                            0.99 * dx.hypot(dy) / s_c
                        } else {
                            0.6
                        };
                        assert!(
                            mag > floor * bound,
                            "{tag}: full slip gives only {mag} of μN {bound}"
                        );
                    }
                }
            }
        }
    }
}
