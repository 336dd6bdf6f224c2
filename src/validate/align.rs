//! Timing told apart from shape: the gate runs keep their free surface at a fine interval over a
//! window before each experimental time, so that a run can be compared with the experiment at
//! equal times, at the paper's alignment (the simulation 43 ms earlier) and at the best single
//! shift over all the experimental times. What remains after the alignment is the shape.

use super::experiment::{self, Profile};
use super::Record;

/// The surfaces are kept every SHIFT_STEP_S from 0 to SHIFT_MAX_S before each experimental time.
pub const SHIFT_STEP_S: f64 = 0.004;
pub const SHIFT_MAX_S: f64 = 0.100;
/// The paper's alignment: its simulated t = 0.176 s shown against the experiment's 0.219 s.
pub const PAPER_SHIFT_S: f64 = 0.043;

/// Every shift kept (s, the simulation that much earlier than the experiment), ascending: the
/// grid of SHIFT_STEP_S and the paper's.
pub fn shifts() -> Vec<f64> {
    let n = (SHIFT_MAX_S / SHIFT_STEP_S).round() as usize;
    let mut v: Vec<f64> = (0..=n).map(|k| k as f64 * SHIFT_STEP_S).collect();
    v.push(PAPER_SHIFT_S);
    v.sort_by(|a, b| a.total_cmp(b));
    v.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
    v
}

/// The simulated time compared with the experiment's `t` at `shift` (rounded to the ns, so that
/// the output times and the look-ups agree to the bit).
pub fn shifted(t: f64, shift: f64) -> f64 {
    ((t - shift) * 1e9).round() / 1e9
}

/// The output times a gate run keeps its surface at: every shift before every experimental time.
pub fn window_times(exp_times: &[f64]) -> Vec<f64> {
    let mut v: Vec<f64> =
        exp_times.iter().flat_map(|&t| shifts().into_iter().map(move |s| shifted(t, s))).filter(|&t| t > 0.0).collect();
    v.sort_by(|a, b| a.total_cmp(b));
    v.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
    v
}

/// One basis of comparison: a shift per experimental time (the same for all), E(t) and the toe.
#[derive(Clone, Debug, Default)]
pub struct Basis {
    /// The shift (s) of this basis; None where the best shift could not be found.
    pub shift: Option<f64>,
    /// E (m) at each experimental time.
    pub e: Vec<Option<f64>>,
    /// E (m) with d2 over the surface particles of the outer outline only.
    pub e_outer: Vec<Option<f64>>,
    /// The run's toe (m) at each experimental time.
    pub toe: Vec<Option<f64>>,
}

impl Basis {
    pub fn mean_e(&self) -> Option<f64> {
        mean(&self.e)
    }
    pub fn mean_e_outer(&self) -> Option<f64> {
        mean(&self.e_outer)
    }
}

/// The mean of a row, None if any is missing.
pub fn mean(v: &[Option<f64>]) -> Option<f64> {
    let s: Option<f64> = v.iter().copied().sum();
    s.map(|s| s / v.len().max(1) as f64)
}

/// The comparison of a run with the experiment on the three bases, and the mean E at every
/// shift of the grid (the curve the best shift is the minimum of).
#[derive(Clone, Debug, Default)]
pub struct Alignment {
    pub equal: Basis,
    pub paper: Basis,
    pub best: Basis,
    /// (shift, mean E over the experimental times) on the grid of SHIFT_STEP_S.
    pub curve: Vec<(f64, Option<f64>)>,
}

/// E at one time and shift: the full E, and E with d2 over the outer outline.
fn errors_at(rec: &Record, p: &Profile, shift: f64) -> (Option<f64>, Option<f64>) {
    let Some(s) = rec.surface_at(shifted(p.t, shift)) else { return (None, None) };
    let all: Vec<[f64; 2]> = s.points.iter().map(|q| [q[0] as f64, q[1] as f64]).collect();
    let e = experiment::surface_error(p, &all);
    let outer: Vec<[f64; 2]> = all.iter().zip(&s.outer).filter(|(_, o)| **o).map(|(q, _)| *q).collect::<Vec<_>>();
    let e_outer = if s.outer.len() == all.len() { experiment::surface_error_split(p, &all, &outer) } else { None };
    (e, e_outer)
}

fn basis(rec: &Record, profiles: &[Profile], shift: Option<f64>) -> Basis {
    let Some(s) = shift else {
        let none = vec![None; profiles.len()];
        return Basis { shift, e: none.clone(), e_outer: none.clone(), toe: none };
    };
    let (e, e_outer) = profiles.iter().map(|p| errors_at(rec, p, s)).unzip();
    let toe = profiles.iter().map(|p| rec.front_at(shifted(p.t, s))).collect();
    Basis { shift, e, e_outer, toe }
}

/// The shift of least mean E over the curve's points where every time has an E (ties: the
/// smaller shift).
pub fn best_shift(curve: &[(f64, Option<f64>)]) -> Option<(f64, f64)> {
    curve.iter().filter_map(|(s, e)| e.map(|e| (*s, e))).fold(None, |best, (s, e)| match best {
        Some((_, b)) if b <= e => best,
        _ => Some((s, e)),
    })
}

/// A run against the experiment on the three bases.
pub fn align(rec: &Record, profiles: &[Profile]) -> Alignment {
    let grid: Vec<f64> =
        shifts().into_iter().filter(|s| (s / SHIFT_STEP_S - (s / SHIFT_STEP_S).round()).abs() < 1e-9).collect();
    let curve: Vec<(f64, Option<f64>)> = grid
        .iter()
        .map(|&s| {
            let e: Vec<Option<f64>> = profiles.iter().map(|p| errors_at(rec, p, s).0).collect();
            (s, mean(&e))
        })
        .collect();
    let best = best_shift(&curve).map(|b| b.0);
    Alignment {
        equal: basis(rec, profiles, Some(0.0)),
        paper: basis(rec, profiles, Some(PAPER_SHIFT_S)),
        best: basis(rec, profiles, best),
        curve,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::validate::SurfaceAt;

    /// A bore whose front stands at 0.4 + 1.2 t m: the layer at 4 cm ahead of it, 10 cm
    /// behind, a vertical face between, sampled every 5 mm.
    fn bore(t: f64) -> Vec<[f64; 2]> {
        let xf = 0.4 + 1.2 * t;
        let mut v: Vec<[f64; 2]> =
            (0..=130).map(|i| 0.38 + i as f64 * 0.005).map(|x| [x, if x < xf { 0.10 } else { 0.04 }]).collect();
        v.push([xf, 0.07]);
        v.sort_by(|a, b| a[0].total_cmp(&b[0]));
        v
    }

    #[test]
    fn the_shift_of_a_run_that_runs_ahead_is_found() {
        let exp_times = [0.156, 0.219, 0.281, 0.343, 0.406, 0.468, 0.531, 0.593];
        let profiles: Vec<Profile> = exp_times.iter().map(|&t| Profile { t, points: bore(t) }).collect();
        for ahead in [0.024, 0.052, 0.0] {
            // the run's surface at simulated time tau is the experiment's at tau + ahead
            let times = window_times(&exp_times);
            let surfaces = times
                .iter()
                .map(|&t| {
                    let points: Vec<[f32; 2]> = bore(t + ahead).iter().map(|p| [p[0] as f32, p[1] as f32]).collect();
                    let outer = vec![true; points.len()];
                    SurfaceAt { t, points, outer }
                })
                .collect();
            let rec = Record {
                times: times.clone(),
                fronts: times.iter().map(|t| Some(0.4 + 1.2 * (t + ahead))).collect(),
                surfaces,
                ..Record::default()
            };
            let a = align(&rec, &profiles);
            let (s, e) = best_shift(&a.curve).unwrap();
            assert!((s - ahead).abs() < 1e-9, "found {s}, ran ahead by {ahead}");
            assert!(e < 1e-4, "E at the best shift {e}");
            assert_eq!(a.best.shift, Some(s));
            assert!(a.best.mean_e().unwrap() < 1e-4);
            if ahead > 0.0 {
                // at equal times the front is 1.2 m/s x ahead out of place
                assert!(a.equal.mean_e().unwrap() > 5e-4 && a.equal.mean_e().unwrap() > 10.0 * e, "{:?}", a.equal.e);
            }
            // the toe at the best shift is the experiment's
            for (p, toe) in profiles.iter().zip(&a.best.toe) {
                assert!((toe.unwrap() - (0.4 + 1.2 * p.t)).abs() < 1e-9);
            }
            assert_eq!(a.paper.shift, Some(PAPER_SHIFT_S));
        }
    }

    #[test]
    fn shifts_and_windows() {
        let s = shifts();
        assert_eq!(s.len(), 27);
        assert!(s.contains(&PAPER_SHIFT_S) && s[0] == 0.0 && (s[26] - 0.1).abs() < 1e-12);
        let w = window_times(&[0.156]);
        assert_eq!(w.len(), 27);
        assert!(w.contains(&shifted(0.156, 0.043)) && w.contains(&0.156));
        assert_eq!(
            best_shift(&[(0.0, Some(2.0)), (0.004, Some(1.0)), (0.008, Some(1.0)), (0.012, None)]),
            Some((0.004, 1.0))
        );
    }
}
