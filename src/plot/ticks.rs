//! Axis and colour-bar ticks: round values (1, 2 or 5 × 10ᵏ apart) and their labels.
//!
//! A tick step is the smallest of 1, 2, 5 × 10ᵏ that puts at most `n` intervals on the range;
//! ticks are its multiples inside the range; labels carry as many decimals as the step needs
//! (0.25 is not a step, so one decimal fewer than the step's last digit never happens) and a
//! value that rounds to zero is written "0", never "-0" or "-0.0".

/// The round step putting at most `n` (≥ 1) intervals on `[lo, hi]`.
pub fn step(lo: f64, hi: f64, n: usize) -> f64 {
    let span = (hi - lo).abs();
    if !(span.is_finite() && span > 0.0) {
        return 1.0;
    }
    let raw = span / n.max(1) as f64;
    let decade = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0].iter().map(|m| m * decade).find(|s| *s >= raw * (1.0 - 1e-9)).unwrap_or(10.0 * decade)
}

/// Decimals a label needs at this step (0 for steps ≥ 1).
pub fn decimals(step: f64) -> usize {
    if !(step.is_finite() && step > 0.0) {
        return 0;
    }
    (-(step.log10() + 1e-9).floor()).max(0.0) as usize
}

/// The multiples of `step(lo, hi, n)` in `[lo, hi]`, exact multiples (k × step), ascending.
pub fn ticks(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    if !(lo.is_finite() && hi.is_finite()) {
        return Vec::new();
    }
    let s = step(lo, hi, n);
    let (lo, hi) = (lo.min(hi), lo.max(hi));
    let first = (lo / s - 1e-9).ceil() as i64;
    let last = (hi / s + 1e-9).floor() as i64;
    (first..=last).map(|k| k as f64 * s).collect()
}

/// `v` with `decimals` decimals; "0" for anything that rounds to zero.
pub fn label(v: f64, decimals: usize) -> String {
    let s = format!("{v:.decimals$}");
    if s.trim_start_matches('-').bytes().all(|b| b == b'0' || b == b'.') { "0".into() } else { s }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_are_one_two_five() {
        assert_eq!(step(0.0, 1.0, 5), 0.2);
        assert_eq!(step(0.0, 3.0, 6), 0.5);
        assert_eq!(step(-0.013, 0.41, 4), 0.2);
        assert_eq!(step(0.0, 12_345.0, 5), 5000.0);
        for (lo, hi, n) in [(0.0, 0.7, 6), (-3.2e4, 1.1e5, 5), (2.0e-4, 9.7e-4, 4), (1.0, 1.0 + 1e-7, 3)] {
            let s = step(lo, hi, n);
            let mantissa = s / 10f64.powf(s.log10().floor());
            assert!([1.0, 2.0, 5.0].iter().any(|m| (mantissa - m).abs() < 1e-9), "{s}");
            assert!((hi - lo) / s <= n as f64 + 1e-9, "{s}: more than {n} intervals");
        }
    }

    #[test]
    fn ticks_lie_in_the_range_on_multiples() {
        let t = ticks(-0.013, 0.41, 4);
        assert_eq!(t, vec![0.0, 0.2, 0.4]);
        let t = ticks(-1.05, 1.05, 5);
        assert_eq!(t, vec![-1.0, -0.5, 0.0, 0.5, 1.0]);
        assert!(ticks(f64::NAN, 1.0, 4).is_empty());
    }

    #[test]
    fn labels_never_say_minus_zero() {
        assert_eq!(label(-0.0, 1), "0");
        assert_eq!(label(-1e-17, 2), "0");
        assert_eq!(label(-0.04, 1), "0");
        assert_eq!(label(-0.06, 1), "-0.1");
        assert_eq!(label(0.2 * 3.0, decimals(0.2)), "0.6");
        assert_eq!(label(5000.0, decimals(5000.0)), "5000");
        assert_eq!(decimals(0.05), 2);
        assert_eq!(decimals(1e-3), 3);
        // Every tick of a range crossing zero labels cleanly.
        let s = step(-0.3, 0.3, 6);
        for t in ticks(-0.3, 0.3, 6) {
            let l = label(t, decimals(s));
            assert!(!l.starts_with("-0") || l.trim_start_matches("-0.").bytes().any(|b| b != b'0'), "{l}");
            assert!(l.len() <= 4, "{l}");
        }
    }
}
