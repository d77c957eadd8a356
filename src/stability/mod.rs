//! Linear stability on straight track: the lateral and yaw motion of every
//! body of a vehicle file, linearised about the centred run, with the
//! wheel–rail contact reduced to an equivalent conicity and Kalker's
//! linear creep coefficients (Wickens' wheelset model; Knothe & Stichel,
//! *Rail Vehicle Dynamics*, ch. 7). Per wheelset, at speed V, with l the
//! contact points' half distance and r0 the rolling radius:
//!
//! `F_y = −2 f22 (ẏ/V − ψ) − f23 Σφ − k_g y`,
//! `M_z = −2 f11 (l² ψ̇/V + l λ y / r0) + 2 f23 (ẏ/V − ψ) − f33 Σφ`,
//! `Σφ = 2 ψ̇/V + φ_y y`,
//!
//! with f11 = G a b C11, f22 = G a b C22, f23 = G (ab)^1.5 C23,
//! f33 = G (ab)² C33 at the static load, λ the equivalent conicity, k_g
//! the gravitational stiffness `d/dy Q (tan δ_L − tan δ_R)` and φ_y the
//! slope of the wheels' summed spin from their contact angles
//! `−(sin δ_L − sin δ_R)/r0` — the same terms as the time-domain model of
//! `crate::pass` at small creepage. Where the contact comes from profiles,
//! λ, k_g and φ_y are the secants over ± the amplitude (EN 15302's 3 mm by
//! default): a quasi-linearisation whose critical speed is that of a
//! disturbance of that size. The suspension is the vehicle file's, as in
//! a pass, its friction elements linearised about stick (the slope F_c/v0
//! of their regularisation, `vehicle::FRICTION_VELOCITY`). The eigenvalues of the first-order system (nalgebra's Schur
//! decomposition) give each mode's frequency and damping; the linear
//! critical speed is the lowest speed where a mode's damping reaches 0.

pub mod nonlinear;

use crate::contact::Side;
use crate::contact::conicity::{KinematicWheelset, equivalent_conicity};
use crate::error::{Error, Result, check_range};
use crate::pass::PassContact;
use crate::vehicle::Vehicle;
use nalgebra::DMatrix;

/// The linearised wheel–rail contact of one wheelset (both wheels).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearContact {
    /// Equivalent conicity λ [-].
    pub conicity: f64,
    /// Half the lateral distance between the contact points l [m].
    pub half_distance: f64,
    /// Rolling radius of the centred wheelset r0 [m].
    pub rolling_radius: f64,
    /// Longitudinal creep coefficient of one wheel f11 = G a b C11 [N].
    pub f11: f64,
    /// Lateral creep coefficient f22 = G a b C22 [N].
    pub f22: f64,
    /// Lateral–spin coefficient f23 = G (ab)^1.5 C23 [N m].
    pub f23: f64,
    /// Spin coefficient f33 = G (ab)² C33 [N m²].
    pub f33: f64,
    /// Gravitational stiffness of the wheelset k_g [N/m].
    pub gravitational_stiffness: f64,
    /// Slope of the two wheels' summed spin creepage with the shift φ_y [1/m²].
    pub spin_slope: f64,
}

/// EN 15302's amplitude for the equivalent conicity [m].
pub const EN15302_AMPLITUDE: f64 = 3e-3;

impl LinearContact {
    /// The linearised contact of `contact` (a wheelset on its track) at static wheel load
    /// `load` [N], its conicity and contact-angle terms the secants over ± `amplitude` [m].
    pub fn from_contact(contact: &PassContact, load: f64, amplitude: f64) -> Result<Self> {
        check_range("wheel load [N]", load, 1e3, 1e6, "1 kN to 1 MN")?;
        check_range("amplitude [m]", amplitude, 1e-4, 0.01, "0.1 to 10 mm")?;
        let model = contact.model();
        let centre = model.wheel(0.0, Side::Left).primary;
        let half_distance = centre.point.y_track.abs();
        let rolling_radius = contact.nominal_radius();
        let conicity = equivalent_conicity(
            contact.delta_r(),
            amplitude,
            KinematicWheelset {
                e0: half_distance,
                r0: rolling_radius,
            },
        )?
        .conicity;
        // Q tan δ summed with the sign of the lateral force it gives (−σ), and Σ −σ sin δ / r0.
        let sums = |y: f64| {
            Side::BOTH.iter().fold((0.0, 0.0), |(f, phi), &side| {
                let d = model.wheel(y, side).primary.point.contact_angle;
                (
                    f - side.sign() * load * d.tan(),
                    phi - side.sign() * d.sin() / rolling_radius,
                )
            })
        };
        let (plus, minus) = (sums(amplitude), sums(-amplitude));
        let k = load.cbrt();
        let (a, b) = (centre.a1 * k, centre.b1 * k);
        let ab = a * b;
        let g = model.g;
        let c = &centre.kalker;
        Ok(Self {
            conicity,
            half_distance,
            rolling_radius,
            f11: g * ab * c.c11,
            f22: g * ab * c.c22,
            f23: g * ab.powf(1.5) * c.c23,
            f33: g * ab * ab * c.c33,
            gravitational_stiffness: -(plus.0 - minus.0) / (2.0 * amplitude),
            spin_slope: (plus.1 - minus.1) / (2.0 * amplitude),
        })
    }
}

/// One eigenmode at one speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mode {
    /// Real part of the eigenvalue [1/s].
    pub growth: f64,
    /// Imaginary part [rad/s] (≥ 0; real modes 0).
    pub angular_frequency: f64,
    /// Damping ratio −Re/|λ| [-] (negative: unstable).
    pub damping_ratio: f64,
    /// Wavelength along the track 2πV/ω [m] (infinite for a real mode).
    pub wavelength: f64,
}

/// The linearised vehicle: its free bodies' lateral and yaw freedoms.
#[derive(Debug, Clone)]
pub struct LinearVehicle {
    /// Mass and yaw inertia of each freedom [kg, kg m²].
    inertia: Vec<f64>,
    /// Suspension stiffness K_s and damping C_s over the freedoms.
    stiffness: DMatrix<f64>,
    damping: DMatrix<f64>,
    /// Freedom index of each wheelset's y (its ψ follows).
    wheelsets: Vec<usize>,
    contact: LinearContact,
}

impl LinearVehicle {
    /// The linearised `vehicle` with every wheelset on `contact`.
    pub fn new(vehicle: &Vehicle, contact: LinearContact) -> Result<Self> {
        // Freedoms: y then ψ of every body not guided.
        let mut index = vec![None; vehicle.bodies.len()];
        let mut inertia = Vec::new();
        for (i, b) in vehicle.bodies.iter().enumerate() {
            if !b.guided {
                index[i] = Some(inertia.len());
                inertia.extend([b.mass, b.yaw_inertia]);
            }
        }
        let n = inertia.len();
        let mut stiffness = DMatrix::zeros(n, n);
        let mut damping = DMatrix::zeros(n, n);
        for c in &vehicle.connections {
            // Δy = y_c − y_p − d ψ_p and Δψ = ψ_c − ψ_p: the stage's forces on
            // both bodies are −(k Δ + c Δ̇) along these same vectors (pass::model).
            let d = vehicle.bodies[c.child].x - vehicle.bodies[c.parent].x;
            let mut lateral = vec![0.0; n];
            let mut yaw = vec![0.0; n];
            if let Some(j) = index[c.child] {
                lateral[j] += 1.0;
                yaw[j + 1] += 1.0;
            }
            if let Some(j) = index[c.parent] {
                lateral[j] -= 1.0;
                lateral[j + 1] -= d;
                yaw[j + 1] -= 1.0;
            }
            // Friction about stick: the regularisation's slope F_c / v0.
            let (cy, c_yaw) = c.linear_damping();
            for r in 0..n {
                for s in 0..n {
                    let (ll, yy) = (lateral[r] * lateral[s], yaw[r] * yaw[s]);
                    stiffness[(r, s)] += c.ky * ll + c.k_yaw * yy;
                    damping[(r, s)] += cy * ll + c_yaw * yy;
                }
            }
        }
        let wheelsets = vehicle
            .wheelsets
            .iter()
            .map(|&i| {
                index[i].ok_or_else(|| Error::Input {
                    file: vehicle.name.clone(),
                    line: 0,
                    field: "wheelset".into(),
                    message: "a wheelset is guided; only frames and bodies may be".into(),
                })
            })
            .collect::<Result<_>>()?;
        Ok(Self {
            inertia,
            stiffness,
            damping,
            wheelsets,
            contact,
        })
    }

    /// The first-order system matrix at `speed` [m/s]: ẋ = A x with x = (q, q̇).
    pub fn system(&self, speed: f64) -> DMatrix<f64> {
        let n = self.inertia.len();
        let mut k = self.stiffness.clone();
        let mut c = self.damping.clone();
        let w = &self.contact;
        let v = speed;
        let (l, r0) = (w.half_distance, w.rolling_radius);
        for &j in &self.wheelsets {
            let (y, p) = (j, j + 1);
            // F = −K q − C q̇ from the creep and gravity terms of the module doc.
            k[(y, y)] += w.gravitational_stiffness + w.f23 * w.spin_slope;
            k[(y, p)] += -2.0 * w.f22;
            k[(p, y)] += 2.0 * w.f11 * l * w.conicity / r0 + w.f33 * w.spin_slope;
            k[(p, p)] += 2.0 * w.f23;
            c[(y, y)] += 2.0 * w.f22 / v;
            c[(y, p)] += 2.0 * w.f23 / v;
            c[(p, y)] += -2.0 * w.f23 / v;
            c[(p, p)] += 2.0 * (w.f11 * l * l + w.f33) / v;
        }
        let mut a = DMatrix::zeros(2 * n, 2 * n);
        for r in 0..n {
            a[(r, n + r)] = 1.0;
            for s in 0..n {
                a[(n + r, s)] = -k[(r, s)] / self.inertia[r];
                a[(n + r, n + s)] = -c[(r, s)] / self.inertia[r];
            }
        }
        a
    }

    /// Every mode at `speed` [m/s], least damped first (complex pairs once).
    pub fn modes(&self, speed: f64) -> Result<Vec<Mode>> {
        check_range("speed [m/s]", speed, 0.1, 200.0, "0.1 to 200 m/s")?;
        let a = self.system(speed);
        let schur = nalgebra::linalg::Schur::try_new(a, 1e-12, 10_000).ok_or_else(|| {
            Error::Simulation(format!("the eigenvalues at {speed} m/s did not converge"))
        })?;
        let mut modes: Vec<Mode> = schur
            .complex_eigenvalues()
            .iter()
            .filter(|z| z.im >= 0.0)
            .map(|z| {
                let norm = z.norm().max(f64::MIN_POSITIVE);
                Mode {
                    growth: z.re,
                    angular_frequency: z.im,
                    damping_ratio: -z.re / norm,
                    wavelength: if z.im > 0.0 {
                        std::f64::consts::TAU * speed / z.im
                    } else {
                        f64::INFINITY
                    },
                }
            })
            .collect();
        modes.sort_by(|a, b| a.damping_ratio.total_cmp(&b.damping_ratio));
        Ok(modes)
    }

    /// The least damping ratio of the oscillatory modes at `speed` [m/s]
    /// (a real mode that grows counts as −1).
    pub fn least_damping(&self, speed: f64) -> Result<f64> {
        Ok(self
            .modes(speed)?
            .iter()
            .map(|m| {
                if m.angular_frequency > 1e-6 {
                    m.damping_ratio
                } else if m.growth > 1e-9 {
                    -1.0
                } else {
                    f64::INFINITY
                }
            })
            .fold(f64::INFINITY, f64::min))
    }

    /// The linear critical speed [m/s]: the lowest speed in `from..=to`
    /// where a mode's damping reaches zero (scanned in `step`, then
    /// bisected to 1 mm/s); `None` if stable over the whole range.
    pub fn critical_speed(&self, from: f64, to: f64, step: f64) -> Result<Option<f64>> {
        check_range("speed step [m/s]", step, 1e-3, 10.0, "1 mm/s to 10 m/s")?;
        let mut lo = from;
        if self.least_damping(lo)? <= 0.0 {
            return Ok(Some(lo));
        }
        while lo < to {
            let hi = (lo + step).min(to);
            if self.least_damping(hi)? <= 0.0 {
                let (mut a, mut b) = (lo, hi);
                while b - a > 1e-3 {
                    let m = 0.5 * (a + b);
                    if self.least_damping(m)? <= 0.0 {
                        b = m;
                    } else {
                        a = m;
                    }
                }
                return Ok(Some(b));
            }
            lo = hi;
        }
        Ok(None)
    }
}

/// Klingel's kinematic wavelength [m] of a free wheelset, `2π √(r0 l / λ)`,
/// or of a rigid bogie of half wheelbase `a` [m], `2π √(r0 l / λ · (1 + a²/l²))`
/// (traction-forces-contact, eqs. 18–19).
pub fn klingel_wavelength(
    rolling_radius: f64,
    half_distance: f64,
    conicity: f64,
    half_wheelbase: f64,
) -> f64 {
    let l = half_distance;
    std::f64::consts::TAU
        * (rolling_radius * l / conicity * (1.0 + (half_wheelbase / l).powi(2))).sqrt()
}
