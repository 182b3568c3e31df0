//! Tick text as a journal prints it: as many digits as the tick step needs, and powers of ten
//! for large or small magnitudes (`6e8`, `1.5e9`, `2.5e-5`), never a raw float such as
//! `600000000.0` or `12000.`.
//!
//! ```text
//! step  = the spacing of the ticks plotters draws on the axis (its key points for `TICKS`)
//! plain      when 1e-3 ≤ max(|lo|, |hi|) < 1e5:  decimals = max(0, −⌊log₁₀ step⌋)
//! scientific otherwise:  v = μ·10^e, μ with e − ⌊log₁₀ step⌋ decimals, trailing zeros dropped
//! ```

/// About how many ticks an axis gets (plotters' default label count, set explicitly on every mesh).
pub const TICKS: usize = 11;

/// The spacing of the ticks plotters draws over `lo..hi` (its key points for [`TICKS`] labels),
/// 1 for an empty or degenerate range.
pub fn nice_step(lo: f64, hi: f64) -> f64 {
    use plotters::coord::ranged1d::Ranged;
    if !(lo.is_finite() && hi.is_finite() && hi > lo) {
        return 1.0;
    }
    let points = plotters::coord::types::RangedCoordf64::from(lo..hi).key_points(TICKS);
    points
        .windows(2)
        .map(|w| w[1] - w[0])
        .filter(|d| *d > 0.0)
        .fold(f64::INFINITY, f64::min)
        .min(hi - lo)
}

/// The text of the tick at `value` on an axis over `lo..hi`.
pub fn tick_label(value: f64, lo: f64, hi: f64) -> String {
    if !value.is_finite() {
        return String::new();
    }
    let step = nice_step(lo, hi);
    if value.abs() < 1e-9 * step {
        return "0".to_string();
    }
    let step_exp = step.log10().floor() as i32;
    let magnitude = lo.abs().max(hi.abs());
    if (1e-3..1e5).contains(&magnitude) {
        let decimals = (-step_exp).max(0) as usize;
        let s = format!("{value:.decimals$}");
        return if s
            .trim_start_matches('-')
            .chars()
            .all(|c| c == '0' || c == '.')
        {
            "0".to_string()
        } else {
            s
        };
    }
    let mut e = value.abs().log10().floor() as i32;
    let decimals = (e - step_exp).clamp(0, 6) as usize;
    let mut mantissa = value / 10f64.powi(e);
    // Rounding can carry the mantissa to 10 (9.96e8 → "10.0e8"): renormalise.
    if format!("{:.decimals$}", mantissa.abs()).starts_with("10") {
        e += 1;
        mantissa /= 10.0;
    }
    let mut m = format!("{mantissa:.decimals$}");
    if m.contains('.') {
        m = m.trim_end_matches('0').trim_end_matches('.').to_string();
    }
    format!("{m}e{e}")
}

/// A number in a title or a caption at six significant digits at most, trailing zeros dropped
/// (`6996.66`, `7000`, `1.5e9`), never the 17 digits of a swept value (`6996.655518394649`).
pub fn title_number(value: f64) -> String {
    if !value.is_finite() {
        return format!("{value}");
    }
    if value == 0.0 {
        return "0".to_string();
    }
    let e = value.abs().log10().floor() as i32;
    if (-3..6).contains(&e) {
        let decimals = (5 - e).max(0) as usize;
        let s = format!("{value:.decimals$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        let s = format!("{value:.5e}");
        let (m, exp) = s.split_once('e').unwrap_or((&s, "0"));
        let m = if m.contains('.') {
            m.trim_end_matches('0').trim_end_matches('.')
        } else {
            m
        };
        format!("{m}e{exp}")
    }
}
