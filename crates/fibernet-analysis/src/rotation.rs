//! The discretisation indicator of a state summarised for a reader: the
//! element rotations against their chords (`local_rotation`, rad) of one
//! stored step, as `bench` and `info` report them.

/// Summary of one step's `local_rotation` values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotationSummary {
    /// Largest value, rad.
    pub max_rad: f64,
    /// 99th percentile (nearest rank), rad.
    pub p99_rad: f64,
    /// Share of elements above 0.05 rad.
    pub share_above_005: f64,
    /// Share of elements above 0.1 rad.
    pub share_above_01: f64,
}

impl RotationSummary {
    /// The summary of `values` (non-finite values left out); `None` when
    /// nothing is left.
    pub fn of(values: &[f64]) -> Option<Self> {
        let mut sorted: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
        if sorted.is_empty() {
            return None;
        }
        sorted.sort_by(f64::total_cmp);
        let n = sorted.len();
        let share = |t: f64| sorted.iter().filter(|&&x| x > t).count() as f64 / n as f64;
        Some(RotationSummary {
            max_rad: sorted[n - 1],
            p99_rad: sorted[((n - 1) as f64 * 0.99).round() as usize],
            share_above_005: share(0.05),
            share_above_01: share(0.1),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::RotationSummary;

    /// 0.001, 0.002, ..., 0.2 rad: largest 0.2, 99th percentile 0.198,
    /// 150 of 200 above 0.05 and 100 above 0.1; NaN left out.
    #[test]
    fn summary_of_a_ramp() {
        let mut v: Vec<f64> = (1..=200).map(|k| k as f64 * 1e-3).collect();
        v.push(f64::NAN);
        let s = RotationSummary::of(&v).unwrap();
        assert_eq!(s.max_rad, 0.2);
        assert!((s.p99_rad - 0.198).abs() < 1e-12, "{}", s.p99_rad);
        assert_eq!(s.share_above_005, 0.75);
        assert_eq!(s.share_above_01, 0.5);
        assert_eq!(RotationSummary::of(&[f64::NAN]), None);
    }
}
