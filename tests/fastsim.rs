//! FASTSIM against Kalker's linear theory (small creepage), the Coulomb
//! limit μN (large creepage), its own grid convergence, and the energy
//! balance of steady rolling that the wear model relies on.

use railwear::contact::creep::{CreepForces, CreepInput, linear, shen_hedrick_elkins};
use railwear::contact::fastsim::{FastsimParameters, TractionBound, fastsim, fastsim_field};

/// A Hertzian patch of about 80 kN on wheel steel, with a/b set by `ratio`.
fn patch(ratio: f64, cksi: f64, ceta: f64, cphi: f64) -> CreepInput {
    let c = 5e-3;
    CreepInput {
        a: c * ratio.sqrt(),
        b: c / ratio.sqrt(),
        fn_: 80e3,
        mu: 0.3,
        cksi,
        ceta,
        cphi,
        g: 8.08e10,
        nu: 0.28,
    }
}

fn grid(n: usize) -> FastsimParameters {
    FastsimParameters {
        nx: n,
        ny: n,
        bound: TractionBound::Parabolic,
    }
}

/// As creepage → 0 FASTSIM gives Kalker's linear Fx (ξ) and Fy (η, and φ
/// through C23), within 2 % at 1e-5 on a 40 × 40 grid (issue requirement),
/// for a/b from 0.2 to 5.
#[test]
fn linear_limit() {
    for ratio in [0.2, 0.5, 1.0, 2.0, 5.0] {
        for (x, y, p) in [(1e-5, 0.0, 0.0), (0.0, 1e-5, 0.0), (0.0, 0.0, 1e-3)] {
            let inp = patch(ratio, x, y, p);
            let f = fastsim(&inp, &grid(40));
            let l = linear(&inp);
            let (got, want) = if x != 0.0 { (f.fx, l.fx) } else { (f.fy, l.fy) };
            assert!(
                (got / want - 1.0).abs() < 0.02,
                "a/b {ratio}, creep ({x},{y},{p}): {got} vs linear {want}"
            );
        }
    }
}

/// As creepage → ∞ the resultant tends to μN and the whole patch slips.
#[test]
fn coulomb_limit() {
    for ratio in [0.2, 1.0, 5.0] {
        for (x, y) in [(1.0, 0.0), (0.0, 1.0), (0.6, 0.8)] {
            let inp = patch(ratio, x, y, 0.0);
            let f = fastsim(&inp, &grid(40));
            let mu_n = inp.mu * inp.fn_;
            assert!(
                (f.fx.hypot(f.fy) / mu_n - 1.0).abs() < 0.005,
                "a/b {ratio}: {f:?}"
            );
            assert!(f.slip_fraction > 0.995);
            // Direction opposes the creepage.
            assert!(f.fx * x <= 0.0 && f.fy * y <= 0.0);
        }
    }
}

/// Refining the grid from 40 × 40 to 160 × 160 changes the forces by less
/// than 0.5 % (and 80 → 160 by 0.2 %), at mid saturation with spin, for
/// both traction bounds.
#[test]
fn grid_convergence() {
    for bound in [TractionBound::Parabolic, TractionBound::Elliptic] {
        let inp = patch(1.5, 1e-3, 1.5e-3, 0.5);
        let run = |n| {
            fastsim(
                &inp,
                &FastsimParameters {
                    nx: n,
                    ny: n,
                    bound,
                },
            )
        };
        let (f40, f80, f160) = (run(40), run(80), run(160));
        let rel =
            |a: CreepForces, b: CreepForces| ((a.fx - b.fx).hypot(a.fy - b.fy)) / b.fx.hypot(b.fy);
        assert!(
            rel(f40, f160) < 5e-3 && rel(f80, f160) < 2e-3,
            "{bound:?}: 40 {f40:?} 80 {f80:?} 160 {f160:?}"
        );
        // Mz is a small residual here; measure its change against |F|·√(ab).
        let scale = f160.fx.hypot(f160.fy) * (inp.a * inp.b).sqrt();
        assert!(
            (f40.mz - f160.mz).abs() < 5e-3 * scale,
            "Mz 40 {} 80 {} 160 {}",
            f40.mz,
            f80.mz,
            f160.mz
        );
    }
}

/// Steady rolling: the frictional power summed over the slip elements
/// equals the creep-force power −V(Fx ξ + Fy η + Mz φ) (no elastic energy
/// leaves the patch, since the traction bound vanishes at its edge),
/// within 2 % on a 60 × 60 grid.
#[test]
fn frictional_power_balances_creep_power() {
    let v = 20.0;
    for (x, y, p) in [
        (1e-4, 0.0, 0.0),
        (2e-3, 0.0, 0.0),
        (0.0, 1e-3, 0.0),
        (5e-4, 1e-3, 1.0),
        (0.01, 0.0, 0.0),
    ] {
        let inp = patch(0.8, x, y, p);
        let (f, elements) = fastsim_field(&inp, &grid(60), v);
        let friction: f64 = elements.iter().map(|e| e.power_density * e.area).sum();
        let creep = -v * (f.fx * x + f.fy * y + f.mz * p);
        assert!(elements.iter().all(|e| e.power_density >= 0.0));
        assert!(
            (friction / creep - 1.0).abs() < 0.02,
            "creep ({x},{y},{p}): friction {friction} W vs creep {creep} W"
        );
    }
}

/// FASTSIM and Shen–Hedrick–Elkins, both built on Kalker's coefficients,
/// give the same force–creepage curve within 15 % over the whole range for
/// pure longitudinal creep (the simplified theory is known to lie within
/// about 10–15 % of the exact theory, which SHE approximates).
#[test]
fn agrees_with_shen_hedrick_elkins() {
    for k in 0..30 {
        let x = 1e-5 * 1.4f64.powi(k);
        let inp = patch(1.0, x, 0.0, 0.0);
        let f = fastsim(&inp, &grid(40));
        let s = shen_hedrick_elkins(&inp);
        assert!(
            (f.fx / s.fx - 1.0).abs() < 0.15,
            "ξ {x}: fastsim {} she {}",
            f.fx,
            s.fx
        );
    }
}
