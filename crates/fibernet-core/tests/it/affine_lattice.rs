//! A triangular lattice of beams deforms affinely, and its shear modulus is
//! known in closed form: the reference an affine modulus is measured
//! against.
//!
//! Under a uniform displacement gradient `F - I = [[0, gamma], [0, 0]]`
//! (simple shear) with every node turned by the mean rotation `omega =
//! -gamma / 2`, each node of a triangular lattice is in equilibrium in
//! linear theory: its six bars come in opposite pairs whose forces cancel,
//! and the end moments `6 EI / (l (1 + Phi)) (omega - alpha_k)` sum to zero
//! over the three directions `phi_k = 0, 60, 120` degrees, since the bars'
//! chord rotations `alpha_k = -gamma sin^2 phi_k` average to `omega`. With
//! the affine translations and `omega` prescribed on the boundary, the
//! interior is therefore affine, and each bar of direction `phi` stores
//!
//! ```text
//! stretch   EA l eps^2 / 2,                 eps = (gamma / 2) sin 2 phi
//! bending   6 EI / (l (1 + Phi)) beta^2,    beta = omega - alpha = -(gamma / 2) cos 2 phi
//! ```
//!
//! (bending and shear of a Timoshenko beam together; `Phi = 12 EI / (k_s G
//! A l^2)`). Summed over the three bars of a node and divided by its area
//! `sqrt(3) l^2 / 2`, the energy density `G gamma^2 / 2` gives the 2D shear
//! modulus
//!
//! ```text
//! G = sqrt(3) EA / (4 l) + 3 sqrt(3) EI / (l^3 (1 + Phi))
//! ```
//!
//! (the first term the spring lattice's `sqrt(3) k / 4`). The section
//! constants are computed here from `E`, `nu` and the radius. The
//! corotational solution differs from linear theory by terms of relative
//! order `gamma` (1e-6 here), and from round-off by about `1e-16 / gamma`.

use fibernet_core::frame::Frame;
use fibernet_core::loads::Loads;
use fibernet_core::model::FrameModel;
use fibernet_core::params::material::Material;

#[test]
fn a_triangular_lattice_shears_affinely_with_its_closed_form_modulus() {
    let (e_mod, nu, r, l): (f64, f64, f64, f64) = (2e8, 0.3, 0.05, 1.0);
    let gamma = 1e-6;
    let pi = std::f64::consts::PI;
    let (area, inertia) = (pi * r * r, pi * r.powi(4) / 4.0);
    let (ea, ei) = (e_mod * area, e_mod * inertia);
    let g_mod = e_mod / (2.0 * (1.0 + nu));
    let k_s = 6.0 * (1.0 + nu) / (7.0 + 6.0 * nu);
    let phi_s = 12.0 * ei / (k_s * g_mod * area * l * l);
    let material = Material {
        young_modulus_pa: e_mod,
        poisson_ratio: nu,
        radius_um: r,
        ..Material::default()
    };
    // The lattice: rows of spacing l, every other row shifted by l / 2.
    let (nx, ny) = (16usize, 16usize);
    let h = l * 3f64.sqrt() / 2.0;
    let id = |i: usize, j: usize| (j * nx + i) as u32;
    let mut nodes = Vec::new();
    for j in 0..ny {
        for i in 0..nx {
            let shift = if j % 2 == 1 { l / 2.0 } else { 0.0 };
            nodes.push([i as f64 * l + shift, j as f64 * h]);
        }
    }
    let mut elements = Vec::new();
    for j in 0..ny {
        for i in 0..nx {
            if i + 1 < nx {
                elements.push([id(i, j), id(i + 1, j)]);
            }
            if j + 1 < ny {
                // Up-left and up-right neighbours of a row shifted or not.
                let (a, b) = if j % 2 == 0 {
                    (i.checked_sub(1), Some(i))
                } else {
                    (Some(i), (i + 1 < nx).then_some(i + 1))
                };
                for k in [a, b].into_iter().flatten() {
                    elements.push([id(i, j), id(k, j + 1)]);
                }
            }
        }
    }
    let boundary = |i: usize, j: usize| i == 0 || j == 0 || i == nx - 1 || j == ny - 1;
    let omega = -gamma / 2.0;
    let mut loads = Loads::default();
    for j in 0..ny {
        for i in 0..nx {
            if boundary(i, j) {
                let n = id(i, j);
                let y = nodes[n as usize][1];
                loads.prescribe(n, 0, gamma * y);
                loads.prescribe(n, 1, 0.0);
                loads.prescribe(n, 2, omega);
            }
        }
    }
    let frame = Frame::uniform(nodes.clone(), elements.clone(), material.section());
    let mut model = FrameModel::new(frame, loads).unwrap();
    let res = crate::common::newton_path(&mut model, 1);
    let last = res.steps.last().unwrap();
    let f = model.fields(&last.u, 1.0);
    // The interior is affine: translations (gamma y, 0), rotation omega.
    let mut worst_u = 0.0f64;
    for j in 1..ny - 1 {
        for i in 1..nx - 1 {
            let n = id(i, j) as usize;
            let d = f.displacement[n];
            let y = nodes[n][1];
            worst_u = worst_u
                .max((d[0] - gamma * y).abs() / (gamma * l))
                .max(d[1].abs() / (gamma * l))
                .max((d[2] - omega).abs() / gamma);
        }
    }
    // Measured 3.2e-10 of gamma l (the nonlinear terms' order gamma, times
    // the lattice's symmetry, which cancels most of them).
    assert!(
        worst_u < 1e-8,
        "largest departure from the affine field {worst_u:e}"
    );
    // Each bar's stretch and bending (with shear) energy against its
    // direction's closed form; the modulus from the bars' sum.
    let (mut worst_s, mut worst_b) = (0.0f64, 0.0f64);
    let (mut sum, mut count) = ([0.0f64; 3], [0usize; 3]);
    let scale_s = ea * l * gamma * gamma / 8.0;
    let scale_b = 6.0 * ei / (l * (1.0 + phi_s)) * gamma * gamma / 4.0;
    for (e, &[a, b]) in elements.iter().enumerate() {
        let (pa, pb) = (nodes[a as usize], nodes[b as usize]);
        let phi = (pb[1] - pa[1]).atan2(pb[0] - pa[0]);
        let eps = gamma / 2.0 * (2.0 * phi).sin();
        let beta = -gamma / 2.0 * (2.0 * phi).cos();
        let stretch = ea * l * eps * eps / 2.0;
        let bend = 6.0 * ei / (l * (1.0 + phi_s)) * beta * beta;
        let got = f.energy[e];
        worst_s = worst_s.max((got.stretch - stretch).abs() / scale_s);
        worst_b = worst_b.max((got.bend + got.shear - bend).abs() / scale_b);
        // The direction's class: 0, 60 or 120 degrees.
        let k = ((phi.to_degrees().rem_euclid(180.0) / 60.0).round() as usize) % 3;
        sum[k] += got.total();
        count[k] += 1;
    }
    // Measured 9.8e-7 and 6.5e-7: the order gamma of the nonlinear terms.
    assert!(
        worst_s < 1e-5,
        "stretch energies off by {worst_s:e} of their scale"
    );
    assert!(
        worst_b < 1e-5,
        "bending energies off by {worst_b:e} of their scale"
    );
    // A node owns one bar of each direction: the three directions' mean
    // energies over the node's area give the modulus.
    assert!(count.iter().all(|&c| c > 100), "{count:?}");
    let per_node: f64 = (0..3).map(|k| sum[k] / count[k] as f64).sum();
    let g = 2.0 * per_node / (3f64.sqrt() * l * l / 2.0) / (gamma * gamma);
    let g_closed =
        3f64.sqrt() * ea / (4.0 * l) + 3.0 * 3f64.sqrt() * ei / (l.powi(3) * (1.0 + phi_s));
    assert!(
        ((g - g_closed) / g_closed).abs() < 1e-5,
        "G {g} against {g_closed}: {:e}",
        (g - g_closed) / g_closed
    );
    // Bending is not negligible (0.75 % here): without it the modulus is off
    // by 700 times the bound above.
    let springs = 3f64.sqrt() * ea / (4.0 * l);
    assert!(
        (g - springs) / g > 1e-3,
        "bending share {:e}",
        (g - springs) / g
    );
}
