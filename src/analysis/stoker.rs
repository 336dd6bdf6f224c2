//! Stoker's (1957) shallow-water solution of an instant dam break onto a wet bed
//! (PHYSICS.md section 5): depth h2 and speed S of the bore.

/// (h2, u2, bore speed S) for reservoir depth h0 and downstream depth h1 > 0.
pub fn wet_dam_break(h0: f64, h1: f64, g: f64) -> (f64, f64, f64) {
    let c0 = (g * h0).sqrt();
    // residual of the matching condition: rarefaction u2 = 2 (c0 - c2) equals bore u2
    let f = |h2: f64| {
        let s = (g * h2 * (h2 + h1) / (2.0 * h1)).sqrt();
        2.0 * (c0 - (g * h2).sqrt()) - s * (1.0 - h1 / h2)
    };
    let (mut lo, mut hi) = (h1 * (1.0 + 1e-12), h0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(mid) > 0.0 {
            lo = mid
        } else {
            hi = mid
        }
    }
    let h2 = 0.5 * (lo + hi);
    let s = (g * h2 * (h2 + h1) / (2.0 * h1)).sqrt();
    (h2, s * (1.0 - h1 / h2), s)
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn physics_md_values() {
        let (h2, _, s) = wet_dam_break(0.15, 0.018, 9.81);
        assert!((h2 - 0.0634).abs() < 2e-4 && (s - 1.186).abs() < 2e-3, "{h2} {s}");
        let (h2, _, s) = wet_dam_break(0.15, 0.038, 9.81);
        assert!((h2 - 0.0832).abs() < 2e-4 && (s - 1.141).abs() < 2e-3, "{h2} {s}");
    }
}
