//! Stoker's (1957) shallow-water solution of an instant dam break onto a wet bed
//! (docs/physics.md section 5): depth h2 and speed S of the bore.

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

/// Stoker's depth profile at time t > 0 for a dam at x0 (reservoir at x < x0, depth h0; still
/// layer h1 downstream): undisturbed reservoir, centred rarefaction h = (2 c0 - xi/t)^2 / (9 g),
/// plateau h2 and the bore at x0 + S t.
pub fn depth(h0: f64, h1: f64, g: f64, x0: f64, t: f64, x: f64) -> f64 {
    let (h2, u2, s) = wet_dam_break(h0, h1, g);
    let c0 = (g * h0).sqrt();
    let c2 = (g * h2).sqrt();
    let xi = x - x0;
    if t <= 0.0 {
        return if xi < 0.0 { h0 } else { h1 };
    }
    if xi <= -c0 * t {
        h0
    } else if xi <= (u2 - c2) * t {
        let c = (2.0 * c0 - xi / t) / 3.0;
        c * c / g
    } else if xi <= s * t {
        h2
    } else {
        h1
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    /// The values docs/physics.md section 5 quotes, and the solution checked against Stoker's
    /// (1957, Water Waves, section 10.8) conditions written independently of the solve above:
    /// mass and momentum conserved across the bore in its own frame, h2 (S - u2) = h1 S and
    /// h2 (S - u2)^2 + g h2^2/2 = h1 S^2 + g h1^2/2, and the rarefaction's Riemann invariant
    /// u2 + 2 sqrt(g h2) = 2 sqrt(g h0).
    #[test]
    fn physics_md_values() {
        let g = 9.81;
        for (h1, want_h2, want_s) in [(0.018, 0.0634, 1.186), (0.038, 0.0832, 1.141)] {
            let (h2, u2, s) = wet_dam_break(0.15, h1, g);
            assert!((h2 - want_h2).abs() < 2e-4 && (s - want_s).abs() < 2e-3, "{h2} {s}");
            let mass = h2 * (s - u2) - h1 * s;
            let momentum = h2 * (s - u2).powi(2) + 0.5 * g * h2 * h2 - h1 * s * s - 0.5 * g * h1 * h1;
            let riemann = u2 + 2.0 * (g * h2).sqrt() - 2.0 * (g * 0.15f64).sqrt();
            assert!(
                mass.abs() < 1e-12 && momentum.abs() < 1e-12 && riemann.abs() < 1e-12,
                "{mass} {momentum} {riemann}"
            );
        }
    }

    #[test]
    fn depth_profile_is_continuous_through_the_rarefaction() {
        let (h0, h1, g, t) = (0.15, 0.038, 9.81, 0.3);
        let (h2, _, s) = wet_dam_break(h0, h1, g);
        let c0 = (g * h0).sqrt();
        assert!((depth(h0, h1, g, 0.38, t, 0.38 - c0 * t + 1e-9) - h0).abs() < 1e-6);
        assert!((depth(h0, h1, g, 0.38, t, 0.38 + s * t - 1e-6) - h2).abs() < 1e-12);
        assert_eq!(depth(h0, h1, g, 0.38, t, 0.38 + s * t + 1e-6), h1);
        // the rarefaction meets the plateau continuously
        let mut prev = h0;
        for i in 0..400 {
            let x = 0.38 - c0 * t + i as f64 * (c0 + s) * t / 400.0;
            let d = depth(h0, h1, g, 0.38, t, x);
            assert!(d <= prev + 1e-9 && prev - d < 2e-3, "{x} {d} {prev}");
            prev = d;
        }
    }
}
