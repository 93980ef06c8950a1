//! The zone of influence: the largest distance `r` such that every ring from
//! the cell surface out to `r` has `E_R > 1` (`docs/model.md`). Reported as
//! the distance from the surface and as `r / r0` from the centre; "none"
//! (`None`) where the first ring is already at or below 1, never 0.
//!
//! [`ZoneRule`] makes the choices of that definition explicit (the study's
//! measure axes): the ring value (ratio of sums, or the mean or median of
//! per-element ratios), the threshold (1) and the end of the zone (the
//! first ring at or below the threshold, or the last ring above it).

use serde::{Deserialize, Serialize};

use crate::rings::Ring;

/// A zone of influence along one axis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Zone {
    /// Outer edge of the last stretching-dominated ring minus the surface distance, um.
    pub from_surface_um: f64,
    /// Outer edge of the last stretching-dominated ring over `r0`.
    pub r_over_r0: f64,
    /// Number of stretching-dominated rings.
    pub rings: usize,
}

/// The zone of a profile (rings in order from the surface), or `None`.
pub fn zone(rings: &[Ring], r0: f64) -> Option<Zone> {
    let n = rings
        .iter()
        .take_while(|r| r.count > 0 && r.ratio() > 1.0)
        .count();
    if n == 0 {
        return None;
    }
    let surface = rings[0].r_inner;
    let outer = rings[n - 1].r_outer;
    Some(Zone {
        from_surface_um: outer - surface,
        r_over_r0: outer / r0,
        rings: n,
    })
}

/// The ring value a zone is judged on.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ErMeasure {
    /// `sum E_stretch / sum E_bend` over the ring (the default).
    #[default]
    RatioOfSums,
    /// The mean of per-element ratios (the paper's "averaged value of all elements").
    Mean,
    /// The median of per-element ratios.
    Median,
}

/// Where a zone ends.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ZoneEnd {
    /// Before the first ring at or below the threshold (the default).
    #[default]
    FirstFailing,
    /// At the last ring above the threshold (rings below it inside count).
    LastAbove,
}

/// How a zone is read off a ring profile.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ZoneRule {
    /// Ring value.
    pub measure: ErMeasure,
    /// A ring is stretching dominated above this value.
    pub threshold: f64,
    /// Where the zone ends.
    pub end: ZoneEnd,
}

impl Default for ZoneRule {
    fn default() -> Self {
        ZoneRule {
            measure: ErMeasure::RatioOfSums,
            threshold: 1.0,
            end: ZoneEnd::FirstFailing,
        }
    }
}

impl ZoneRule {
    /// Refuse a threshold that is not a finite number, naming the field.
    pub fn validate(&self) -> Result<(), crate::error::AnalysisError> {
        if self.threshold.is_finite() {
            Ok(())
        } else {
            Err(crate::error::AnalysisError::Option {
                field: "threshold".into(),
                rule: format!("must be a finite number, got {}", self.threshold),
            })
        }
    }

    /// The value of a ring under this rule (NaN for an empty ring).
    pub fn value(&self, r: &Ring) -> f64 {
        if r.count == 0 {
            return f64::NAN;
        }
        match self.measure {
            ErMeasure::RatioOfSums => r.ratio(),
            ErMeasure::Mean => r.mean,
            ErMeasure::Median => r.median,
        }
    }

    /// Whether a ring is stretching dominated.
    pub fn above(&self, r: &Ring) -> bool {
        r.count > 0 && self.value(r) > self.threshold
    }
}

/// The zone of a profile under `rule` ([`zone`] is the default rule).
pub fn zone_by(rings: &[Ring], r0: f64, rule: &ZoneRule) -> Option<Zone> {
    let n = match rule.end {
        ZoneEnd::FirstFailing => rings.iter().take_while(|r| rule.above(r)).count(),
        ZoneEnd::LastAbove => rings
            .iter()
            .rposition(|r| rule.above(r))
            .map_or(0, |k| k + 1),
    };
    if n == 0 {
        return None;
    }
    let surface = rings[0].r_inner;
    let outer = rings[n - 1].r_outer;
    Some(Zone {
        from_surface_um: outer - surface,
        r_over_r0: outer / r0,
        rings: n,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ring(k: usize, stretch: f64, bend: f64, mean: f64, median: f64) -> Ring {
        Ring {
            r_inner: 4.0 + 2.0 * k as f64,
            r_outer: 6.0 + 2.0 * k as f64,
            stretch,
            bend,
            total: stretch + bend,
            median,
            mean,
            count: 10,
        }
    }

    /// Constructed rings whose ratio of sums, mean and median disagree:
    /// each rule reads its own value; a higher threshold shortens the zone;
    /// ending at the last ring above the threshold jumps a failing ring.
    #[test]
    fn zone_rules_on_constructed_rings() {
        let rings = [
            ring(0, 3.0, 1.0, 5.0, 0.5),
            ring(1, 0.8, 1.0, 4.0, 2.0),
            ring(2, 1.5, 1.0, 0.2, 3.0),
            ring(3, 0.1, 1.0, 0.1, 0.1),
        ];
        let r0 = 4.0;
        let by = |measure, threshold, end| {
            zone_by(
                &rings,
                r0,
                &ZoneRule {
                    measure,
                    threshold,
                    end,
                },
            )
            .map(|z| z.rings)
        };
        use ErMeasure::*;
        use ZoneEnd::*;
        assert_eq!(by(RatioOfSums, 1.0, FirstFailing), Some(1));
        assert_eq!(zone(&rings, r0).map(|z| z.rings), Some(1));
        assert_eq!(by(Mean, 1.0, FirstFailing), Some(2));
        assert_eq!(by(Median, 1.0, FirstFailing), None);
        assert_eq!(by(RatioOfSums, 1.0, LastAbove), Some(3));
        assert_eq!(by(Median, 1.0, LastAbove), Some(3));
        assert_eq!(by(RatioOfSums, 4.0, FirstFailing), None);
        assert_eq!(by(Mean, 4.5, FirstFailing), Some(1));
        let z = zone_by(&rings, r0, &ZoneRule::default()).unwrap();
        assert_eq!((z.from_surface_um, z.r_over_r0), (2.0, 1.5));
    }
}
