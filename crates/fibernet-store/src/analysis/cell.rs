//! The stored analysis of a cell scene, `/scenes/<id>/analysis` with
//! `analysis_kind = "cell"`: one flat group (docs/file-layout.md, "Cell
//! scenes"), defined by the types below through the codec. A profile's
//! columns are stored as `<p>_<column>` (`<p>` is `la`, `sa`, `la_cone`),
//! a zone's as `zone_<p>_<column>`, the displacement zone's as
//! `displacement_<column>` and the two-cell strip's as `strip_<column>`
//! (the parts: [`super::parts`]).

use serde::{Deserialize, Serialize};

use fibernet_analysis::analysis::{Options, SceneAnalysis};

use super::parts::displacement::{put_displacement, read_displacement};
use super::parts::domain::{put_domain, read_domain};
use super::parts::orientation::{
    empty_pair, orientations, read_orientations, Orientations, ORIENTATION_NOTES,
};
use super::parts::rings::{
    profile, read_zones, rings, zones, Profile, Zones, PROFILE_NOTES, SED_NOTES, ZONE_NOTES,
};
use super::parts::strip::{read_strip, strip, Strip, STRIP_NOTES};
use super::parts::{nan, put, take};
use crate::codec::columns::Note;
use crate::codec::{from_tree, Error};
use crate::keys::DEFINITION;
use crate::tree::Tree;

/// The value of `analysis_kind` for cell scenes.
pub const CELL: &str = "cell";

/// The scalars and per-step columns of the whole scene.
#[derive(Debug, Default, Serialize, Deserialize)]
struct Scene {
    analysis_kind: String,
    ring_width_um: f64,
    r0_um: f64,
    aspect_ratio: f64,
    seed: u64,
    /// NaN: one cell.
    separation_um: f64,
    semi_axis_a_um: f64,
    semi_axis_b_um: f64,
    contraction: Vec<f64>,
    /// Two cells only; NaN: no tract formed.
    critical_contraction: Option<f64>,
    /// Absent in files written before the path control.
    limit_points: Option<Vec<u32>>,
}

const SCENE_NOTES: [Note; 1] = [(
    "limit_points",
    DEFINITION,
    "limit points the solver's path crossed in the step (the step's stats/limit_points)",
)];

/// The profiles by prefix, in the order they are stored.
const PROFILES: [&str; 3] = ["la", "sa", "la_cone"];

fn opt(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

/// The `analysis` group of one cell scene.
pub fn write(a: &SceneAnalysis, o: &Options) -> Result<Tree, Error> {
    let s = a.contraction.len();
    let scene = Scene {
        analysis_kind: CELL.into(),
        ring_width_um: o.rings.width_um,
        r0_um: a.r0_um,
        aspect_ratio: a.aspect_ratio,
        seed: a.seed,
        separation_um: nan(a.separation_um),
        semi_axis_a_um: a.semi_axes_um[0],
        semi_axis_b_um: a.semi_axes_um[1],
        contraction: a.contraction.clone(),
        critical_contraction: a.strip.as_ref().map(|_| nan(a.critical_contraction)),
        limit_points: (a.limit_points.len() == s && s > 0)
            .then(|| a.limit_points.iter().map(|&n| n as u32).collect()),
    };
    let mut t = Tree::default();
    put(&mut t, "", &scene, &SCENE_NOTES)?;
    let cone_sed: Vec<Vec<f64>> = a.la_cone.iter().map(|p| vec![f64::NAN; p.len()]).collect();
    let profiles = [
        (&a.la, &a.sed_la),
        (&a.sa, &a.sed_sa),
        (&a.la_cone, &cone_sed),
    ];
    for (name, (steps, sed)) in PROFILES.iter().zip(profiles) {
        let notes: Vec<Note> = PROFILE_NOTES.iter().chain(&SED_NOTES).copied().collect();
        put(&mut t, &format!("{name}_"), &profile(steps, sed), &notes)?;
    }
    for (name, z) in PROFILES
        .iter()
        .zip([&a.zone_la, &a.zone_sa, &a.zone_la_cone])
    {
        put(&mut t, &format!("zone_{name}_"), &zones(z), &ZONE_NOTES)?;
    }
    if !a.orientation.is_empty() {
        put(&mut t, "", &orientations(a), &ORIENTATION_NOTES)?;
    }
    if !a.displacement_zone.is_empty() {
        put_displacement(&mut t, &a.displacement_zone)?;
    }
    if let Some(st) = &a.strip {
        put(&mut t, "strip_", &strip(st), &STRIP_NOTES)?;
    }
    if let Some(d) = &a.domain_check {
        put_domain(&mut t, d)?;
    }
    Ok(t)
}

/// The ring width the analysis of `t` ran with (files from before the
/// options were stored), if `t` is a cell analysis.
pub fn ring_width_um(t: &Tree) -> Option<f64> {
    t.get_attr("ring_width_um").and_then(|v| v.as_f64())
}

/// Read the analysis of cell scene `id` from its group `t`.
pub fn read(t: &Tree, id: &str) -> Result<SceneAnalysis, Error> {
    let scene: Scene = from_tree(t)?;
    let s = scene.contraction.len();
    let mut profiles = Vec::with_capacity(3);
    let mut zone = Vec::with_capacity(3);
    for name in PROFILES {
        let p = take::<Profile>(t, &format!("{name}_"))?
            .ok_or_else(|| Error(format!("the `{name}_*` ring profile is missing")))?;
        profiles.push(rings(&p, s, name)?);
        let z = take::<Zones>(t, &format!("zone_{name}_"))?
            .ok_or_else(|| Error(format!("the `zone_{name}_*` zone is missing")))?;
        zone.push(read_zones(&z, s, name)?);
    }
    let [(la, sed_la), (sa, sed_sa), (la_cone, _)]: [_; 3] =
        profiles.try_into().expect("three profiles");
    let [zone_la, zone_sa, zone_la_cone]: [_; 3] = zone.try_into().expect("three zones");
    let (orientation_initial, orientation) = match take::<Orientations>(t, "")? {
        Some(o) if t.get_dataset("s_la").is_some() => read_orientations(&o, s)?,
        _ => (empty_pair(), Vec::new()),
    };
    let strip = take::<Strip>(t, "strip_")?
        .map(|p| read_strip(&p, s))
        .transpose()?;
    Ok(SceneAnalysis {
        id: id.to_string(),
        aspect_ratio: scene.aspect_ratio,
        seed: scene.seed,
        separation_um: opt(scene.separation_um),
        r0_um: scene.r0_um,
        semi_axes_um: [scene.semi_axis_a_um, scene.semi_axis_b_um],
        contraction: scene.contraction,
        la,
        sa,
        la_cone,
        zone_la,
        zone_la_cone,
        zone_sa,
        sed_la,
        sed_sa,
        orientation_initial,
        orientation,
        displacement_zone: read_displacement(t, s)?,
        critical_contraction: strip
            .as_ref()
            .and_then(|_| scene.critical_contraction.and_then(opt)),
        strip,
        limit_points: scene
            .limit_points
            .unwrap_or_default()
            .into_iter()
            .map(|n| n as usize)
            .collect(),
        domain_check: read_domain(t, s)?,
    })
}

#[cfg(test)]
mod tests {
    use fibernet_analysis::displacement::DisplacementZone;
    use fibernet_analysis::orientation::Orientation;
    use fibernet_analysis::rings::Ring;
    use fibernet_analysis::zone::Zone;

    use super::*;
    use crate::analysis::parts::displacement::{Displacement, DISPLACEMENT_NOTES};
    use crate::codec::columns::unknown_notes;

    fn ring(k: usize, j: usize) -> Ring {
        let x = (k * 10 + j) as f64;
        Ring {
            r_inner: j as f64,
            r_outer: j as f64 + 1.0,
            stretch: x,
            bend: 2.0 * x + 1.0,
            total: 3.0 * x + 1.0,
            median: 0.5,
            mean: f64::NAN,
            count: k + j,
        }
    }

    fn sample(s: usize) -> SceneAnalysis {
        let profile = |r: usize| -> Vec<Vec<Ring>> {
            (0..s)
                .map(|k| (0..r).map(|j| ring(k, j)).collect())
                .collect()
        };
        let zone = |k: usize| {
            (k > 0).then_some(Zone {
                from_surface_um: k as f64,
                r_over_r0: 1.0 + k as f64,
                rings: k,
            })
        };
        let o = |x: f64| Orientation {
            s: x,
            aligned_fraction: x / 2.0,
            histogram: vec![x; 18],
        };
        SceneAnalysis {
            id: "c".into(),
            aspect_ratio: 4.0,
            seed: 3,
            separation_um: Some(40.0),
            r0_um: 7.5,
            semi_axes_um: [15.0, 3.75],
            contraction: (0..s).map(|k| 0.1 * k as f64).collect(),
            la: profile(4),
            sa: profile(4),
            la_cone: profile(3),
            zone_la: (0..s).map(zone).collect(),
            zone_la_cone: (0..s).map(|_| None).collect(),
            zone_sa: (0..s).map(zone).collect(),
            sed_la: vec![vec![1.0, 2.0, f64::NAN, 4.0]; s],
            sed_sa: vec![vec![0.5; 4]; s],
            orientation_initial: (o(0.1), o(0.2)),
            orientation: (0..s).map(|k| (o(k as f64), o(0.5))).collect(),
            displacement_zone: (0..s)
                .map(|k| DisplacementZone {
                    equivalent_radius_over_r0: k as f64,
                    la_extent_over_r0: 2.0,
                    sa_extent_over_r0: 1.0,
                    connected_la_over_r0: 1.5,
                    connected_sa_over_r0: 1.25,
                    joins_cells: k == 1,
                })
                .collect(),
            strip: Some(vec![vec![(1.0, 2.0, 3), (0.0, 0.0, 0)]; s]),
            critical_contraction: Some(0.2),
            limit_points: vec![0, 2, 0][..s].to_vec(),
            domain_check: Some(fibernet_analysis::domain_check::DomainCheck {
                scale: 0.8,
                er_change: (0..s)
                    .map(|k| if k == 1 { f64::NAN } else { 0.01 * k as f64 })
                    .collect(),
                zone_la_twin: (0..s).map(|k| (k > 0).then_some(1.5 * k as f64)).collect(),
                critical_twin: None,
            }),
        }
    }

    fn json(a: &SceneAnalysis) -> String {
        serde_json::to_string(a).unwrap()
    }

    #[test]
    fn a_cell_analysis_comes_back_whole() {
        let a = sample(3);
        let t = write(&a, &Options::default()).unwrap();
        assert_eq!(t.get_dataset("la_er").unwrap().shape, [3, 4]);
        assert_eq!(t.get_dataset("la_cone_er").unwrap().shape, [3, 3]);
        assert_eq!(t.get_dataset("histogram_sa").unwrap().shape, [3, 18]);
        assert_eq!(t.get_dataset("strip_count").unwrap().shape, [3, 2]);
        let back = read(&t, "c").unwrap();
        assert_eq!(json(&back), json(&a));
        // The tip cone's SED is not computed: stored as NaN, read as NaN.
        assert!(t.get_dataset("la_cone_sed").is_some());
    }

    #[test]
    fn optional_parts_stay_absent_and_required_ones_are_named() {
        let mut a = sample(2);
        a.orientation.clear();
        a.displacement_zone.clear();
        a.strip = None;
        a.domain_check = None;
        a.critical_contraction = None;
        a.separation_um = None;
        let t = write(&a, &Options::default()).unwrap();
        for absent in [
            "s_la",
            "displacement_joins_cells",
            "strip_er",
            "critical_contraction",
            "domain_check_er_change",
        ] {
            assert!(
                t.get_dataset(absent).is_none() && t.get_attr(absent).is_none(),
                "{absent}"
            );
        }
        let back = read(&t, "c").unwrap();
        assert!(back.orientation.is_empty() && back.strip.is_none());
        assert_eq!(back.separation_um, None);
        let mut short = t.clone();
        short.attrs.retain(|(n, _)| n != "r0_um");
        let e = read(&short, "c").unwrap_err().to_string();
        assert!(e.contains("r0_um"), "{e}");
        let mut short = t.clone();
        short.datasets.retain(|(n, _)| n != "sa_bend");
        let e = read(&short, "c").unwrap_err().to_string();
        assert!(e.contains("sa_") && e.contains("bend"), "{e}");
        let mut short = t;
        short.datasets.retain(|(n, _)| n != "zone_la_cone_rings");
        let e = read(&short, "c").unwrap_err().to_string();
        assert!(e.contains("zone_la_cone_") && e.contains("rings"), "{e}");
    }

    #[test]
    fn every_note_names_a_stored_column() {
        let notes: Vec<Note> = PROFILE_NOTES.iter().chain(&SED_NOTES).copied().collect();
        let stale = [
            unknown_notes::<Scene>(&SCENE_NOTES, &["limit_points"]).unwrap(),
            unknown_notes::<Profile>(&notes, &[]).unwrap(),
            unknown_notes::<Zones>(&ZONE_NOTES, &[]).unwrap(),
            unknown_notes::<Orientations>(&ORIENTATION_NOTES, &[]).unwrap(),
            unknown_notes::<Displacement>(&DISPLACEMENT_NOTES, &[]).unwrap(),
            unknown_notes::<Strip>(&STRIP_NOTES, &[]).unwrap(),
            unknown_notes::<super::super::parts::domain::Domain>(
                &super::super::parts::domain::DOMAIN_NOTES,
                &[],
            )
            .unwrap(),
        ];
        assert!(stale.iter().all(Vec::is_empty), "{stale:?}");
    }
}
