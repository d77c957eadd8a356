//! Parametric cubic spline of a profile curve: y(t), z(t) with t the
//! cumulative chord length [m], each coordinate a natural cubic spline
//! (C² continuous), so the contact search gets positions, slopes and
//! curvatures that vary smoothly along the profile, vertical tangents
//! (flange back, rail flank) included.

/// A natural cubic spline through (t_i, v_i).
#[derive(Debug, Clone)]
struct Cubic {
    /// Second derivatives at the knots (natural: zero at both ends).
    m: Vec<f64>,
    v: Vec<f64>,
}

impl Cubic {
    /// Solves the tridiagonal system for the knot second derivatives.
    fn new(t: &[f64], v: &[f64]) -> Self {
        let n = t.len();
        let mut m = vec![0.0; n];
        if n > 2 {
            // Thomas algorithm on h_{i-1} m_{i-1} + 2(h_{i-1}+h_i) m_i + h_i m_{i+1} = rhs_i.
            let mut c_prime = vec![0.0; n];
            let mut d_prime = vec![0.0; n];
            for i in 1..n - 1 {
                let h0 = t[i] - t[i - 1];
                let h1 = t[i + 1] - t[i];
                let rhs = 6.0 * ((v[i + 1] - v[i]) / h1 - (v[i] - v[i - 1]) / h0);
                let diag = 2.0 * (h0 + h1) - h0 * c_prime[i - 1];
                c_prime[i] = h1 / diag;
                d_prime[i] = (rhs - h0 * d_prime[i - 1]) / diag;
            }
            for i in (1..n - 1).rev() {
                m[i] = d_prime[i] - c_prime[i] * m[i + 1];
            }
        }
        Self { m, v: v.to_vec() }
    }

    /// Value, first and second derivative on segment `i` at local offset `s` of width `h`.
    #[inline]
    fn eval(&self, i: usize, s: f64, h: f64) -> [f64; 3] {
        let (m0, m1) = (self.m[i], self.m[i + 1]);
        let (v0, v1) = (self.v[i], self.v[i + 1]);
        let a = (h - s) / h;
        let b = s / h;
        let val = a * v0 + b * v1 + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * h * h / 6.0;
        let d1 = (v1 - v0) / h + (-(3.0 * a * a - 1.0) * m0 + (3.0 * b * b - 1.0) * m1) * h / 6.0;
        let d2 = a * m0 + b * m1;
        [val, d1, d2]
    }
}

/// A point of the spline with its derivatives with respect to t.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurvePoint {
    /// Lateral coordinate [m].
    pub y: f64,
    /// Vertical coordinate [m].
    pub z: f64,
    /// dy/dt [-].
    pub dy: f64,
    /// dz/dt [-].
    pub dz: f64,
    /// d²y/dt² [1/m].
    pub ddy: f64,
    /// d²z/dt² [1/m].
    pub ddz: f64,
}

impl CurvePoint {
    /// Slope dz/dy [-] (infinite at a vertical tangent).
    pub fn slope(&self) -> f64 {
        self.dz / self.dy
    }

    /// Signed curvature [1/m] of the curve traversed with y increasing:
    /// positive where the curve bends towards +z (z'' > 0 for a graph z(y)).
    pub fn curvature(&self) -> f64 {
        let speed2 = self.dy * self.dy + self.dz * self.dz;
        (self.dy * self.ddz - self.dz * self.ddy) / (speed2 * speed2.sqrt())
    }
}

/// The parametric spline of a profile with strictly increasing y at its knots.
#[derive(Debug, Clone)]
pub struct ProfileSpline {
    t: Vec<f64>,
    y: Cubic,
    z: Cubic,
}

impl ProfileSpline {
    /// Builds the spline through points `(y, z)` [m], ordered by increasing y,
    /// distinct (the caller validates).
    pub fn new(points: &[(f64, f64)]) -> Self {
        let t = chord_parameters(points);
        let ys: Vec<f64> = points.iter().map(|p| p.0).collect();
        let zs: Vec<f64> = points.iter().map(|p| p.1).collect();
        Self {
            y: Cubic::new(&t, &ys),
            z: Cubic::new(&t, &zs),
            t,
        }
    }

    /// Total chord length [m].
    pub fn length(&self) -> f64 {
        *self.t.last().expect("spline has knots")
    }

    /// Knot parameters [m].
    pub fn knots(&self) -> &[f64] {
        &self.t
    }

    /// Lateral range [m] (first and last knot).
    pub fn y_range(&self) -> (f64, f64) {
        (self.y.v[0], *self.y.v.last().expect("spline has knots"))
    }

    fn segment(&self, t: f64) -> usize {
        let n = self.t.len();
        match self.t.binary_search_by(|k| k.total_cmp(&t)) {
            Ok(i) => i.min(n - 2),
            Err(i) => i.clamp(1, n - 1) - 1,
        }
    }

    /// Point and derivatives at parameter `t` [m] (clamped to the curve).
    pub fn at(&self, t: f64) -> CurvePoint {
        let t = t.clamp(0.0, self.length());
        let i = self.segment(t);
        let h = self.t[i + 1] - self.t[i];
        let s = t - self.t[i];
        let [y, dy, ddy] = self.y.eval(i, s, h);
        let [z, dz, ddz] = self.z.eval(i, s, h);
        CurvePoint {
            y,
            z,
            dy,
            dz,
            ddy,
            ddz,
        }
    }

    /// Parameter t [m] where the curve reaches lateral coordinate `y` [m],
    /// or `None` outside the profile's lateral range.
    pub fn t_at_y(&self, y: f64) -> Option<f64> {
        let (y0, y1) = self.y_range();
        if !(y >= y0 && y <= y1) {
            return None;
        }
        // Knot y values increase, so bisection on the knots finds the segment.
        let i = match self.y.v.binary_search_by(|k| k.total_cmp(&y)) {
            Ok(i) => return Some(self.t[i]),
            Err(i) => i - 1,
        };
        let (mut lo, mut hi) = (self.t[i], self.t[i + 1]);
        let h = hi - lo;
        // Newton from the chord estimate, safeguarded by the bracket.
        let (ya, yb) = (self.y.v[i], self.y.v[i + 1]);
        let mut t = lo + h * (y - ya) / (yb - ya);
        for _ in 0..50 {
            let [v, d, _] = self.y.eval(i, t - self.t[i], h);
            let f = v - y;
            if f > 0.0 {
                hi = t;
            } else {
                lo = t;
            }
            if f.abs() < 1e-13 {
                break;
            }
            let mut next = t - f / d;
            if !(next > lo && next < hi) {
                next = 0.5 * (lo + hi);
            }
            if (next - t).abs() < 1e-15 {
                t = next;
                break;
            }
            t = next;
        }
        Some(t)
    }

    /// Point and derivatives at lateral coordinate `y` [m].
    pub fn at_y(&self, y: f64) -> Option<CurvePoint> {
        self.t_at_y(y).map(|t| self.at(t))
    }
}

/// Chord-length parameters of a point list [m].
fn chord_parameters(points: &[(f64, f64)]) -> Vec<f64> {
    let mut t = Vec::with_capacity(points.len());
    let mut acc = 0.0;
    t.push(0.0);
    for w in points.windows(2) {
        acc += (w[1].0 - w[0].0).hypot(w[1].1 - w[0].1);
        t.push(acc);
    }
    t
}

/// Values of the cubic smoothing spline of `v` over knots `t`: the g that
/// minimises `Σ wᵢ (vᵢ − gᵢ)² + α ∫ g''² dt` with trapezoidal weights wᵢ,
/// so the fit approximates the continuous problem and `α = ℓ⁴` damps
/// wavelengths shorter than about 2πℓ. Reinsch's algorithm (P.J. Green &
/// B.W. Silverman, *Nonparametric regression and generalized linear
/// models*, 1994, §2.3): `(R + α Qᵀ W⁻¹ Q) γ = Qᵀ v`, `g = v − α W⁻¹ Q γ`,
/// the pentadiagonal system solved by a banded LDLᵀ factorisation.
fn smoothing_values(t: &[f64], v: &[f64], alpha: f64) -> Vec<f64> {
    let n = t.len();
    if n < 3 || alpha <= 0.0 {
        return v.to_vec();
    }
    let h: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    let w: Vec<f64> = (0..n)
        .map(|i| 0.5 * (if i > 0 { h[i - 1] } else { 0.0 } + if i + 1 < n { h[i] } else { 0.0 }))
        .collect();
    let m = n - 2;
    // Column c of Q belongs to interior knot k = c + 1 and has entries on rows k−1, k, k+1.
    let q = |c: usize| -> [(usize, f64); 3] {
        let k = c + 1;
        [
            (k - 1, 1.0 / h[k - 1]),
            (k, -1.0 / h[k - 1] - 1.0 / h[k]),
            (k + 1, 1.0 / h[k]),
        ]
    };
    // Band storage of the symmetric matrix: diag[c], off1[c] = A[c][c+1], off2[c] = A[c][c+2].
    let mut diag = vec![0.0; m];
    let mut off1 = vec![0.0; m];
    let mut off2 = vec![0.0; m];
    for c in 0..m {
        let k = c + 1;
        diag[c] += (h[k - 1] + h[k]) / 3.0;
        if c + 1 < m {
            off1[c] += h[k] / 6.0;
        }
        let qc = q(c);
        for (dc, band) in [(0usize, &mut diag), (1, &mut off1), (2, &mut off2)] {
            if c + dc >= m {
                continue;
            }
            let qd = q(c + dc);
            let mut sum = 0.0;
            for &(ri, vi) in &qc {
                for &(rj, vj) in &qd {
                    if ri == rj {
                        sum += vi * vj / w[ri];
                    }
                }
            }
            band[c] += alpha * sum;
        }
    }
    let mut rhs: Vec<f64> = (0..m)
        .map(|c| q(c).iter().map(|&(r, qv)| qv * v[r]).sum())
        .collect();
    // LDLᵀ of the pentadiagonal matrix (L unit lower with two sub-diagonals).
    let mut d = vec![0.0; m];
    let mut l1 = vec![0.0; m];
    let mut l2 = vec![0.0; m];
    for c in 0..m {
        let mut dc = diag[c];
        if c >= 1 {
            dc -= l1[c - 1] * l1[c - 1] * d[c - 1];
        }
        if c >= 2 {
            dc -= l2[c - 2] * l2[c - 2] * d[c - 2];
        }
        d[c] = dc;
        if c + 1 < m {
            let mut a = off1[c];
            if c >= 1 {
                a -= l1[c - 1] * l2[c - 1] * d[c - 1];
            }
            l1[c] = a / dc;
        }
        if c + 2 < m {
            l2[c] = off2[c] / dc;
        }
    }
    for c in 0..m {
        if c >= 1 {
            rhs[c] -= l1[c - 1] * rhs[c - 1];
        }
        if c >= 2 {
            rhs[c] -= l2[c - 2] * rhs[c - 2];
        }
    }
    for c in 0..m {
        rhs[c] /= d[c];
    }
    for c in (0..m).rev() {
        if c + 1 < m {
            rhs[c] -= l1[c] * rhs[c + 1];
        }
        if c + 2 < m {
            rhs[c] -= l2[c] * rhs[c + 2];
        }
    }
    let mut g = v.to_vec();
    for (c, gamma) in rhs.iter().enumerate() {
        for (r, qv) in q(c) {
            g[r] -= alpha * qv * gamma / w[r];
        }
    }
    g
}

/// Smooths a profile's points with a parametric cubic smoothing spline of
/// smoothing length `length` [m] (y and z smoothed alike over the chord
/// length); measurement noise on scales below ~2π·length is removed while
/// arcs and lines keep their shape (the fit's bias scales with length⁴).
pub fn smooth_points(points: &[(f64, f64)], length: f64) -> Vec<(f64, f64)> {
    let t = chord_parameters(points);
    let alpha = length.powi(4);
    let ys: Vec<f64> = points.iter().map(|p| p.0).collect();
    let zs: Vec<f64> = points.iter().map(|p| p.1).collect();
    smoothing_values(&t, &ys, alpha)
        .into_iter()
        .zip(smoothing_values(&t, &zs, alpha))
        .collect()
}

/// Reproducible uniform noise in ±`amplitude` (a fixed linear congruential
/// sequence), for tests of measured-profile handling.
#[cfg(test)]
pub(crate) fn test_noise(n: usize, amplitude: f64) -> Vec<f64> {
    let mut state = 12345u64;
    (0..n)
        .map(|_| {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            amplitude * (((state >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A circle sampled at 1° is reproduced to within the spline's O(h⁴)
    /// error: curvature 1/R to 0.1 %, positions to 1e-7 m.
    #[test]
    fn circle_arc_curvature() {
        let r = 0.3;
        let pts: Vec<(f64, f64)> = (-30..=30)
            .map(|d| {
                let a = (d as f64).to_radians();
                (r * a.sin(), r - r * a.cos())
            })
            .collect();
        let s = ProfileSpline::new(&pts);
        for y in [-0.1, -0.05, 0.0, 0.02, 0.1] {
            let p = s.at_y(y).unwrap();
            let z_exact = r - (r * r - y * y).sqrt();
            assert!(
                (p.z - z_exact).abs() < 1e-7,
                "z at {y}: {} vs {}",
                p.z,
                z_exact
            );
            assert!(
                (p.curvature() - 1.0 / r).abs() < 1e-3 / r,
                "curvature {}",
                p.curvature()
            );
            assert!((p.slope() - y / (r * r - y * y).sqrt()).abs() < 1e-5);
        }
        assert!(s.at_y(0.2).is_none());
    }

    /// A circle of R 300 mm sampled every 0.1 mm with ±5 µm noise: the
    /// interpolating spline's curvature is swamped, the 2 mm smoothing
    /// spline's is 1/R within 0.3 /m; positions stay within 5 µm.
    #[test]
    fn smoothing_recovers_the_curvature_of_a_noisy_arc() {
        let r = 0.3;
        let n = 801;
        let e = test_noise(n, 5e-6);
        let pts: Vec<(f64, f64)> = (0..n)
            .map(|i| {
                let y = -0.04 + i as f64 * 1e-4;
                (y, r - (r * r - y * y).sqrt() + e[i])
            })
            .collect();
        let raw = ProfileSpline::new(&pts);
        let smooth = ProfileSpline::new(&smooth_points(&pts, 2e-3));
        let mut raw_worst: f64 = 0.0;
        for k in -20..=20 {
            let y = k as f64 * 1e-3;
            let exact = r - (r * r - y * y).sqrt();
            let p = smooth.at_y(y).unwrap();
            assert!(
                (p.curvature() - 1.0 / r).abs() < 0.3,
                "curvature at {y}: {}",
                p.curvature()
            );
            assert!((p.z - exact).abs() < 5e-6);
            raw_worst = raw_worst.max((raw.at_y(y).unwrap().curvature() - 1.0 / r).abs());
        }
        assert!(
            raw_worst > 30.0,
            "the noise should swamp the interpolating spline ({raw_worst})"
        );
    }

    /// Smoothing leaves straight lines and the data's ends exactly in place.
    #[test]
    fn smoothing_keeps_lines() {
        let pts: Vec<(f64, f64)> = (0..50)
            .map(|i| (i as f64 * 1e-3, 0.025 * i as f64 * 1e-3))
            .collect();
        for (a, b) in smooth_points(&pts, 5e-3).iter().zip(&pts) {
            assert!((a.0 - b.0).abs() < 1e-15 && (a.1 - b.1).abs() < 1e-15);
        }
    }
}
