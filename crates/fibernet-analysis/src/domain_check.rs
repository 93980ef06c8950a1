//! The domain check: does a cell scene's near-cell measure still depend on
//! the size of its network region?
//!
//! A sweep with `[domain] check_scale = s` (fibernet docs/scenes.md) solves
//! every cell scene twice: as planned, and as its *domain-check twin*, the
//! same network (generated over the scene's region) clipped to `s` times
//! the region's width and height, with the same cells, steps and far field
//! (whose size is relative to the region: the twin's outer edge lies at
//! `size_factor` twin widths). The twin's id
//! is the scene's with [`TWIN`] and [`crate::study::VARIANT_SEP`] before
//! its cell id (`domain-check--single-ar1-seed1`). The rings are the same
//! bands around the cell in both, so their change measures what growing the
//! network region by `1 / s` (25 % for `s = 0.8`) does to them:
//!
//! `change_k = max over rings j = 1..3 and axes LA, SA of
//!  |E_R,j(scene, k) - E_R,j(twin, k)| / |E_R,j(scene, k)|`
//!
//! at every step `k` both reached, leaving out rings whose `E_R` exceeds
//! [`NEARLY_FREE_OF_BENDING`] in both (there the ratio measures noise in a
//! tiny bending energy). It is the change of the measure when the region
//! grows by `1 / s`, the difference of two domain errors, not a bound on
//! the scene's own: if the error falls as `L^-p`, the scene's own is
//! `change / (s^-p - 1)` (at `s = 0.8`, about twice the change for the
//! `p` near 1.8 that the tests measure). A scene passes when it was
//! compared at every step and the largest change is at most
//! [`TOLERANCE`]; the median over the steps ([`DomainCheck::median`]) tells
//! a drift of the whole path from a few steps. The LA zone per step and the
//! critical contraction of the twin are kept beside it.
//!
//! Twins are not pooled: [`pair`] moves each twin's result into its scene's
//! [`DomainCheck`] and marks the twin's table entry.

use serde::{Deserialize, Serialize};

use crate::analysis::SceneAnalysis;
use crate::file::{Parts, SceneEntry, Use};
use crate::study::VARIANT_SEP;

/// The variant label of a twin.
pub const TWIN: &str = "domain-check";
/// Rings compared (from the surface).
pub const RINGS: usize = 3;
/// The largest change of rings 1-3 `E_R` a scene passes with.
pub const TOLERANCE: f64 = 0.10;
/// Rings whose `E_R` exceeds this in the scene and in the twin are not
/// compared.
pub const NEARLY_FREE_OF_BENDING: f64 = 100.0;

/// The twin id of a cell scene id (a study's variant label stays in front:
/// `label--domain-check--<cell id>`).
pub fn twin_id(id: &str) -> String {
    match id.split_once(VARIANT_SEP) {
        Some((label, cell)) => format!("{label}{VARIANT_SEP}{TWIN}{VARIANT_SEP}{cell}"),
        None => format!("{TWIN}{VARIANT_SEP}{id}"),
    }
}

/// The scene id a twin id checks (`None`: not a twin).
pub fn checked_id(id: &str) -> Option<String> {
    let mark = format!("{TWIN}{VARIANT_SEP}");
    let at = id.find(&mark)?;
    // The mark opens the id or follows a variant label.
    if at != 0 && !id[..at].ends_with(VARIANT_SEP) {
        return None;
    }
    Some(format!("{}{}", &id[..at], &id[at + mark.len()..]))
}

/// What the twin of a scene says about its domain.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DomainCheck {
    /// The twin's region over the scene's, per side.
    pub scale: f64,
    /// Per step of the scene: the largest relative change of rings 1-3
    /// `E_R` (LA and SA) between the twin and the scene; NaN where the twin
    /// has no such step or no ring has a finite ratio.
    pub er_change: Vec<f64>,
    /// Per step: the twin's LA zone, `r / r0` (`None`: no zone, or no step).
    pub zone_la_twin: Vec<Option<f64>>,
    /// Two cells: the twin's critical contraction (`None`: no tract formed
    /// or one cell).
    pub critical_twin: Option<f64>,
}

impl DomainCheck {
    /// The largest change over the steps (NaN: none compared).
    pub fn largest(&self) -> f64 {
        self.er_change
            .iter()
            .copied()
            .filter(|x| x.is_finite())
            .fold(f64::NAN, f64::max)
    }

    /// The median change over the compared steps (NaN: none compared): a
    /// drift of the whole path, where [`Self::largest`] may be one step.
    pub fn median(&self) -> f64 {
        let mut v: Vec<f64> = self
            .er_change
            .iter()
            .copied()
            .filter(|x| x.is_finite())
            .collect();
        v.sort_by(f64::total_cmp);
        match v.len() {
            0 => f64::NAN,
            n if n % 2 == 1 => v[n / 2],
            n => 0.5 * (v[n / 2 - 1] + v[n / 2]),
        }
    }

    /// Steps compared (the twin reached them and a ring had a finite ratio).
    pub fn compared(&self) -> usize {
        self.er_change.iter().filter(|x| x.is_finite()).count()
    }

    /// Whether every step was compared and changed by at most
    /// [`TOLERANCE`].
    pub fn passes(&self) -> bool {
        !self.er_change.is_empty()
            && self
                .er_change
                .iter()
                .all(|x| x.is_finite() && *x <= TOLERANCE)
    }
}

/// The relative change of rings 1-3 `E_R` at each step of `scene` against
/// `twin` (steps matched by contraction).
pub fn compare(scene: &SceneAnalysis, twin: &SceneAnalysis, scale: f64) -> DomainCheck {
    let step_of_twin = |c: f64| twin.contraction.iter().position(|&t| (t - c).abs() < 1e-9);
    let mut er_change = Vec::with_capacity(scene.contraction.len());
    let mut zone_la_twin = Vec::with_capacity(scene.contraction.len());
    for (k, &c) in scene.contraction.iter().enumerate() {
        let Some(t) = step_of_twin(c) else {
            er_change.push(f64::NAN);
            zone_la_twin.push(None);
            continue;
        };
        let mut worst = f64::NAN;
        for (mine, theirs) in [(&scene.la[k], &twin.la[t]), (&scene.sa[k], &twin.sa[t])] {
            for (a, b) in mine.iter().zip(theirs.iter()).take(RINGS) {
                let (ra, rb) = (a.ratio(), b.ratio());
                if ra > NEARLY_FREE_OF_BENDING && rb > NEARLY_FREE_OF_BENDING {
                    continue;
                }
                let d = (ra - rb).abs() / ra.abs();
                if d.is_finite() {
                    worst = worst.max(d);
                }
            }
        }
        er_change.push(worst);
        zone_la_twin.push(twin.zone_la[t].map(|z| z.r_over_r0));
    }
    DomainCheck {
        scale,
        er_change,
        zone_la_twin,
        critical_twin: twin.critical_contraction,
    }
}

/// Move every twin of `parts` into its scene's [`DomainCheck`] (`scale`:
/// the ratio of the twin's and the scene's region widths, `width_of(id)`,
/// um), and mark every twin's table entry as left out of the pools.
pub fn pair(parts: &mut Parts, table: &mut [SceneEntry], width_of: &dyn Fn(&str) -> Option<f64>) {
    let (twins, scenes): (Vec<SceneAnalysis>, Vec<SceneAnalysis>) =
        std::mem::take(&mut parts.scenes)
            .into_iter()
            .partition(|s| checked_id(&s.id).is_some());
    parts.scenes = scenes;
    for e in table.iter_mut() {
        if let Some(main) = checked_id(&e.id) {
            let analysed = twins.iter().any(|t| t.id == e.id);
            let scene = parts.scenes.iter().any(|s| s.id == main);
            e.used = Use::Excluded(match (&e.used, analysed, scene) {
                (Use::Excluded(why), _, _) => {
                    format!("the domain-check twin of {main}, not compared: {why}")
                }
                (_, true, true) => format!(
                    "the domain-check twin of {main} (its network clipped to a smaller region): compared with it, not pooled"
                ),
                (_, true, false) => format!(
                    "the domain-check twin of {main}, not compared: that scene was left out or is not in the file"
                ),
                (_, false, _) => format!("the domain-check twin of {main}, not compared: no analysis"),
            });
        }
    }
    for twin in twins {
        let main = checked_id(&twin.id).expect("partitioned on it");
        let Some(s) = parts.scenes.iter_mut().find(|s| s.id == main) else {
            continue;
        };
        let scale = match (width_of(&twin.id), width_of(&main)) {
            (Some(a), Some(b)) if b > 0.0 => a / b,
            _ => f64::NAN,
        };
        s.domain_check = Some(compare(s, &twin, scale));
    }
}

/// Whether a table entry is a twin.
pub fn is_twin(e: &SceneEntry) -> bool {
    checked_id(&e.id).is_some()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rings::Ring;

    #[test]
    fn twin_ids_round_trip_with_and_without_a_variant() {
        for id in [
            "single-ar1-seed1",
            "base--two-ar16-d50-seed3",
            "L5--single-ar4-seed2",
        ] {
            let t = twin_id(id);
            assert_eq!(checked_id(&t).as_deref(), Some(id), "{t}");
            assert_eq!(checked_id(id), None);
        }
        assert_eq!(
            twin_id("single-ar1-seed1"),
            "domain-check--single-ar1-seed1"
        );
        assert_eq!(checked_id("xdomain-check--a"), None);
    }

    fn ring(stretch: f64, bend: f64) -> Ring {
        Ring {
            r_inner: 0.0,
            r_outer: 1.0,
            stretch,
            bend,
            total: stretch + bend,
            median: f64::NAN,
            mean: f64::NAN,
            count: 1,
        }
    }

    fn o() -> crate::orientation::Orientation {
        crate::orientation::Orientation {
            s: 0.0,
            aligned_fraction: 0.0,
            histogram: Vec::new(),
        }
    }

    fn scene(id: &str, contraction: Vec<f64>, er: &[[f64; 4]]) -> SceneAnalysis {
        let prof = |k: usize| er[k].iter().map(|&x| ring(x, 1.0)).collect::<Vec<_>>();
        let n = contraction.len();
        SceneAnalysis {
            id: id.into(),
            aspect_ratio: 1.0,
            seed: 1,
            separation_um: None,
            r0_um: 4.0,
            semi_axes_um: [4.0, 4.0],
            la: (0..n).map(prof).collect(),
            sa: (0..n)
                .map(|k| {
                    prof(k)
                        .into_iter()
                        .map(|r| ring(r.stretch / 2.0, 1.0))
                        .collect()
                })
                .collect(),
            la_cone: vec![Vec::new(); n],
            zone_la: vec![None; n],
            zone_la_cone: vec![None; n],
            zone_sa: vec![None; n],
            sed_la: vec![Vec::new(); n],
            sed_sa: vec![Vec::new(); n],
            orientation_initial: (o(), o()),
            orientation: Vec::new(),
            displacement_zone: Vec::new(),
            strip: None,
            critical_contraction: None,
            limit_points: Vec::new(),
            domain_check: None,
            contraction,
        }
    }

    #[test]
    fn the_change_is_the_worst_of_rings_one_to_three_and_skips_ring_four() {
        // Step 0: ring 2 moves by 5 %, ring 4 by 90 % (not compared);
        // step 1: ring 3 by 20 %; step 2: the twin did not reach it.
        let main = scene(
            "a",
            vec![0.0, 0.1, 0.2],
            &[[2.0, 4.0, 1.0, 10.0], [2.0, 4.0, 1.0, 1.0], [1.0; 4]],
        );
        let twin = scene(
            "t",
            vec![0.0, 0.1],
            &[[2.0, 3.8, 1.0, 1.0], [2.0, 4.0, 0.8, 1.0]],
        );
        let d = compare(&main, &twin, 0.8);
        assert!((d.er_change[0] - 0.05).abs() < 1e-12, "{:?}", d.er_change);
        assert!((d.er_change[1] - 0.20).abs() < 1e-12, "{:?}", d.er_change);
        assert!(d.er_change[2].is_nan());
        assert!((d.largest() - 0.20).abs() < 1e-12);
        assert!((d.median() - 0.125).abs() < 1e-12, "{}", d.median());
        assert!(!d.passes());
        // Within 10 % at both steps the twin reached, but not compared at
        // the third: not a pass.
        let near = scene(
            "t",
            vec![0.0, 0.1],
            &[[2.0, 3.8, 1.0, 1.0], [2.0, 4.0, 0.95, 1.0]],
        );
        let d = compare(&main, &near, 0.8);
        assert!(d.largest() <= 0.1 && d.compared() == 2 && !d.passes());
        let whole = scene(
            "t",
            vec![0.0, 0.1, 0.2],
            &[[2.0, 3.8, 1.0, 1.0], [2.0, 4.0, 0.95, 1.0], [1.0; 4]],
        );
        assert!(compare(&main, &whole, 0.8).passes());
        // Rings nearly free of bending in both are not compared.
        let stiff = scene("a", vec![0.0], &[[500.0, 4.0, 1.0, 1.0]]);
        let stiff_twin = scene("t", vec![0.0], &[[250.0, 4.0, 1.0, 1.0]]);
        assert!(compare(&stiff, &stiff_twin, 0.8).passes());
    }

    #[test]
    fn pairing_moves_twins_out_of_the_pool_and_marks_them() {
        let rows = [[1.0; 4]];
        let mut parts = Parts {
            scenes: vec![
                scene("single-ar1-seed1", vec![0.0], &rows),
                scene(
                    &twin_id("single-ar1-seed1"),
                    vec![0.0],
                    &[[1.0, 1.0, 1.2, 1.0]],
                ),
                scene(&twin_id("single-ar4-seed1"), vec![0.0], &rows),
            ],
            ..Parts::default()
        };
        let entry = |id: &str| SceneEntry {
            id: id.into(),
            kind: "cell".into(),
            aspect_ratio: 1.0,
            separation_um: f64::NAN,
            seed: 1,
            steps: (1, 1),
            last_load: 0.0,
            saddle_steps: 0,
            limit_points: 0,
            boundary_share: 0.0,
            wall_time_s: 1.0,
            used: Use::Pooled,
        };
        let mut table: Vec<SceneEntry> = parts.scenes.iter().map(|s| entry(&s.id)).collect();
        let width = |id: &str| {
            Some(if checked_id(id).is_some() {
                80.0
            } else {
                100.0
            })
        };
        pair(&mut parts, &mut table, &width);
        assert_eq!(parts.scenes.len(), 1);
        let d = parts.scenes[0].domain_check.as_ref().unwrap();
        assert!((d.scale - 0.8).abs() < 1e-12 && (d.largest() - 0.2).abs() < 1e-12);
        assert!(table[0].used == Use::Pooled);
        assert!(matches!(&table[1].used, Use::Excluded(w) if w.contains("compared with it")));
        // The twin whose scene is missing is named as not compared.
        assert!(
            matches!(&table[2].used, Use::Excluded(w) if w.contains("not compared")),
            "{:?}",
            table[2].used
        );
    }
}
