//! The Janosi et al. (2004) free-surface profiles (data/janosi2004-d38, compiled into the binary
//! so that `remous validate` needs no file beside it) and the measures of docs/physics.md section 5:
//! the free-surface error E(t) and the bore's toe.

/// One digitised profile: time and polyline (metres), in the order of the file.
#[derive(Clone, Debug)]
pub struct Profile {
    pub t: f64,
    pub points: Vec<[f64; 2]>,
}

const FILES: [(f64, &str); 8] = [
    (0.156, include_str!("../../data/janosi2004-d38/d38_1.csv")),
    (0.219, include_str!("../../data/janosi2004-d38/d38_2.csv")),
    (0.281, include_str!("../../data/janosi2004-d38/d38_3.csv")),
    (0.343, include_str!("../../data/janosi2004-d38/d38_4.csv")),
    (0.406, include_str!("../../data/janosi2004-d38/d38_5.csv")),
    (0.468, include_str!("../../data/janosi2004-d38/d38_6.csv")),
    (0.531, include_str!("../../data/janosi2004-d38/d38_7.csv")),
    (0.593, include_str!("../../data/janosi2004-d38/d38_8.csv")),
];

/// Parse one profile file: a header line, then x, y, z in centimetres.
pub fn parse_profile(t: f64, text: &str) -> Result<Profile, String> {
    let mut points = vec![];
    for (n, line) in text.lines().enumerate().skip(1) {
        if line.trim().is_empty() {
            continue;
        }
        let v: Vec<f64> = line
            .split(',')
            .map(|s| s.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|e| format!("line {}: {e}", n + 1))?;
        if v.len() < 2 {
            return Err(format!("line {}: expected x, y, z", n + 1));
        }
        points.push([v[0] / 100.0, v[1] / 100.0]);
    }
    if points.len() < 2 {
        return Err("fewer than two points".into());
    }
    Ok(Profile { t, points })
}

/// The eight d = 38 mm profiles, in time order.
pub fn janosi_d38() -> Vec<Profile> {
    FILES.iter().map(|(t, s)| parse_profile(*t, s).expect("shipped profile parses")).collect()
}

/// Distance from a point to a segment.
fn segment_distance(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let l2 = dx * dx + dy * dy;
    let s = if l2 > 0.0 { (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2).clamp(0.0, 1.0) } else { 0.0 };
    let (qx, qy) = (a[0] + s * dx - p[0], a[1] + s * dy - p[1]);
    (qx * qx + qy * qy).sqrt()
}

/// Distance from a point to a polyline (compared as a curve, so folds count).
pub fn polyline_distance(p: [f64; 2], line: &[[f64; 2]]) -> f64 {
    line.windows(2).map(|w| segment_distance(p, w[0], w[1])).fold(f64::INFINITY, f64::min)
}

/// The x window of d2 in docs/physics.md section 5 (metres).
pub const WINDOW_M: [f64; 2] = [0.38, 1.03];

/// Free-surface error E = (d1 + d2)/2 in metres: d1 the mean distance from each experimental
/// point to the nearest surface particle, d2 the mean distance from each surface particle with
/// x in [`WINDOW_M`] to the polyline. None without surface particles in the window.
pub fn surface_error(profile: &Profile, surface: &[[f64; 2]]) -> Option<f64> {
    surface_error_split(profile, surface, surface)
}

/// [`surface_error`] with d1 over `surface` and d2 over `d2_points` (a subset of it: the outer
/// outline's particles, say). None without d2 points in the window.
pub fn surface_error_split(profile: &Profile, surface: &[[f64; 2]], d2_points: &[[f64; 2]]) -> Option<f64> {
    let inside: Vec<[f64; 2]> =
        d2_points.iter().copied().filter(|p| p[0] >= WINDOW_M[0] && p[0] <= WINDOW_M[1]).collect();
    if inside.is_empty() || surface.is_empty() {
        return None;
    }
    let d1 = profile
        .points
        .iter()
        .map(|e| surface.iter().map(|s| (s[0] - e[0]).hypot(s[1] - e[1])).fold(f64::INFINITY, f64::min))
        .sum::<f64>()
        / profile.points.len() as f64;
    let d2 = inside.iter().map(|&s| polyline_distance(s, &profile.points)).sum::<f64>() / inside.len() as f64;
    Some(0.5 * (d1 + d2))
}

/// The experiment's toe: the largest x at which the profile stands more than 1 cm above the
/// layer depth (docs/physics.md section 5), interpolated along the polyline.
pub fn toe(profile: &Profile, layer_depth: f64) -> Option<f64> {
    let lim = layer_depth + 0.01;
    let mut best: Option<f64> = None;
    for w in profile.points.windows(2) {
        let (a, b) = (w[0], w[1]);
        for (p, q) in [(a, b), (b, a)] {
            if p[1] > lim {
                let x = if q[1] <= lim { p[0] + (q[0] - p[0]) * (p[1] - lim) / (p[1] - q[1]) } else { p[0] };
                best = Some(best.map_or(x, |m: f64| m.max(x)));
            }
        }
    }
    best
}

/// Least-squares slope of y(x) over the pairs.
pub fn slope(pts: &[(f64, f64)]) -> Option<f64> {
    if pts.len() < 2 {
        return None;
    }
    let n = pts.len() as f64;
    let (mx, my) = (pts.iter().map(|p| p.0).sum::<f64>() / n, pts.iter().map(|p| p.1).sum::<f64>() / n);
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    (sxx > 0.0).then(|| sxy / sxx)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn profiles_parse_in_metres() {
        let p = janosi_d38();
        assert_eq!(p.len(), 8);
        for pr in &p {
            assert!(pr.points.len() > 40);
            assert!(pr.points.iter().all(|q| q[0] > 0.37 && q[0] < 1.04 && q[1] > 0.02 && q[1] < 0.13));
        }
        assert!(parse_profile(0.0, "h\n1,x,0\n2,3,0\n").is_err());
    }

    #[test]
    fn error_of_the_profile_itself_is_zero_and_grows_with_a_shift() {
        let p = &janosi_d38()[3];
        assert_eq!(surface_error(p, &p.points), Some(0.0));
        let up: Vec<[f64; 2]> = p.points.iter().map(|q| [q[0], q[1] + 0.01]).collect();
        let e = surface_error(p, &up).unwrap();
        assert!(e > 0.003 && e <= 0.01, "{e}");
        assert_eq!(surface_error(p, &[[0.1, 0.1]]), None);
    }

    #[test]
    fn toe_advances_at_about_1_2_m_s() {
        // docs/physics.md: the d38 toe advances at about 1.21 m/s over 0.28-0.59 s
        let pts: Vec<(f64, f64)> =
            janosi_d38().iter().filter(|p| p.t > 0.27).map(|p| (p.t, toe(p, 0.038).unwrap())).collect();
        let s = slope(&pts).unwrap();
        assert!((s - 1.21).abs() < 0.1, "toe speed {s}");
    }

    #[test]
    fn polyline_distance_of_a_fold() {
        let line = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        assert!((polyline_distance([0.5, 0.9], &line) - 0.1).abs() < 1e-12);
        assert!((polyline_distance([0.5, 0.2], &line) - 0.2).abs() < 1e-12);
    }
}
