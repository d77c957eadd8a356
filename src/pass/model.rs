//! The equations of motion of one pass (see the parent module's doc):
//! the time derivative of the state as three named stages (suspension,
//! contact, accelerations), and the classic RK4 step that integrates it.

use super::contact::{WheelsetMotion, creepages, patch_forces, share_load};
use super::{LOAD_TRANSFER_BASE, PassParameters, PassSetup, WheelState};
use crate::GRAVITY;
use crate::contact::Side;
use crate::contact::friction::Friction;

/// Largest time step [s]: the stiffest flange contact of the contact table
/// (about 1000 rad/s for a 2 t wheelset) stays inside RK4's limit of 2.8/ω.
const MAX_STEP: f64 = 2e-3;
/// Time step times the creep-damping rate: 2, inside RK4's real-axis limit of 2.8.
const STEP_FACTOR: f64 = 2.0;

/// What the track gives one wheelset at one instant, whatever its own motion.
struct WheelsetTrack {
    /// Track curvature [1/m].
    curvature: f64,
    /// Lateral positions of the left and right rails [m].
    rail: [f64; 2],
    /// ... and their rates [m/s].
    rail_rate: [f64; 2],
    /// Vertical loads of the left and right wheels [N].
    load: [f64; 2],
    /// Friction of the left and right wheels' contacts.
    friction: [Friction; 2],
}

/// The equations of motion of one pass.
pub(super) struct Model<'s, 'a> {
    setup: &'s PassSetup<'a>,
    params: &'s PassParameters,
    /// Patch evaluations so far (normal and creep problem of one patch).
    pub(super) evaluations: std::cell::Cell<u64>,
    /// Vehicle position at t = 0 [m].
    s0: f64,
    /// Static wheel load [N].
    pub(super) static_load: f64,
    /// Sprung mass per wheelset [kg].
    pub(super) sprung_share: f64,
}

impl<'s, 'a> Model<'s, 'a> {
    pub(super) fn new(setup: &'s PassSetup<'a>, params: &'s PassParameters) -> Self {
        let v = setup.vehicle;
        let x_min = v.bodies.iter().map(|b| b.x).fold(f64::INFINITY, f64::min);
        let n = v.wheelsets.len() as f64;
        let ws_mass: f64 = v.wheelsets.iter().map(|&i| v.bodies[i].mass).sum();
        Self {
            setup,
            params,
            evaluations: std::cell::Cell::new(0),
            s0: -x_min,
            static_load: v.static_wheel_load(),
            sprung_share: (v.mass() - ws_mass) / n,
        }
    }

    /// The time step: inside RK4's stability limit for the creep damping and
    /// the friction dampers about stick, at most MAX_STEP.
    pub(super) fn stable_step(&self) -> f64 {
        let centre = self.setup.contact.wheel(0.0, Side::Left).primary;
        let load = self.static_load;
        let (a, b) = (centre.a1 * load.cbrt(), centre.b1 * load.cbrt());
        // f22 = G a b C22 with C22 ≈ 4 (Kalker, a/b near 1, ν = 0.3).
        let f22 = self.setup.contact.g * a * b * 4.0;
        let m = self
            .setup
            .vehicle
            .wheelsets
            .iter()
            .map(|&i| self.setup.vehicle.bodies[i].mass)
            .fold(f64::INFINITY, f64::min);
        let creep = 2.0 * f22 / (m * self.params.speed);
        // A friction element about stick is a damper of F_c / v0 between its two bodies.
        let v = self.setup.vehicle;
        let friction = v
            .connections
            .iter()
            .filter(|c| c.lateral_friction > 0.0 || c.yaw_friction > 0.0)
            .map(|c| {
                let (cy, c_yaw) = c.linear_damping();
                let inverse = |f: fn(&crate::vehicle::Body) -> f64| {
                    [c.parent, c.child]
                        .iter()
                        .filter(|&&i| !v.bodies[i].guided)
                        .map(|&i| 1.0 / f(&v.bodies[i]))
                        .sum::<f64>()
                };
                (cy * inverse(|b| b.mass)).max(c_yaw * inverse(|b| b.yaw_inertia))
            })
            .fold(0.0, f64::max);
        // Both damp a wheelset on its axlebox friction: their rates add.
        (STEP_FACTOR / (creep + friction)).min(MAX_STEP)
    }

    /// Time derivative of the state `[y, ψ, ẏ, ψ̇]` (per body, positions then velocities);
    /// fills `wheels` with each wheel's contact when asked. Three stages:
    /// the suspension's forces, each wheelset's contact forces, the bodies' accelerations.
    pub(super) fn derivative(
        &self,
        t: f64,
        q: &[f64],
        d: &mut [f64],
        force: &mut [f64],
        mut wheels: Option<&mut Vec<[Option<WheelState>; 2]>>,
    ) {
        let v = self.setup.vehicle;
        let n = v.bodies.len();
        let s_v = self.s0 + self.params.speed * t;
        let (pos, vel) = q.split_at(2 * n);
        self.suspension_forces(s_v, pos, vel, force);
        for (w, &i) in v.wheelsets.iter().enumerate() {
            let track = self.wheelset_track(s_v + v.bodies[i].x, i);
            [force[2 * i], force[2 * i + 1]] = self.contact_forces(
                &track,
                [pos[2 * i], pos[2 * i + 1]],
                [vel[2 * i], vel[2 * i + 1]],
                [force[2 * i], force[2 * i + 1]],
                wheels.as_deref_mut().map(|ws| &mut ws[w]),
            );
        }
        self.accelerations(s_v, vel, force, d);
    }

    /// Stage 1: the lateral force and yaw moment [N, N m] of every
    /// suspension stage on the bodies it joins (linear in the state; the
    /// track's curvature under the stage shifts its neutral position).
    fn suspension_forces(&self, s_v: f64, pos: &[f64], vel: &[f64], force: &mut [f64]) {
        let v = self.setup.vehicle;
        let speed = self.params.speed;
        force.fill(0.0);
        for c in &v.connections {
            let (p, ch) = (c.parent, c.child);
            let d = v.bodies[ch].x - v.bodies[p].x;
            let mid = self
                .setup
                .layout
                .at(s_v + 0.5 * (v.bodies[ch].x + v.bodies[p].x));
            let dy = pos[2 * ch] - (pos[2 * p] + d * pos[2 * p + 1] - 0.5 * mid.curvature * d * d);
            let dpsi = pos[2 * ch + 1] - pos[2 * p + 1] + mid.curvature * d;
            let rate_kappa = speed * mid.curvature_rate;
            let dy_rate = vel[2 * ch] - vel[2 * p] - d * vel[2 * p + 1] + 0.5 * d * d * rate_kappa;
            let dpsi_rate = vel[2 * ch + 1] - vel[2 * p + 1] + d * rate_kappa;
            let (f, m) = c.forces(dy, dpsi, dy_rate, dpsi_rate);
            force[2 * ch] += f;
            force[2 * ch + 1] += m;
            force[2 * p] -= f;
            force[2 * p + 1] -= m + d * f;
        }
    }

    /// What the track gives the wheelset (body `i`) at its position `s`
    /// [m], whatever its own motion: the rails' positions, the wheel loads
    /// and the friction.
    fn wheelset_track(&self, s: f64, i: usize) -> WheelsetTrack {
        let v = self.setup.vehicle;
        let speed = self.params.speed;
        let tp = self.setup.layout.at(s);
        let a_nc = speed * speed * tp.curvature - GRAVITY * tp.cant_angle;
        let transfer = self.sprung_share * a_nc * v.cg_height / LOAD_TRANSFER_BASE;
        let (rail, rail_rate) = self.rail_lateral(s, tp.gauge_widening);
        // Vertical joint dips: the body stays level above the dip, so the
        // primary spring unloads the wheel by kz·z, and the wheelset's
        // half-mass following the rail adds (m/2)·V²·z''.
        let dip_load = self.params.joints.map_or([0.0; 2], |j| {
            let (z, zz) = j.vertical(s);
            let half = 0.5 * v.bodies[i].mass;
            [0, 1].map(|k| v.primary_kz * z[k] + half * speed * speed * zz[k])
        });
        let mut load = [0.0; 2];
        let mut friction = [self.params.friction; 2];
        for (k, side) in Side::BOTH.into_iter().enumerate() {
            load[k] = (self.static_load - side.sign() * transfer + dip_load[k]).max(0.0);
            // The high rail (outer) is the right one in a left curve.
            let high = (tp.curvature > 0.0 && side == Side::Right)
                || (tp.curvature < 0.0 && side == Side::Left);
            friction[k] = self.params.friction.limited(
                tp.top_of_rail_mu,
                if high { tp.gauge_face_mu } else { None },
            );
        }
        WheelsetTrack {
            curvature: tp.curvature,
            rail,
            rail_rate,
            load,
            friction,
        }
    }

    /// Stage 2: the contact forces of one wheelset at lateral position and
    /// yaw `pos` [m, rad] and their rates `vel` [m/s, rad/s] on `track`:
    /// the lateral force and yaw moment [N, N m] added to `total`; each
    /// wheel's state written into `states` when asked (the integrator's
    /// later stages do not ask: a state is a kilobyte to copy).
    fn contact_forces(
        &self,
        track: &WheelsetTrack,
        pos: [f64; 2],
        vel: [f64; 2],
        mut total: [f64; 2],
        mut states: Option<&mut [Option<WheelState>; 2]>,
    ) -> [f64; 2] {
        let speed = self.params.speed;
        let wheelset_shift = pos[0] - 0.5 * (track.rail[0] + track.rail[1]);
        for (k, side) in Side::BOTH.into_iter().enumerate() {
            let shift = pos[0] - track.rail[k];
            let motion = WheelsetMotion {
                speed,
                lateral_rate: vel[0] - track.rail_rate[k],
                yaw: pos[1],
                yaw_rate: vel[1],
                curvature: track.curvature,
                nominal_radius: self.setup.nominal_radius,
                shift,
            };
            let geometry = self.setup.contact.wheel(shift, side);
            let loads = share_load(&geometry, track.load[k]);
            let mut patches = states.as_deref_mut().map(|st| {
                &mut st[k]
                    .insert(WheelState {
                        patches: [None, None],
                        shift,
                        load: track.load[k],
                    })
                    .patches
            });
            for (j, (g, &qj)) in std::iter::once(&geometry.primary)
                .chain(geometry.secondary.as_ref())
                .zip(&loads)
                .enumerate()
            {
                if qj <= 0.0 {
                    continue;
                }
                // The contact angle's sine and cosine, computed once for the patch.
                let trig = g.point.contact_angle.sin_cos();
                let creep = creepages(&g.point, trig, side, &motion);
                self.evaluations.set(self.evaluations.get() + 1);
                let pf = patch_forces(
                    g,
                    trig,
                    side,
                    qj,
                    creep,
                    track.friction[k].at(g.point.contact_angle, wheelset_shift),
                    &self.params.creep,
                    self.setup.contact.g,
                    self.setup.contact.nu,
                );
                let l = side.sign() * (g.point.y_track - shift);
                total[0] += pf.lateral;
                total[1] += -side.sign() * l * pf.creep.fx + pf.creep.mz * trig.1;
                if let Some(p) = patches.as_deref_mut() {
                    p[j] = Some(pf);
                }
            }
        }
        total
    }

    /// Stage 3: the time derivative `d` of every free body's state from the
    /// forces on it, in the track-following frame (guided bodies stay put).
    fn accelerations(&self, s_v: f64, vel: &[f64], force: &[f64], d: &mut [f64]) {
        let v = self.setup.vehicle;
        let n = v.bodies.len();
        let speed = self.params.speed;
        d.fill(0.0);
        for (i, body) in v.bodies.iter().enumerate().filter(|(_, b)| !b.guided) {
            let tp = self.setup.layout.at(s_v + body.x);
            d[2 * i] = vel[2 * i];
            d[2 * i + 1] = vel[2 * i + 1];
            d[2 * n + 2 * i] =
                force[2 * i] / body.mass - (speed * speed * tp.curvature - GRAVITY * tp.cant_angle);
            d[2 * n + 2 * i + 1] =
                force[2 * i + 1] / body.yaw_inertia - speed * speed * tp.curvature_rate;
        }
    }

    /// Lateral positions [m] of the left and right rails and their rates [m/s] at `s`.
    fn rail_lateral(&self, s: f64, widening: f64) -> ([f64; 2], [f64; 2]) {
        let half = 0.5 * widening;
        let speed = self.params.speed;
        let (shift, slope) = self
            .setup
            .alignment
            .as_ref()
            .map_or((0.0, 0.0), |a| a.at(s));
        let mut pos = [shift + half, shift - half];
        let mut rate = [slope * speed, slope * speed];
        if let Some(j) = &self.params.joints {
            let (dip, slope) = j.lateral(s);
            for k in 0..2 {
                pos[k] += dip[k];
                rate[k] += slope[k] * speed;
            }
        }
        (pos, rate)
    }
}

/// Classic fourth-order Runge–Kutta's later stage derivatives and stage state, reused every step.
pub(super) struct Rk4 {
    k: [Vec<f64>; 3],
    stage: Vec<f64>,
}

impl Rk4 {
    /// The working vectors for a state of `len` values.
    pub(super) fn new(len: usize) -> Self {
        Self {
            k: std::array::from_fn(|_| vec![0.0; len]),
            stage: vec![0.0; len],
        }
    }

    /// Advances `state` from time `t` by `h` [s], given its derivative `f0`
    /// there; `force` is the model's scratch force vector.
    pub(super) fn step(
        &mut self,
        model: &Model,
        t: f64,
        h: f64,
        state: &mut [f64],
        f0: &[f64],
        force: &mut [f64],
    ) {
        let advance = |stage: &mut [f64], state: &[f64], k: &[f64], h: f64| {
            for ((x, q), d) in stage.iter_mut().zip(state).zip(k) {
                *x = q + h * d;
            }
        };
        let [k2, k3, k4] = &mut self.k;
        let stage = &mut self.stage;
        advance(stage, state, f0, 0.5 * h);
        model.derivative(t + 0.5 * h, stage, k2, force, None);
        advance(stage, state, k2, 0.5 * h);
        model.derivative(t + 0.5 * h, stage, k3, force, None);
        advance(stage, state, k3, h);
        model.derivative(t + h, stage, k4, force, None);
        for i in 0..state.len() {
            state[i] += h / 6.0 * (f0[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }
}
