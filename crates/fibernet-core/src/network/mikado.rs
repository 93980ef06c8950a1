//! Mikado networks: straight fibers of one length, uniform in position and
//! orientation, clipped to the domain.
//!
//! Centres are uniform over the domain grown by `L/2` on every side and
//! orientations uniform in `[0, pi)`; for any point of the domain the expected
//! fiber length per area from `n` such fibers is `n L / ((Wx + L)(Wy + L))`,
//! so `n = round(rho (Wx + L)(Wy + L) / L)` gives line density `rho` up to the
//! edges. Fibers are then clipped to the domain (those missing it dropped).
//!
//! Random numbers: ChaCha8 seeded with the scene seed (`rand_chacha`), turned
//! into doubles as `(x >> 11) 2^-53`: the same seed gives bit-identical
//! random numbers on every machine. The fibers' ends pass through the
//! platform's `sin_cos`, so across machines they agree to round-off (a test
//! holds them to 1e-12 um against a committed network, and its graph
//! exactly: `tests/it/fixture.rs`); within one build they are bit-identical.

use rand_chacha::rand_core::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::geometry::{clip_to_box, P2};

/// A straight fiber inside the domain: end points and the index of the
/// generated fiber it came from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fiber {
    /// First end, um.
    pub p0: P2,
    /// Second end, um.
    pub p1: P2,
    /// Index among the generated fibers.
    pub id: u32,
}

impl Fiber {
    /// Length, um.
    pub fn length(&self) -> f64 {
        (self.p1[0] - self.p0[0]).hypot(self.p1[1] - self.p0[1])
    }
}

fn unit(rng: &mut ChaCha8Rng) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// Number of fibers of length `l` for line density `rho` in a `wx x wy` domain.
pub fn fiber_count(wx: f64, wy: f64, l: f64, rho: f64) -> usize {
    (rho * (wx + l) * (wy + l) / l).round() as usize
}

/// Generate and clip the fibers of a Mikado network.
pub fn generate(wx: f64, wy: f64, l: f64, rho: f64, seed: u64) -> Vec<Fiber> {
    generate_in(wx, wy, [wx, wy], l, rho, seed)
}

/// The fibers of the network generated over the box `gen` (centred, at
/// least the domain), clipped to the `wx x wy` domain: domains of several
/// sizes inside one `gen` share the fibers of their common part (for
/// checking that a result does not depend on the domain size).
pub fn generate_in(wx: f64, wy: f64, gen: [f64; 2], l: f64, rho: f64, seed: u64) -> Vec<Fiber> {
    let (gx, gy) = (gen[0].max(wx), gen[1].max(wy));
    let n = fiber_count(gx, gy, l, rho);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut out = Vec::with_capacity(n);
    for id in 0..n {
        let cx = (unit(&mut rng) - 0.5) * (gx + l);
        let cy = (unit(&mut rng) - 0.5) * (gy + l);
        let th = unit(&mut rng) * std::f64::consts::PI;
        let (s, c) = th.sin_cos();
        let h = 0.5 * l;
        let p0 = [cx - h * c, cy - h * s];
        let p1 = [cx + h * c, cy + h * s];
        if let Some((a, b)) = clip_to_box(p0, p1, wx, wy) {
            if (b[0] - a[0]).hypot(b[1] - a[1]) > 1e-9 * l {
                out.push(Fiber {
                    p0: a,
                    p1: b,
                    id: id as u32,
                });
            }
        }
    }
    out
}
