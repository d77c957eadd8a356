//! Seeded draws shared by the forecast's bands and the calibration's
//! hold-out bands: a standard normal number for every (seed, stream, id,
//! draw), the same whatever order the draws are taken in or on how many
//! threads.

/// A standard normal number, the same for the same (`seed`, `stream`,
/// `id`, `draw`) whatever the order of the draws or the threads:
/// SplitMix64 (Steele, Lea and Flood, "Fast splittable pseudorandom
/// number generators", OOPSLA 2014) of the four, two uniforms,
/// Box–Muller.
pub fn normal(seed: u64, stream: u64, id: u64, draw: u64) -> f64 {
    let mix = |mut z: u64| {
        z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    };
    let h = mix(mix(mix(mix(seed) ^ stream) ^ id) ^ draw);
    let uniform = |z: u64| ((z >> 11) as f64 + 0.5) / (1u64 << 53) as f64;
    let (u, v) = (uniform(h), uniform(mix(h)));
    (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_draws_are_standard_normal() {
        let z: Vec<f64> = (0..20_000).map(|j| normal(7, 1, 3, j)).collect();
        let n = z.len() as f64;
        let mean = z.iter().sum::<f64>() / n;
        let var = z.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n;
        // Standard errors: 1/√n = 0.007 for the mean, √(2/n) = 0.01 for the variance.
        assert!(mean.abs() < 0.03, "mean {mean}");
        assert!((var - 1.0).abs() < 0.04, "variance {var}");
        let below = z.iter().filter(|&&x| x < -1.281_551_565_544_600_5).count() as f64 / n;
        assert!((below - 0.1).abs() < 0.01, "P10 share {below}");
        assert_eq!(normal(7, 1, 3, 5), normal(7, 1, 3, 5));
        assert_ne!(normal(7, 1, 3, 5), normal(8, 1, 3, 5));
    }
}
