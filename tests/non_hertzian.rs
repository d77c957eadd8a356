//! Non-Hertzian patches (Kik & Piotrowski's virtual penetration with its
//! shares from the point's Hertz solution) against Hertz on a toroidal
//! pair and against the exact half-space solution on a wheel and rail.

use railwear::contact::geometry::ContactPoint;
use railwear::contact::half_space;
use railwear::contact::hertz::{Elastic, HertzPatch, contact_modulus, hertz};
use railwear::contact::non_hertzian::{
    NonHertzianPatch, PlaneGap, VirtualPenetration, patch_for_force,
};
use railwear::profile::{Profile, ProfileKind};

/// A circular-arc profile of lateral radius `radius` [m], convex, in its frame.
fn arc(kind: ProfileKind, radius: f64) -> Profile {
    let sign = match kind {
        // A wheel's z is radial, outwards: a convex tread rises (z falls) away from its point.
        ProfileKind::Wheel => -1.0,
        ProfileKind::Rail => -1.0,
    };
    let points: Vec<(f64, f64)> = (-160..=160)
        .map(|k| {
            let y = k as f64 * 0.25e-3;
            (y, sign * (radius - (radius * radius - y * y).sqrt()))
        })
        .collect();
    Profile::new("arc", kind, &points).unwrap()
}

fn point(rolling_radius: f64, wheel_lat: f64, rail_lat: f64) -> ContactPoint {
    ContactPoint {
        y_wheel: 0.0,
        y_rail: 0.0,
        y_track: 0.0,
        rolling_radius,
        contact_angle: 0.0,
        curv_wheel_long: 1.0 / rolling_radius,
        curv_wheel_lat: 1.0 / wheel_lat,
        curv_rail_long: 0.0,
        curv_rail_lat: 1.0 / rail_lat,
        gap: 0.0,
    }
}

/// The toroidal pair of [`a_toroidal_pair_gives_hertz`] under `n` [N]:
/// Hertz's patch and the non-Hertzian one.
fn toroidal(n: f64) -> (HertzPatch, NonHertzianPatch) {
    let (r0, rw, rr) = (0.46, 0.5, 0.3);
    let e_star = contact_modulus(Elastic::STEEL, Elastic::STEEL);
    let (big_a, big_b) = (0.5 / r0, 0.5 * (1.0 / rw + 1.0 / rr));
    let h = hertz(big_a, big_b, n, e_star).unwrap();
    let gap = PlaneGap::new(
        &arc(ProfileKind::Wheel, rw),
        &arc(ProfileKind::Rail, rr),
        &point(r0, rw, rr),
        None,
    )
    .unwrap();
    let eps = VirtualPenetration::of(big_a, big_b).unwrap();
    let patch = patch_for_force(&gap, eps, n, e_star, h.approach).unwrap();
    (h, patch)
}

/// A toroidal pair — a wheel of rolling radius 460 mm and lateral radius
/// 500 mm on a 300 mm rail crown, 100 kN — gives Hertz's ellipse: area,
/// semi-axes and peak pressure within 3 % (the patch's and the exact
/// half-space solution's alike).
#[test]
fn a_toroidal_pair_gives_hertz() {
    let (r0, rw, rr, n) = (0.46, 0.5, 0.3, 100e3);
    let e_star = contact_modulus(Elastic::STEEL, Elastic::STEEL);
    let (big_a, big_b) = (0.5 / r0, 0.5 * (1.0 / rw + 1.0 / rr));
    let h = hertz(big_a, big_b, n, e_star).unwrap();
    let p = point(r0, rw, rr);
    let gap = PlaneGap::new(
        &arc(ProfileKind::Wheel, rw),
        &arc(ProfileKind::Rail, rr),
        &p,
        None,
    )
    .unwrap();
    let eps = VirtualPenetration::of(big_a, big_b).unwrap();
    let kp = patch_for_force(&gap, eps, n, e_star, h.approach).unwrap();
    let hertz_area = std::f64::consts::PI * h.a * h.b;
    println!(
        "Hertz a {:.3} b {:.3} mm, {:.1} mm², {:.0} MPa, δ {:.1} µm; patch a {:.3} b {:.3} mm, {:.1} mm², {:.0} MPa, δ {:.1} µm; ε {:.3} / {:.3}",
        h.a * 1e3,
        h.b * 1e3,
        hertz_area * 1e6,
        h.p0 / 1e6,
        h.approach * 1e6,
        kp.half_length() * 1e3,
        kp.half_width() * 1e3,
        kp.area() * 1e6,
        kp.pmax() / 1e6,
        kp.approach * 1e6,
        eps.longitudinal,
        eps.lateral
    );
    let near = |what: &str, ours: f64, theirs: f64| {
        assert!(
            (ours / theirs - 1.0).abs() < 0.03,
            "{what}: {ours} vs Hertz {theirs}"
        );
    };
    near("area", kp.area(), hertz_area);
    near("pmax", kp.pmax(), h.p0);
    near("half-length", kp.half_length(), h.a);
    near("half-width", kp.half_width(), h.b);
    near("approach", kp.approach, h.approach);
    let (nx, ny) = (48, 48);
    let (dx, dy) = (2.4 * h.a / nx as f64, 2.4 * h.b / ny as f64);
    let exact = half_space::solve(
        |x, y| big_a * x * x + big_b * y * y,
        (nx, ny),
        (dx, dy),
        (-1.2 * h.a + 0.5 * dx, -1.2 * h.b + 0.5 * dy),
        n,
        e_star,
    )
    .unwrap();
    println!(
        "exact a {:.3} b {:.3} mm, {:.1} mm², {:.0} MPa, δ {:.1} µm",
        exact.half_length() * 1e3,
        exact.half_width() * 1e3,
        exact.area() * 1e6,
        exact.pmax() / 1e6,
        exact.approach * 1e6
    );
    near("exact area", exact.area(), hertz_area);
    near("exact pmax", exact.pmax(), h.p0);
    near("exact approach", exact.approach, h.approach);
}

/// The S1002 wheel on 60E1 rails at 1:40 (standard gauge, 1360 mm back to
/// back, 460 mm radius), 100 kN on the left wheel, from the tread to flange
/// contact: the non-Hertzian patch, Hertz's ellipse and the exact
/// half-space solution on the same undeformed gap. Where the gap is near a
/// quadric (4, 6 and 7 mm) the patch's area and peak pressure are within
/// 5 % of the exact ones (the exact grid resolves about 3 %); where it is
/// not (the wide tread patches at 1 and 2 mm, the flange root at 5 mm) the
/// patch is nearer the exact area and width than Hertz's ellipse (at 1 mm
/// 164 against 178 mm², Hertz 89), and within 35 % of its area. Centred,
/// the tread's two points lie within one interpenetration: one patch,
/// within 5 % of the exact area (195 against 190 mm²).
#[test]
fn s1002_on_60e1_against_the_exact_solution() {
    use railwear::contact::geometry::{ContactSearch, SearchParameters};
    use railwear::contact::patches::{NormalModel, PatchSummary};
    let (ws, track) = s1002_pair();
    let search = ContactSearch::new(&ws, &track, SearchParameters::default()).unwrap();
    let show = |p: &PatchSummary| {
        format!(
            "{:5.1} mm² {:5.2} × {:5.2} mm {:5.0} MPa",
            p.area * 1e6,
            p.half_length * 1e3,
            p.half_width * 1e3,
            p.pmax / 1e6
        )
    };
    let off = |p: f64, q: f64| (p / q - 1.0).abs();
    let centred = search.solve(0.0).unwrap();
    let merged = |m| left_patches(&ws, &track, &centred, m);
    let (kp, exact) = (merged(NormalModel::NonHertzian), merged(NormalModel::Exact));
    assert_eq!((kp.len(), exact.len()), (1, 1), "{kp:?}");
    assert!(
        off(kp[0].area, exact[0].area) < 0.05,
        "{} vs {}",
        show(&kp[0]),
        show(&exact[0])
    );
    for (y_mm, elliptic) in [
        (1.0, false),
        (2.0, false),
        (4.0, true),
        (5.0, false),
        (6.0, true),
        (7.0, true),
    ] {
        let c = search.solve(y_mm * 1e-3).unwrap();
        let solve = |m| left_patches(&ws, &track, &c, m);
        let (h, kp, exact) = (
            solve(NormalModel::Hertz),
            solve(NormalModel::NonHertzian),
            solve(NormalModel::Exact),
        );
        // The touching point's patch (at 5 mm the flange root's, beside a tread patch).
        let (h, kp, exact) = (&h[0], &kp[0], &exact[0]);
        println!(
            "y {y_mm:3.1} mm δ {:.3} rad N {:5.1} kN | exact {} | patch {} | Hertz {}",
            h.point.contact_angle,
            kp.normal_force / 1e3,
            show(exact),
            show(kp),
            show(h)
        );
        if elliptic {
            assert!(
                off(kp.area, exact.area) < 0.05,
                "{y_mm} mm: area {}",
                show(kp)
            );
            assert!(
                off(kp.pmax, exact.pmax) < 0.05,
                "{y_mm} mm: pmax {}",
                show(kp)
            );
        } else {
            assert!(
                off(kp.area, exact.area) < off(h.area, exact.area),
                "{y_mm} mm: area"
            );
            assert!(
                off(kp.half_width, exact.half_width) < off(h.half_width, exact.half_width),
                "{y_mm} mm: width"
            );
            assert!(
                off(kp.area, exact.area) < 0.35,
                "{y_mm} mm: area {}",
                show(kp)
            );
        }
    }
}

/// FASTSIM on the non-Hertzian patch of the toroidal pair (Hertz's ellipse
/// as its strips) gives FASTSIM's forces on that ellipse: Fx, Fy within
/// 2 % of the largest of them and Mz within 3 % of the largest spin
/// moment, from the linear range to full slip, with and without spin, with
/// either traction bound; in full slip (pure creepage 0.1) |F| = μN within 1 %; the elements'
/// frictional power sums to the ellipse's within 3 %.
#[test]
fn fastsim_on_the_patch_of_a_toroidal_pair_is_fastsim_on_its_ellipse() {
    use railwear::contact::CreepInput;
    use railwear::contact::fastsim::{
        FastsimParameters, TractionBound, fastsim_field, fastsim_on_patch,
    };
    let (n, mu) = (100e3, 0.3);
    let (h, patch) = toroidal(n);
    let (g, nu) = (Elastic::STEEL.shear_modulus(), Elastic::STEEL.poisson);
    let sq = (h.a * h.b).sqrt();
    for bound in [TractionBound::Parabolic, TractionBound::Elliptic] {
        let params = FastsimParameters {
            nx: 40,
            ny: 80,
            bound,
            ..FastsimParameters::default()
        };
        for scale in [1e-5, 1e-4, 1e-3, 1e-2, 1e-1] {
            for (cksi, ceta, cphi) in [
                (scale, 0.0, 0.0),
                (0.0, scale, 0.0),
                (0.3 * scale, -scale, scale / sq),
            ] {
                let input = CreepInput {
                    a: h.a,
                    b: h.b,
                    fn_: n,
                    mu,
                    cksi,
                    ceta,
                    cphi,
                    g,
                    nu,
                };
                let (ellipse, elements) = fastsim_field(&input, &params, 1.0);
                let ellipse_power: f64 = elements.iter().map(|e| e.power_density * e.area).sum();
                let mut power = 0.0;
                let ours =
                    fastsim_on_patch(&patch, [cksi, ceta, cphi], mu, g, nu, &params, 1.0, |e| {
                        power += e.power_density * e.area
                    });
                let largest = ellipse.fx.abs().max(ellipse.fy.abs());
                let what = format!(
                    "{bound:?} ξ {cksi:.0e} η {ceta:.0e} φ {cphi:.2e}: {ours:?} vs {ellipse:?}"
                );
                assert!((ours.fx - ellipse.fx).abs() < 0.02 * largest, "{what}");
                assert!((ours.fy - ellipse.fy).abs() < 0.02 * largest, "{what}");
                if cphi != 0.0 {
                    assert!(
                        (ours.mz - ellipse.mz).abs() < 0.03 * ellipse.mz.abs(),
                        "{what}"
                    );
                }
                assert!(
                    (power / ellipse_power - 1.0).abs() < 0.03,
                    "{what}: power {power} vs {ellipse_power}"
                );
                if scale >= 1e-1 && cphi == 0.0 {
                    let f = ours.fx.hypot(ours.fy);
                    assert!((f / (mu * n) - 1.0).abs() < 0.01, "{what}");
                }
            }
        }
    }
}

/// The S1002 wheelset (1 360 mm flange backs, 460 mm radius) on 60E1 rails
/// at 1:40, 1 435 mm gauge.
fn s1002_pair() -> (
    railwear::contact::geometry::Wheelset,
    railwear::contact::geometry::Track,
) {
    use railwear::contact::geometry::{Track, Wheelset};
    use railwear::profile::rail::RailHead;
    (
        Wheelset::symmetric(railwear::profile::s1002::s1002(), 1.36, 0.46),
        Track::symmetric(RailHead::Uic60.inclined(Some(40.0)).unwrap(), 1.435),
    )
}

/// The left wheel's patches of the pair at contact `c` under 100 kN, by `model`.
fn left_patches(
    ws: &railwear::contact::geometry::Wheelset,
    track: &railwear::contact::geometry::Track,
    c: &railwear::contact::geometry::WheelsetContact,
    model: railwear::contact::patches::NormalModel,
) -> Vec<railwear::contact::patches::PatchSummary> {
    use railwear::contact::Side;
    use railwear::contact::patches::wheel_patches;
    wheel_patches(
        &ws.left,
        &track.left,
        c.side(Side::Left),
        100e3,
        model,
        Elastic::STEEL,
    )
    .unwrap()
}

/// The left wheel's touching point of [`s1002_pair`] at wheelset shift
/// `y` [m], with its second point.
fn s1002_point(y: f64) -> (Profile, Profile, ContactPoint, Option<ContactPoint>) {
    use railwear::contact::Side;
    use railwear::contact::geometry::{ContactSearch, SearchParameters};
    let (ws, track) = s1002_pair();
    let search = ContactSearch::new(&ws, &track, SearchParameters::default()).unwrap();
    let c = *search.solve(y).unwrap().side(Side::Left);
    (ws.left.clone(), track.left.clone(), c.primary, c.secondary)
}

/// The force law tabulated at √2 steps of the approach (what the wear
/// loop uses) gives the patch that bisection on Kik & Piotrowski's
/// displacement condition gives, from a third to three times the force
/// it was tabulated at, on the S1002/60E1 tread (1 mm of shift) and flange
/// root (5 mm): area and half-width within 1 % (or a strip), approach
/// within 0.5 %.
#[test]
fn the_tabulated_force_law_gives_the_bisected_patch() {
    use railwear::contact::non_hertzian::{PatchLaw, STRIP_WIDTH};
    use railwear::contact::patches::curvatures;
    let e_star = contact_modulus(Elastic::STEEL, Elastic::STEEL);
    for y_mm in [1.0, 5.0] {
        let (wheel, rail, p, second) = s1002_point(y_mm * 1e-3);
        let gap = PlaneGap::new(&wheel, &rail, &p, second.as_ref()).unwrap();
        let (big_a, big_b) = curvatures(&p);
        let eps = VirtualPenetration::of(big_a, big_b).unwrap();
        let reference = hertz(big_a, big_b, 100e3, e_star).unwrap().approach;
        let law = PatchLaw::new(gap.clone(), eps, e_star, reference).unwrap();
        for n in [33e3, 100e3, 300e3] {
            let tabulated = law.patch(n).unwrap();
            let bisected = patch_for_force(&gap, eps, n, e_star, reference).unwrap();
            let what = format!(
                "{y_mm} mm, {:.0} kN: {:.1} vs {:.1} mm², half-width {:.2} vs {:.2} mm, δ {:.2} vs {:.2} µm",
                n / 1e3,
                tabulated.area() * 1e6,
                bisected.area() * 1e6,
                tabulated.half_width() * 1e3,
                bisected.half_width() * 1e3,
                tabulated.approach * 1e6,
                bisected.approach * 1e6
            );
            println!("{what}");
            assert!(
                (tabulated.area() / bisected.area() - 1.0).abs() < 0.01,
                "{what}"
            );
            assert!(
                (tabulated.half_width() - bisected.half_width()).abs()
                    < (0.01 * bisected.half_width()).max(STRIP_WIDTH),
                "{what}"
            );
            assert!(
                (tabulated.approach / bisected.approach - 1.0).abs() < 0.005,
                "{what}"
            );
            assert!((tabulated.normal_force / n - 1.0).abs() < 1e-12, "{what}");
        }
    }
}

/// The wear loop's choice of patch: the toroidal pair's patch and the
/// S1002/60E1 tread at 4 mm of shift count as elliptic (within 5 % of
/// Hertz's ellipse in area, half-width and centre: `auto` keeps them on
/// it whole); the tread at 1 mm (exact area twice Hertz's) and the flange
/// root at 5 mm depart by over 15 % (`auto` moves them whole).
#[test]
fn the_flange_root_and_a_conformal_tread_depart_from_the_ellipse() {
    use railwear::contact::patches::curvatures;
    use railwear::fleet::wear_loop::{DEPARTURE, DEPARTURE_BAND, departure, patch_share};
    let e_star = contact_modulus(Elastic::STEEL, Elastic::STEEL);
    let n = 100e3;
    let (h, torus) = toroidal(n);
    let torus_departure = departure(&torus, h.a, h.b);
    println!("torus: departure {torus_departure:.3}");
    assert!(
        torus_departure < DEPARTURE - DEPARTURE_BAND / 2.0,
        "{torus:?}"
    );
    assert_eq!(patch_share(torus_departure), 0.0);
    for (y_mm, far) in [(1.0, true), (4.0, false), (5.0, true)] {
        let (wheel, rail, p, second) = s1002_point(y_mm * 1e-3);
        let gap = PlaneGap::new(&wheel, &rail, &p, second.as_ref()).unwrap();
        let (big_a, big_b) = curvatures(&p);
        let h = hertz(big_a, big_b, n, e_star).unwrap();
        let eps = VirtualPenetration::of(big_a, big_b).unwrap();
        let kp = patch_for_force(&gap, eps, n, e_star, h.approach).unwrap();
        let d = departure(&kp, h.a, h.b);
        println!(
            "{y_mm} mm: departure {d:.3}; patch {:.1} mm², half-width {:.2} mm, centre {:+.2} mm; Hertz {:.1} mm², b {:.2} mm",
            kp.area() * 1e6,
            kp.half_width() * 1e3,
            kp.centre() * 1e3,
            std::f64::consts::PI * h.a * h.b * 1e6,
            h.b * 1e3
        );
        let whole = if far { 1.0 } else { 0.0 };
        assert_eq!(patch_share(d), whole, "{y_mm} mm: departure {d}");
    }
}

/// The wear strips of the toroidal pair's non-Hertzian patch (FASTSIM on
/// its own strips, binned onto 20 across its span) are those of FASTSIM on
/// Hertz's ellipse: the span ±b within 2 % about the contact point, the
/// worn mass per metre within 3 % by BRR and by USFD, and the strips'
/// mass centroid within 3 % of b of the ellipse's, with lateral creepage
/// and spin (an asymmetric distribution).
#[test]
fn patch_strips_of_a_toroidal_pair_are_the_ellipses() {
    use railwear::contact::CreepInput;
    use railwear::contact::fastsim::FastsimParameters;
    use railwear::contact::kalker::KalkerCoefficients;
    use railwear::wear::law::WearLaw;
    use railwear::wear::strips::{patch_strip_wear, strip_wear};
    let n = 100e3;
    let (h, patch) = toroidal(n);
    let input = CreepInput {
        a: h.a,
        b: h.b,
        fn_: n,
        mu: 0.3,
        cksi: 1e-3,
        ceta: -2e-3,
        cphi: 0.5,
        g: Elastic::STEEL.shear_modulus(),
        nu: Elastic::STEEL.poisson,
    };
    let grid = FastsimParameters {
        nx: 20,
        ny: 20,
        ..FastsimParameters::default()
    };
    let kalker = KalkerCoefficients::new(h.a, h.b, input.nu);
    let centroid = |mass: &[f64], offset: f64, half: f64| {
        let k = mass.len() as f64;
        let total: f64 = mass.iter().sum();
        mass.iter()
            .enumerate()
            .map(|(j, m)| m * (offset - half + (j as f64 + 0.5) * 2.0 * half / k))
            .sum::<f64>()
            / total
    };
    for law in [WearLaw::Brr, WearLaw::Usfd] {
        let (mut p0, mut m0) = (vec![0.0; 20], vec![0.0; 20]);
        strip_wear(&input, &kalker, &grid, &law, 20.0, &mut p0, &mut m0);
        let (mut p1, mut m1) = (vec![0.0; 20], vec![0.0; 20]);
        let span = patch_strip_wear(&patch, &input, &grid, &law, 20.0, &mut p1, &mut m1);
        let (total0, total1) = (m0.iter().sum::<f64>(), m1.iter().sum::<f64>());
        let (c0, c1) = (
            centroid(&m0, 0.0, h.b),
            centroid(&m1, span.offset, span.half_width),
        );
        let what = format!(
            "{law:?}: span {:+.3} ± {:.3} mm vs ±{:.3}; mass {total1:.3e} vs {total0:.3e} kg/m; centroid {:+.3} vs {:+.3} mm",
            span.offset * 1e3,
            span.half_width * 1e3,
            h.b * 1e3,
            c1 * 1e3,
            c0 * 1e3
        );
        println!("{what}");
        assert!(span.offset.abs() < 0.02 * h.b, "{what}");
        assert!((span.half_width / h.b - 1.0).abs() < 0.02, "{what}");
        assert!((total1 / total0 - 1.0).abs() < 0.03, "{what}");
        assert!((c1 - c0).abs() < 0.03 * h.b, "{what}");
        assert!(
            (c0.abs()) > 0.02 * h.b,
            "{what}: the case is not asymmetric"
        );
    }
}

/// The standard pass (the laden two-axle wagon through an R 300 m curve)
/// with its wear samples on the patches the profiles make: under `auto`
/// the samples whose non-Hertzian patch departs from the ellipse by over
/// 15 % move onto it whole (13 731 of 27 930), those between 5 and 15 %
/// are split (13 515; the ellipse's share keeps its strips, scaled), the
/// others keep theirs. The mass laid on patches (the same creepages and
/// force on a patch of another shape) stays within 10 % of what those
/// shares wore on their ellipses (measured +4.6 %, the pass +3.3 %), though not
/// sample by sample: spin's work grows with the patch's width, and a
/// conformal tread's patch (exact area twice Hertz's) wears up to 14
/// times its ellipse at the small creepages of a tread. On the CPU
/// distribution every moved strip's area lands on the wheel grid (the
/// total area is the strips' mass over ρ 2π r, to 1e-9) and on the rail,
/// and within the patch's span on the profile.
#[test]
fn the_standard_pass_wears_on_its_patches() {
    use railwear::backend::{Backend, CpuBackend};
    use railwear::fleet::wear_loop::{WearPatches, reshape_samples};
    use railwear::kernels::distribute_wear::{WearBatch, WearSurfaces};
    use railwear::pass::StripLayout;
    use railwear::pass::standard::StandardPass;
    use railwear::profile::s1002::s1002;
    use railwear::wear::distribute::{GRID_STEP, Heights, LateralGrid, wheel_area_per_metre};
    use railwear::wear::law::{STEEL_DENSITY, WearLaw};
    let standard = StandardPass::new().unwrap();
    let ellipse = standard.setup().unwrap().run(&standard.params).unwrap();
    let wheel = s1002();
    let wheels = [wheel.clone(), wheel.clone()];
    let track = &standard.track;
    let mut passes = vec![ellipse.clone()];
    reshape_samples(
        &wheels,
        [&track.left, &track.right],
        &mut passes,
        WearPatches::Auto,
        standard.params.wear_grid,
        WearLaw::Brr,
    );
    let after = &passes[0].wear_samples;
    let before = &ellipse.wear_samples;
    let mass = |s: &railwear::pass::WearSample| s.strip_mass.iter().sum::<f64>();
    // Each sample's share on its patch: whole where it moved, the rest of its weight where it was split.
    let shares: Vec<f64> = before
        .iter()
        .zip(after)
        .map(|(e, p)| match p.layout {
            StripLayout::Patch { .. } => 1.0,
            StripLayout::Ellipse => 1.0 - p.weight / e.weight,
        })
        .collect();
    let whole = shares.iter().filter(|&&x| x == 1.0).count();
    let split: Vec<usize> = (0..before.len())
        .filter(|&i| shares[i] > 0.0 && shares[i] < 1.0)
        .collect();
    assert_eq!(after.len(), before.len() + split.len());
    // A split sample's ellipse share keeps its strips, scaled.
    for &i in &split {
        let kept = mass(&after[i]) / mass(&before[i]);
        assert!(
            (kept - (1.0 - shares[i])).abs() < 1e-12,
            "{kept} {}",
            shares[i]
        );
    }
    let on_patch: Vec<_> = after
        .iter()
        .filter(|p| matches!(p.layout, StripLayout::Patch { .. }))
        .collect();
    let m_patch: f64 = on_patch.iter().map(|p| mass(p)).sum();
    let m_ellipse: f64 = before.iter().zip(&shares).map(|(e, x)| x * mass(e)).sum();
    let largest = before
        .iter()
        .zip(after)
        .filter(|(_, p)| matches!(p.layout, StripLayout::Patch { .. }))
        .map(|(e, p)| mass(p) / mass(e))
        .fold(0.0, f64::max);
    let total: (f64, f64) = (before.iter().map(mass).sum(), after.iter().map(mass).sum());
    println!(
        "of {} samples {whole} on non-Hertzian patches whole, {} split; the patches' mass {:.3e} vs {:.3e} kg/m on the ellipse (largest ratio of a whole sample {:.1}); the pass's {:.3e} vs {:.3e}",
        before.len(),
        split.len(),
        m_patch,
        m_ellipse,
        largest,
        total.1,
        total.0
    );
    assert!(whole > 0 && whole + split.len() < before.len());
    assert!((m_patch / m_ellipse - 1.0).abs() < 0.10);
    assert!((total.1 / total.0 - 1.0).abs() < 0.10);
    // Each moved sample alone on the CPU distribution.
    let surfaces = WearSurfaces {
        wheel_heights: [Heights::new(&wheel), Heights::new(&wheel)],
        rail_heights: [Heights::new(&track.left), Heights::new(&track.right)],
        wheel_grid: LateralGrid::covering(&wheel, GRID_STEP),
        rail_grids: [
            LateralGrid::covering(&track.left, GRID_STEP),
            LateralGrid::covering(&track.right, GRID_STEP),
        ],
    };
    for p in on_patch.iter().step_by(on_patch.len().div_ceil(40)) {
        let batch = WearBatch {
            surfaces: &surfaces,
            passes: vec![(vec![*p], 1.0)],
        };
        let grids = CpuBackend.distribute_wear(&batch).unwrap();
        let w = &grids[0].wheels[p.side as usize];
        let expected = wheel_area_per_metre(mass(p), p.rolling_radius);
        assert!((w.total() / expected - 1.0).abs() < 1e-9);
        let rail = &grids[0].rails[p.side as usize];
        assert!((rail.total() / (mass(p) / STEEL_DENSITY) - 1.0).abs() < 1e-9);
        let StripLayout::Patch { offset } = p.layout else {
            unreachable!()
        };
        // The span on the profile: the lateral axis is the track's, the right wheel's profile y reversed.
        let direction = if p.side as usize == 0 { 1.0 } else { -1.0 };
        let cos = p.contact_angle.cos().abs();
        let (lo, hi) = {
            let a = p.y_wheel + direction * (offset - p.b) * cos;
            let b = p.y_wheel + direction * (offset + p.b) * cos;
            (a.min(b) - GRID_STEP, a.max(b) + GRID_STEP)
        };
        let outside: f64 = w
            .area
            .iter()
            .enumerate()
            .filter(|(i, _)| !(lo..=hi).contains(&w.grid.y(*i)))
            .map(|(_, a)| a)
            .sum();
        assert!(outside <= 1e-12 * w.total(), "{outside:e} outside the span");
    }
}
