//! The sheet the gate drags up: particles above the layer by the gate, per closure and frame.

use super::*;

/// The sheet of water the gate drags up (analysis::gate_sheet): surface particles just
/// downstream of the gate above 0.10 m at the first four experimental times, per closure, with
/// the target each closure within twice laminar's count plus 10 at every frame.
pub fn sheet_section(gate: &[Record]) -> (String, Vec<Check>) {
    let mut md = String::new();
    let mut checks = vec![];
    let _ = writeln!(md, "## The sheet on the gate\n");
    let _ = writeln!(
        md,
        "Surface particles in {:.2} <= x < {:.2} m, y > {:.2} m (just downstream of the gate, where \
         the experiment has no water until the jet lands), at equal times. A closure whose eddy \
         viscosity meets the moving gate without a wall law drags a sheet of water up it; the target \
         is every closure within twice laminar's count plus 10 particles at every frame.\n",
        crate::analysis::SHEET_X_M[0],
        crate::analysis::SHEET_X_M[1],
        crate::analysis::SHEET_Y_M
    );
    let times: Vec<String> = SHEET_TIMES.iter().map(|t| format!("{t:.3} s")).collect();
    let _ = writeln!(md, "| closure | dr | {} |\n|---|---|{}", times.join(" | "), "---|".repeat(times.len()));
    let laminar: Vec<(f64, Vec<Option<usize>>)> =
        gate.iter().filter(|g| g.ok() && g.closure == "laminar").map(|g| (g.dr_m, sheet_counts(g))).collect();
    for g in gate.iter().filter(|g| g.ok()) {
        let c = sheet_counts(g);
        let cells: Vec<String> = c.iter().map(|x| x.map_or("-".into(), |x| x.to_string())).collect();
        let _ = writeln!(md, "| {} | {} | {} |", g.closure, mm(g.dr_m), cells.join(" | "));
        let lam = laminar.iter().find(|l| (l.0 - g.dr_m).abs() < 1e-12).map(|l| &l.1);
        let item = format!("sheet {} {}", g.closure, mm(g.dr_m));
        for (k, (t, x)) in SHEET_TIMES.iter().zip(&c).enumerate() {
            let limit = lam.and_then(|l| l[k]).filter(|_| g.closure != "laminar").map(|l| 2.0 * l as f64 + 10.0);
            let kind = if limit.is_some() { Kind::Target } else { Kind::Info };
            let q = format!("sheet at {t:.3} s");
            checks.push(Check::new(&item, &q, x.map_or(f64::NAN, |x| x as f64), "particles", limit, kind));
        }
    }
    (md, checks)
}
