//! Locating the roots of event functions within a step, from the step's
//! dense output: the modified regula falsi ("Illinois") of Hiebert &
//! Shampine (1980), as in DASKR and CVODE's root finding, on all event
//! functions at once, returning the earliest root.

use super::EventHit;

/// How far (in the event function's own unit: m, rad, N) a restart may
/// move a function across zero and still count as on its side of it.
pub(crate) const SETTLED: f64 = 1e-6;

/// Event-function values at the last checked time, and work vectors.
#[derive(Clone, Debug, Default)]
pub(crate) struct EventState {
    /// Time of `g_lo`.
    t_lo: f64,
    /// The functions' values at `t_lo`.
    g_lo: Vec<f64>,
    g_hi: Vec<f64>,
    g_mid: Vec<f64>,
    /// The other functions that crossed at the last root, within the
    /// root-finding tolerance of it.
    simultaneous: Vec<EventHit>,
    /// Whether the last start was a restart where the search had stopped
    /// (`g_mid` then holds the values there, `g_hi` the fresh ones).
    restart: bool,
}

impl EventState {
    pub(crate) fn new(n: usize) -> Self {
        EventState {
            t_lo: 0.0,
            g_lo: vec![0.0; n],
            g_hi: vec![0.0; n],
            g_mid: vec![0.0; n],
            simultaneous: vec![],
            restart: false,
        }
    }

    pub(crate) fn is_empty(&self) -> bool {
        self.g_lo.is_empty()
    }

    /// Sets the starting point of the search: `g(t0)` (at a restart where
    /// the last search stopped, the values there are kept for
    /// [`Self::restarted`]).
    pub(crate) fn start(&mut self, t0: f64, g: impl FnOnce(&mut [f64])) {
        self.restart = t0 == self.t_lo && self.g_mid.len() == self.g_lo.len();
        if self.restart {
            std::mem::swap(&mut self.g_lo, &mut self.g_mid);
        }
        self.t_lo = t0;
        g(&mut self.g_lo);
        self.g_hi.copy_from_slice(&self.g_lo);
    }

    /// After the roots `hits` (at the start time) were handled and
    /// [`Self::start`] began again there. A handled function takes its
    /// fresh start value (a handled event may change what it measures),
    /// and zero where that lies within [`SETTLED`] of zero on the side it
    /// came from, so that its crossing is not found a second time (the
    /// body formulation's joint limits were each engaged twice). With
    /// `keep_sides` (the other functions measure what they measured
    /// before), another function whose fresh value lies across zero from
    /// its last one by at most [`SETTLED`] keeps its last value: restarting
    /// projects the state onto its constraints, a round-off move that would
    /// otherwise carry the function past its root unseen (a symmetric
    /// body's second limit, reached a nanosecond after the first).
    pub(crate) fn restarted(&mut self, hits: &[EventHit], keep_sides: bool, state_kept: bool) {
        if keep_sides && self.restart {
            for (i, (new, old)) in self.g_lo.iter_mut().zip(&self.g_mid).enumerate() {
                let across = *old != 0.0 && (*old > 0.0) != (*new > 0.0) && new.abs() <= SETTLED;
                if across && hits.iter().all(|h| h.index != i) {
                    *new = *old;
                }
            }
        }
        for h in hits {
            if let (Some(g), Some(&fresh)) = (self.g_lo.get_mut(h.index), self.g_hi.get(h.index)) {
                let back = if h.direction < 0 { fresh > 0.0 } else { fresh < 0.0 };
                *g = if back && (state_kept || fresh.abs() <= SETTLED) { 0.0 } else { fresh };
            }
        }
    }

    /// The other functions that crossed at the last root [`Self::locate`]
    /// returned (the same `t`): a symmetric body's left and right joints
    /// reach their limits at the same instant, and a restart after the
    /// first would start past the second's root and never see it.
    pub(crate) fn simultaneous(&self) -> &[EventHit] {
        &self.simultaneous
    }

    /// Looks for sign changes on `(t_lo, t_hi]`: `g(t, out)` evaluates the
    /// functions anywhere in that interval. Returns the earliest root (the
    /// others crossing with it in [`Self::simultaneous`]); the search then
    /// starts again from it (or from `t_hi` when none).
    pub(crate) fn locate(&mut self, t_hi: f64, mut g: impl FnMut(f64, &mut [f64])) -> Option<EventHit> {
        self.simultaneous.clear();
        if self.is_empty() {
            return None;
        }
        g(t_hi, &mut self.g_hi);
        let changed = |lo: &[f64], hi: &[f64]| -> Option<usize> {
            // the crossing with the earliest secant estimate is found by the
            // bisection below; here: any crossing at all
            (0..lo.len()).find(|&i| crosses(lo[i], hi[i]))
        };
        if changed(&self.g_lo, &self.g_hi).is_none() {
            self.t_lo = t_hi;
            std::mem::swap(&mut self.g_lo, &mut self.g_hi);
            return None;
        }
        let (mut ta, mut tb) = (self.t_lo, t_hi);
        let tol = 100.0 * f64::EPSILON * (ta.abs().max(tb.abs()) + (tb - ta).abs());
        // g_lo stays g(ta), g_hi stays g(tb)
        let mut side = 0i8;
        let mut alpha: f64 = 1.0;
        for _ in 0..200 {
            if (tb - ta).abs() <= tol {
                break;
            }
            // the crossing whose secant root comes first
            let mut t_new = tb;
            for i in 0..self.g_lo.len() {
                if crosses(self.g_lo[i], self.g_hi[i]) {
                    let (ga, gb) = (self.g_lo[i], self.g_hi[i]);
                    let t = tb - (tb - ta) * gb / (gb - alpha * ga);
                    if t < t_new {
                        t_new = t;
                    }
                }
            }
            // keep the new point strictly inside the bracket
            let margin = 0.5 * tol;
            t_new = t_new.clamp(ta + margin, tb - margin);
            g(t_new, &mut self.g_mid);
            // Illinois: an end point kept twice in a row gets its value
            // weighted down (alpha scales g(ta) in the secant)
            if changed(&self.g_lo, &self.g_mid).is_some() {
                tb = t_new;
                std::mem::swap(&mut self.g_hi, &mut self.g_mid);
                alpha = if side == 1 { 0.5 * alpha } else { 1.0 };
                side = 1;
            } else {
                ta = t_new;
                std::mem::swap(&mut self.g_lo, &mut self.g_mid);
                alpha = if side == -1 { 2.0 * alpha } else { 1.0 };
                side = -1;
            }
        }
        // the earliest crossing on [ta, tb]: the largest relative change
        let mut index = 0;
        let mut best = -1.0;
        for i in 0..self.g_lo.len() {
            if crosses(self.g_lo[i], self.g_hi[i]) {
                let w = (self.g_hi[i] / (self.g_hi[i] - self.g_lo[i])).abs();
                if w > best {
                    best = w;
                    index = i;
                }
            }
        }
        let direction_of = |i: usize| if self.g_hi[i] > self.g_lo[i] { 1 } else { -1 };
        let direction = direction_of(index);
        for i in 0..self.g_lo.len() {
            if i != index && crosses(self.g_lo[i], self.g_hi[i]) {
                self.simultaneous.push(EventHit { index: i, t: tb, direction: direction_of(i) });
            }
        }
        self.t_lo = tb;
        std::mem::swap(&mut self.g_lo, &mut self.g_hi);
        Some(EventHit { index, t: tb, direction })
    }
}

/// A sign change from `a` to `b` (a zero at `a` does not count, a zero at
/// `b` does).
#[inline]
fn crosses(a: f64, b: f64) -> bool {
    (a < 0.0 && b >= 0.0) || (a > 0.0 && b <= 0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_the_earliest_of_two_roots() {
        let mut ev = EventState::new(2);
        let f = |t: f64, g: &mut [f64]| {
            g[0] = t - 0.7;
            g[1] = (t - 0.3) * (t + 5.0);
        };
        ev.start(0.0, |g| f(0.0, g));
        let hit = ev.locate(1.0, f).unwrap();
        assert_eq!(hit.index, 1);
        assert_eq!(hit.direction, 1);
        assert!((hit.t - 0.3).abs() < 1e-13, "{}", hit.t);
        let hit = ev.locate(1.0, f).unwrap();
        assert_eq!(hit.index, 0);
        assert!((hit.t - 0.7).abs() < 1e-13);
        assert!(ev.locate(1.0, f).is_none());
    }

    #[test]
    fn roots_at_the_same_instant_are_all_reported() {
        // a left and a right joint reaching their limits together
        let f = |t: f64, g: &mut [f64]| {
            g[0] = 0.3 - t;
            g[1] = t - 0.5;
            g[2] = 0.3 - t;
        };
        let mut ev = EventState::new(3);
        ev.start(0.0, |g| f(0.0, g));
        let hit = ev.locate(1.0, f).unwrap();
        assert!((hit.t - 0.3).abs() < 1e-13);
        let mut all: Vec<(usize, i8)> = ev.simultaneous().iter().map(|h| (h.index, h.direction)).collect();
        all.push((hit.index, hit.direction));
        all.sort();
        assert_eq!(all, [(0, -1), (2, -1)]);
        assert!(ev.simultaneous().iter().all(|h| h.t == hit.t));
        // the next root is alone
        let hit = ev.locate(1.0, f).unwrap();
        assert_eq!((hit.index, ev.simultaneous().len()), (1, 0));
    }

    #[test]
    fn a_root_moved_back_by_a_restart_is_not_found_again() {
        // a root of g = t − 0.3 handled at 0.3; the restarted state's
        // function starts 1e-12 on the side it came from
        let f = |t: f64, g: &mut [f64]| g[0] = t - 0.3 - 1e-12;
        let hit = EventHit { index: 0, t: 0.3, direction: 1 };
        let mut ev = EventState::new(1);
        ev.start(0.3, |g| f(0.3, g));
        assert!(ev.clone().locate(0.5, f).is_some(), "found again without settling");
        ev.restarted(&[hit], true, false);
        assert!(ev.locate(0.5, f).is_none());
        // one further than SETTLED is a crossing still to come
        let f = |t: f64, g: &mut [f64]| g[0] = t - 0.3 - 1e-3;
        let mut ev = EventState::new(1);
        ev.start(0.3, |g| f(0.3, g));
        ev.restarted(&[hit], true, false);
        assert!((ev.locate(0.5, f).unwrap().t - 0.301).abs() < 1e-12);
        // unless the handling kept the state (a joint limit engaged): then
        // the handled crossing is not found a second time, however far the
        // function was found back (a suspended 3-dof limit's reading jumps
        // by 2|d| where it comes back into force)
        let mut ev = EventState::new(1);
        ev.start(0.3, |g| f(0.3, g));
        ev.restarted(&[hit], true, true);
        assert!(ev.locate(0.5, f).is_none());
    }

    #[test]
    fn a_restart_does_not_carry_a_function_past_its_root_unseen() {
        // roots at 0.3 (handled) and 0.3 + 1e-12, the restart's state
        // already 1e-12 past the second
        let f = |t: f64, g: &mut [f64]| {
            g[0] = 0.3 - t;
            g[1] = 0.3 + 1e-12 - t;
        };
        let moved = |t: f64, g: &mut [f64]| {
            f(t, g);
            g[1] = -1e-12;
        };
        let mut ev = EventState::new(2);
        ev.start(0.0, |g| f(0.0, g));
        let hit = ev.locate(1.0, f).unwrap();
        assert_eq!(hit.index, 0);
        let mut lost = ev.clone();
        lost.start(hit.t, |g| moved(hit.t, g));
        lost.restarted(&[hit], false, false);
        assert!(lost.locate(1.0, f).is_none(), "without keep_sides the root is behind the restart");
        ev.start(hit.t, |g| moved(hit.t, g));
        ev.restarted(&[hit], true, false);
        assert_eq!(ev.locate(1.0, f).expect("the second root").index, 1);
    }

    #[test]
    fn a_strongly_curved_function() {
        let mut ev = EventState::new(1);
        let f = |t: f64, g: &mut [f64]| g[0] = (t * 20.0).exp() - 2.0;
        ev.start(0.0, |g| f(0.0, g));
        let hit = ev.locate(1.0, f).unwrap();
        assert!((hit.t - 2f64.ln() / 20.0).abs() < 1e-13, "{}", hit.t);
        assert_eq!(hit.direction, 1);
    }
}
