//! The transcendental functions of the step, from the `libm` crate on every target.
//!
//! `f64::exp`, `sin_cos`, … call the platform's C library natively and a different
//! implementation in wasm; the two may differ in the last bit, and a take recorded in the browser
//! must replay to the bit in native camsim. Arithmetic and `sqrt` are IEEE-exact everywhere, so
//! only these need one implementation.

/// `eˣ`.
#[inline]
#[must_use]
pub fn exp(x: f64) -> f64 {
    libm::exp(x)
}

/// `eˣ − 1`, exact near 0.
#[inline]
#[must_use]
pub fn exp_m1(x: f64) -> f64 {
    libm::expm1(x)
}

/// `ln x`.
#[inline]
#[must_use]
pub fn ln(x: f64) -> f64 {
    libm::log(x)
}

/// `ln(1 + x)`, exact near 0.
#[inline]
#[must_use]
pub fn ln_1p(x: f64) -> f64 {
    libm::log1p(x)
}

/// `xʸ`.
#[inline]
#[must_use]
pub fn powf(x: f64, y: f64) -> f64 {
    libm::pow(x, y)
}

/// `(sin x, cos x)`.
#[inline]
#[must_use]
pub fn sin_cos(x: f64) -> (f64, f64) {
    libm::sincos(x)
}

/// The angle of `(x, y)` from +x, `atan2(y, x)`.
#[inline]
#[must_use]
pub fn atan2(y: f64, x: f64) -> f64 {
    libm::atan2(y, x)
}

#[cfg(test)]
mod tests {
    #[test]
    fn agrees_with_std_to_an_ulp() {
        // Both are faithfully rounded: they may differ by one unit in the last place, never more.
        let ulp = |a: f64, b: f64| (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs();
        for i in 1..2000 {
            let x = f64::from(i) * 0.0123 - 12.0;
            assert!(ulp(super::exp(x), x.exp()) <= 1, "exp {x}");
            assert!(ulp(super::exp_m1(x), x.exp_m1()) <= 1, "exp_m1 {x}");
            let (s, c) = super::sin_cos(x);
            assert!(ulp(s, x.sin()) <= 1 && ulp(c, x.cos()) <= 1, "sin_cos {x}");
            assert!(ulp(super::atan2(x, 0.7), x.atan2(0.7)) <= 1, "atan2 {x}");
            let y = x.abs() + 1e-3;
            assert!(ulp(super::ln(y), y.ln()) <= 1 && ulp(super::ln_1p(y), y.ln_1p()) <= 1, "ln {y}");
            assert!(ulp(super::powf(y, 0.37), y.powf(0.37)) <= 1, "powf {y}");
        }
    }
}
