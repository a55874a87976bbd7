//! How near a threshold a computed figure may fall and still count as on it: the solve's own
//! accuracy, so that a figure that is exactly on a threshold in the model (the rear leg of the
//! constant-height case unloads to exactly 0 N at `t_f`) is judged on it, not one rounding error to
//! the wrong side.
//!
//! A solve is accurate to its integrator's tolerances, not to the last bit. Every figure judged
//! against a threshold is a function of the hip's position `x`, whose error the integrator keeps
//! to about `rtol · |x| + atol` per step (its local error test), and of how near the converged
//! trial ends to the target (the shooting's miss, which is the solve's measured accuracy when the
//! problem is ill-conditioned). In units of the hip height `y0` that is
//!
//! `ρ = K (rtol (1 + T) + atol / y0) + |miss| / y0`,
//!
//! with `T` the largest `|tan θ|` of either leg over the motion (`|x| / y0` and `|L − x| / y0`
//! at its ends) and `K` = [`Tolerance::SAFETY`]. From it:
//!
//! - a **friction ratio** `|F_t| / F_n = |tan θ|` (docs/model.md §6) is `|x| / y0` or `|L − x| / y0`,
//!   so its error is `δx / y0 ≤ ρ`;
//! - a **normal force** `F_n = m g − F_F cos θ_F` (vertical balance) changes with `x` by at most
//!   `m g / (2 y0)` wherever it is near a threshold (there `F_F cos θ_F ≤ m g`), so its error is at
//!   most `m g ρ`; the rear leg's force along the leg, `F_R = F_n / cos θ_R`, is within
//!   `m g ρ (1 + T)`.
//!
//! `K` was chosen by measurement: over 12,825 random cases with a DSP (masses 0.01 to 10⁴ kg,
//! hip heights 0.03 to 6 m, angles to ±1.2 rad, half of them constant-height, `rtol` 1e-13 to
//! 1e-3, `atol` 1e-16 to 1e-3), the least normal force and the friction ratio differed from a solve
//! of the same case at `rtol = 1e-13`, `atol = 1e-16` by at most 0.40 `m g ρ₁` and 1.0 `ρ₁`
//! (`ρ₁`: the bracket above with `K = 1`), and the constant-height rear force at `t_f` was within
//! 4e-4 `m g ρ₁ (1 + T)` of zero; `K = 4` leaves a factor of 4 to 10. The property tests in
//! `solution.rs` and `solver/tests/it/invariants.rs` hold the bound. Since
//! `rtol >= 1e-13`, `ρ` is always far above the rounding of the figures themselves (a few `ε`).

/// The tolerances of one solve (or portrait), from its accuracy `ρ`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerance {
    /// `ρ`: the position accuracy in hip heights (dimensionless).
    position: f64,
    /// `m g`, N.
    weight: f64,
    /// `1 + T`.
    slope: f64,
}

impl Tolerance {
    /// `K`: the factor on the integrator's tolerances (see the module header for its measurement).
    pub const SAFETY: f64 = 4.0;

    /// The tolerance of a motion with these integrator tolerances, hip height `y0` (m), weight
    /// `m g` (N), largest `|tan θ|` of either leg `tan_max`, and end miss `miss` (m, 0 if none).
    pub fn new(
        rtol: f64,
        atol: f64,
        hip_height: f64,
        weight: f64,
        tan_max: f64,
        miss: f64,
    ) -> Self {
        let slope = 1.0 + tan_max.abs();
        Tolerance {
            position: Self::SAFETY * (rtol * slope + atol / hip_height) + miss.abs() / hip_height,
            weight,
            slope,
        }
    }

    /// `ρ`, in hip heights.
    pub fn position(&self) -> f64 {
        self.position
    }

    /// For a friction ratio `|tan θ|`: `ρ`.
    pub fn ratio(&self) -> f64 {
        self.position
    }

    /// For a normal (vertical) ground force: `m g ρ`, N.
    pub fn normal_force(&self) -> f64 {
        self.weight * self.position
    }

    /// For a force along a leg: `m g ρ (1 + T)`, N.
    pub fn leg_force(&self) -> f64 {
        self.normal_force() * self.slope
    }

    /// For a power `F v` of a leg force at speed up to `speed` (m/s): `m g ρ (1 + T) v`, W.
    pub fn power(&self, speed: f64) -> f64 {
        self.leg_force() * speed.abs()
    }
}

/// A figure judged against a threshold it must not fall below.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Judged {
    /// Whether it holds: `value >= threshold − tolerance`.
    pub ok: bool,
    /// `value − threshold`, reported as exactly 0 when within the tolerance (never `-0`).
    pub margin: f64,
}

/// Judges `value >= threshold` to within `tolerance`: a value that far below is on the threshold,
/// and its margin is 0.
pub fn at_least(value: f64, threshold: f64, tolerance: f64) -> Judged {
    let margin = snap(value - threshold, tolerance);
    Judged {
        ok: margin >= 0.0,
        margin,
    }
}

/// `value`, or exactly `+0.0` when it is within `tolerance` of zero (a `-0.0` becomes `+0.0` too).
pub fn snap(value: f64, tolerance: f64) -> f64 {
    if value.abs() <= tolerance { 0.0 } else { value }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_margin_inside_the_tolerance_is_zero_and_holds() {
        for v in [-1e-9, -0.0, 0.0, 1e-9] {
            let j = at_least(5.0 + v, 5.0, 2e-9);
            assert!(j.ok);
            assert_eq!(j.margin.to_bits(), 0.0f64.to_bits(), "{v}: {}", j.margin);
        }
    }

    #[test]
    fn a_margin_just_outside_the_tolerance_is_kept_with_its_sign() {
        let t = 1e-6;
        let below = at_least(-t * (1.0 + 1e-9), 0.0, t);
        assert!(!below.ok);
        assert!(below.margin < 0.0);
        let above = at_least(t * (1.0 + 1e-9), 0.0, t);
        assert!(above.ok);
        assert!(above.margin > 0.0);
        let on = at_least(-t, 0.0, t);
        assert!(on.ok, "exactly at the tolerance still holds");
    }

    #[test]
    fn the_tolerances_scale_with_the_weight_and_the_legs_slope() {
        let t = Tolerance::new(1e-10, 0.0, 1.0, 700.0, 1.0, 0.0);
        assert_eq!(t.position(), Tolerance::SAFETY * 2e-10);
        assert_eq!(t.normal_force(), 700.0 * t.position());
        assert_eq!(t.leg_force(), 2.0 * t.normal_force());
        assert_eq!(t.power(-3.0), 3.0 * t.leg_force());
        let missed = Tolerance::new(1e-10, 0.0, 0.5, 700.0, 1.0, 1e-6);
        assert_eq!(missed.position(), Tolerance::SAFETY * 2e-10 + 2e-6);
    }

    /// Every term of `ρ = K (rtol (1 + |T|) + atol / y0) + |miss| / y0` at once, each a power of
    /// two so that the sum is exact: a leg leaning either way (`T` of either sign), `atol` over
    /// the hip height, a miss of either sign; and the friction ratio's tolerance is `ρ` itself.
    #[test]
    fn the_position_tolerance_adds_each_of_its_terms() {
        for (tan_max, miss) in [(3.0, 0.25), (-3.0, -0.25)] {
            let t = Tolerance::new(0.125, 0.5, 4.0, 2.0, tan_max, miss);
            let rho = Tolerance::SAFETY * (0.125 * 4.0 + 0.5 / 4.0) + 0.25 / 4.0;
            assert_eq!(t.position(), rho, "T {tan_max}, miss {miss}");
            assert_eq!(t.ratio(), rho);
            assert_eq!(t.normal_force(), 2.0 * rho);
            assert_eq!(t.leg_force(), 2.0 * rho * 4.0);
            assert_eq!(t.power(0.5), 2.0 * rho * 4.0 * 0.5);
        }
    }
}
