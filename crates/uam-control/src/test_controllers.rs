//! Test-only controller kinds (feature `test-controllers`): trivial variations of the built-in
//! ones, registered in [`crate::ControllerKind`] so that tests can run a comparison of three
//! kinds and show that the study, compare and plot code takes any number of them.

use crate::config::PdGains;

/// `dob-pd-slow`'s gains: `g`'s natural frequencies divided by sqrt 2 with the damping ratios
/// kept (`kp / 2`, `kd / sqrt 2`; for `a = kp e + kd de`, `omega = sqrt(kp)`,
/// `zeta = kd / (2 omega)`).
pub fn slow(g: &PdGains) -> PdGains {
    PdGains {
        kp: g.kp.map(|k| k / 2.0),
        kd: g.kd.map(|k| k / std::f64::consts::SQRT_2),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_slow_gains_keep_the_damping_ratio_and_divide_the_frequency_by_sqrt_2() {
        let g = crate::config::FuzzyGains::default().matched_pd();
        let s = slow(&g);
        for i in 0..8 {
            let (w, ws) = (g.kp[i].sqrt(), s.kp[i].sqrt());
            assert!((w / ws - std::f64::consts::SQRT_2).abs() < 1e-12);
            let (z, zs) = (g.kd[i] / (2.0 * w), s.kd[i] / (2.0 * ws));
            assert!((z - zs).abs() < 1e-12);
        }
    }
}
