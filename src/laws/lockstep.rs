//! Several bonds' inversions of Eq. (15) run in lockstep: the exponential law with the paper's
//! Newton–Raphson from u_e ([`InversionMethod::Paper`](super::InversionMethod::Paper)). A batch
//! collects the damaged bonds loaded on the tension side that do not unload, holds them here,
//! and has them inverted [`LANES`] at a time
//! ([`ExponentialCurve::newton_paper_lanes`]): their exponentials side by side instead of one
//! dependent chain per bond. Each inversion is the single one's, bit for bit, so each bond's
//! update is the one [`crate::laws::update`] gives; where and when to store it stays the caller's.

use super::curve::{Inversion, SofteningCurve};
use super::exponential_softening::ExponentialCurve;
use super::softening::PendingTension;
use super::Newton;

/// How many inversions run in lockstep: two vector registers of four with AVX2. Eight against
/// four made the laws bench's softening rows faster and sixteen the driver slower
/// (docs/performance.md).
pub const LANES: usize = 8;

/// Bonds waiting for their inversions: the caller's tag (a bond's index), its damage D_f and its
/// update up to the inversion ([`crate::laws::softening::prepare_tension`]).
pub struct Lockstep<T> {
    held: [Option<(T, f64, PendingTension<ExponentialCurve>)>; LANES],
    count: usize,
}

impl<T: Copy> Default for Lockstep<T> {
    fn default() -> Self {
        Lockstep {
            held: std::array::from_fn(|_| None),
            count: 0,
        }
    }
}

impl<T: Copy> Lockstep<T> {
    /// Hold a bond of damage `damage` (0 < D_f < 1) whose update waits for the inversion. True
    /// when the lanes are full: the caller then calls [`Lockstep::invert`].
    #[inline(always)]
    pub fn hold(&mut self, tag: T, damage: f64, pending: PendingTension<ExponentialCurve>) -> bool {
        self.held[self.count] = Some((tag, damage, pending));
        self.count += 1;
        self.count == LANES
    }

    /// Invert the bonds held, all lanes together when they are full and one by one otherwise,
    /// and hand each to `done` with its inversion, in the order they were held; none is held
    /// afterwards.
    #[inline(always)]
    pub fn invert(
        &mut self,
        newton: &Newton,
        mut done: impl FnMut(T, &PendingTension<ExponentialCurve>, Inversion),
    ) {
        let count = std::mem::take(&mut self.count);
        if count == LANES {
            let lanes: [_; LANES] = std::array::from_fn(|k| self.held[k].take().expect("held"));
            let damage = lanes.each_ref().map(|(_, d, _)| *d);
            let curves = lanes.each_ref().map(|(_, _, p)| p.curve());
            let old = ExponentialCurve::newton_paper_lanes(curves, damage, newton);
            for ((tag, _, pending), old) in lanes.iter().zip(old) {
                done(*tag, pending, old);
            }
            return;
        }
        for (tag, damage, pending) in self.held[..count].iter_mut().filter_map(Option::take) {
            let old = pending.curve().kappa_from_damage(damage, newton);
            done(tag, &pending, old);
        }
    }
}
