//! The gate case janosi_d38 at dr = 4 mm, laminar, to t = 0.6 s: the bore's front advances at
//! its measured speed between 0.3 and 0.6 s within the round-off spread (Stoker 1.14 m/s,
//! experiment about 1.2 m/s), and no fluid particle crosses a wall.

mod common;
use remous::case::Overrides;
use remous::cpu::CpuSolver;
use remous::geometry::FLUID;

#[test]
fn janosi_d38_front_speed_and_no_leak() {
    let ov = Overrides { dr_m: Some(0.004), ..Default::default() };
    let case = common::load("janosi_d38", ov);
    let mut s = CpuSolver::new(&case);
    let mut fronts = vec![];
    for t in [0.3, 0.4, 0.5, 0.6] {
        s.run_to(t);
        let (_, front) = remous::surface_and_front(&case, &s.prm, &s.grid, &s.ps);
        fronts.push((t, front.expect("a front exists")));
    }
    // least-squares slope of x_front(t)
    let n = fronts.len() as f64;
    let (mt, mx) = (fronts.iter().map(|f| f.0).sum::<f64>() / n, fronts.iter().map(|f| f.1).sum::<f64>() / n);
    let num: f64 = fronts.iter().map(|f| (f.0 - mt) * (f.1 - mx)).sum();
    let den: f64 = fronts.iter().map(|f| (f.0 - mt).powi(2)).sum();
    let speed = num / den;
    println!("janosi_d38 dr = 4 mm: fronts {fronts:?}, speed {speed:.3} m/s, escaped {}", s.escaped);
    // measured 1.250 m/s (CPU path, `cargo test --release --test gate -- --nocapture`, solver of
    // f51a849); the margin is the round-off spread of the toe speeds, the most a change that
    // only reorders sums moved them (-0.14 to +0.09 m/s, docs/validation.md), rounded up
    const MEASURED_M_S: f64 = 1.250;
    const ROUNDOFF_M_S: f64 = 0.15;
    assert!(
        (speed - MEASURED_M_S).abs() <= ROUNDOFF_M_S,
        "front speed {speed} m/s, measured {MEASURED_M_S} within the round-off spread {ROUNDOFF_M_S}"
    );
    // nothing left the domain box, and no fluid particle passed the first layer of dummy
    // particles (their centres stand dr/2 behind the tank's inner faces x = 0, x = 1.18, y = 0;
    // a particle centre may sit a little past the face itself)
    assert_eq!(s.escaped, 0, "particles left the domain");
    let half = 0.5 * case.numerics.dr_m as f32;
    for i in 0..s.ps.len() {
        if s.ps.kind[i] == FLUID {
            let p = s.ps.pos[i];
            assert!(p[0] >= -half && p[0] <= 1.18 + half && p[1] >= -half, "fluid particle {i} inside a wall at {p:?}");
        }
    }
}

/// A gate lifted after a delay at a constant acceleration up to its lifting speed, then at that
/// speed until its stop: where the kinematics put it, in f64 (`Motion`) and as both paths take
/// it (`GpuMotion::at`, f32).
#[test]
fn a_gate_accelerated_to_its_top_speed_is_where_the_kinematics_put_it() {
    use remous::case::Motion;
    use remous::layout::GpuMotion;
    let (t0, a, top, stop) = (1.0 / 32.0, 20.0, 1.5, 0.3);
    let m = Motion {
        start_s: t0,
        velocity_m_s: [0.0, 0.0],
        acceleration_m_s2: [0.0, a],
        stop_after_m: Some(stop),
        top_speed_m_s: Some(top),
    };
    // 1.5 m/s after 0.075 s and 5.625 cm of travel; the rest of the 0.3 m at 1.5 m/s
    let t_top = top / a;
    let y_top = 0.5 * a * t_top * t_top;
    assert!((m.top_time() - t_top).abs() < 1e-12, "top time {}", m.top_time());
    let t_stop = t0 + t_top + (stop - y_top) / top;
    assert!((m.stop_time() - t_stop).abs() < 1e-9, "stop time {} against {t_stop}", m.stop_time());
    let g = GpuMotion::from_case(&m);
    for t in [0.0, t0, 0.05, t0 + t_top, 0.15, 0.25, t_stop + 0.01, 0.6] {
        let tau = (t.min(t_stop) - t0).max(0.0);
        let (y, v, acc) =
            if tau <= t_top { (0.5 * a * tau * tau, a * tau, a) } else { (y_top + top * (tau - t_top), top, 0.0) };
        let (v, acc) = if t >= t_stop || t <= t0 { (0.0, 0.0) } else { (v, acc) };
        let d = m.displacement(tau);
        assert!((d[1] - y).abs() < 1e-12 && d[0] == 0.0, "t = {t}: displacement {:?} against {y}", d);
        let [gd, gv, ga] = g.at(t as f32);
        assert!((gd[1] as f64 - y).abs() < 2e-6, "t = {t}: GpuMotion at {} against {y}", gd[1]);
        assert!((gv[1] as f64 - v).abs() < 2e-5, "t = {t}: GpuMotion speed {} against {v}", gv[1]);
        assert_eq!(ga[1] as f64, acc, "t = {t}: GpuMotion acceleration");
        assert_eq!([gd[0], gv[0], ga[0]], [0.0; 3]);
    }
    // a motion without a top speed keeps the earlier formula's bits
    let plain = GpuMotion::from_case(&Motion { top_speed_m_s: None, ..m.clone() });
    assert_eq!(plain.t_top, f32::MAX);
    let tau = 0.1f32;
    assert_eq!(plain.at(t0 as f32 + tau)[0][1], 0.5 * a as f32 * (t0 as f32 + tau - t0 as f32).powi(2));
}

/// The gate case's measures on particle sets with known answers: the air a jet encloses over
/// the layer, the level over a band, the peak of a field.
#[test]
fn enclosed_air_level_and_peak_on_known_shapes() {
    use remous::analysis::{enclosed_air, fluid_peak, level_over};
    use remous::geometry::{Particles, FLUID, WALL};
    let ov = Overrides { dr_m: Some(0.004), ..Default::default() };
    let case = remous::validate::shipped("janosi_d38", &ov);
    let dr = 0.004f32;
    let mut ps = Particles::default();
    let put = |x: f32, y: f32, kind: u32, ps: &mut Particles| {
        ps.pos.push([x, y]);
        ps.kind.push(kind);
    };
    // a bed of wall, a layer 4 cm deep from x = 0.40 to 0.80 m, and over x = 0.50-0.70 m a
    // "jet" 2 cm thick standing 4 cm above the layer, closed at both ends: an enclosed pocket
    // 0.20 m x 0.04 m, less the raster's one-cell growth of the water on each side
    let n = |a: f32, b: f32| ((b - a) / dr).round() as usize;
    for i in 0..n(0.36, 0.84) {
        put(0.36 + i as f32 * dr, -0.002, WALL, &mut ps);
    }
    for i in 0..n(0.40, 0.80) {
        for j in 0..10 {
            put(0.40 + (i as f32 + 0.5) * dr, (j as f32 + 0.5) * dr, FLUID, &mut ps);
        }
    }
    for i in 0..n(0.50, 0.70) {
        for j in 0..5 {
            put(0.50 + (i as f32 + 0.5) * dr, 0.08 + (j as f32 + 0.5) * dr, FLUID, &mut ps);
        }
    }
    for x in [0.50f32, 0.70] {
        for j in 0..10 {
            put(x, 0.04 + j as f32 * dr, FLUID, &mut ps);
        }
    }
    let prm = remous::layout::SimParams::new(&case, ps.len(), 0.15);
    let area = enclosed_air(&prm, &ps, 0.39);
    // between the layer's top (0.04) and the jet's underside (0.08), x 0.50-0.70: at most 0.2 x
    // 0.04 = 8e-3; the water grown by a cell each side leaves about 0.19 x 0.024
    assert!(area > 3.5e-3 && area < 6.0e-3, "enclosed air {area} m^2");
    assert_eq!(enclosed_air(&prm, &ps, 0.75), 0.0, "no air enclosed past 0.75 m");
    // without the jet's right end the air reaches the sky
    let open: Vec<usize> = (0..ps.len()).filter(|&i| !(ps.pos[i][0] == 0.70 && ps.pos[i][1] >= 0.04)).collect();
    let ps2 = Particles {
        pos: open.iter().map(|&i| ps.pos[i]).collect(),
        kind: open.iter().map(|&i| ps.kind[i]).collect(),
        ..Default::default()
    };
    assert_eq!(enclosed_air(&prm, &ps2, 0.39), 0.0, "an open fold encloses nothing");
    // level over 0.45-0.50 m: the layer's top particles at 0.038 m
    let l = level_over(&prm, &ps, [0.45, 0.49]).unwrap();
    assert!((l - 0.038).abs() < 1e-6, "level {l}");
    assert_eq!(level_over(&prm, &ps, [0.9, 1.0]), None);
    let values: Vec<f32> = (0..ps.len()).map(|i| ps.pos[i][0] + ps.pos[i][1]).collect();
    let (v, at) = fluid_peak(&ps, &values).unwrap();
    assert!((v - (0.798 + 0.038)).abs() < 1e-5 && (at[0] - 0.798).abs() < 1e-5, "{v} at {at:?}");
}
