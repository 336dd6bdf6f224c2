//! The data's floor: the E the still layer alone scores.

use super::*;

/// The data's floor (docs/validation.md): per experimental time, the still layer ahead of the
/// bore as digitised against the nominal depth, and the E of the ideal profile; then, where the
/// suite has gate runs, each closure's aligned E above that floor.
pub fn floor_section(profiles: &[Profile], gate: &[Record]) -> (String, Vec<Check>) {
    let mut md = String::new();
    let mut checks = vec![];
    let depth = Dam::shipped("janosi_d38").bed_m;
    let _ = writeln!(md, "## The data's floor\n");
    let _ = writeln!(
        md,
        "Ahead of the bore the layer is still and {:.1} cm deep, but the digitised profiles do not \
         read it so. Per experimental time: the digitised points more than {:.0} cm past the \
         experiment's toe, their mean height above the nominal depth, and the E of the ideal \
         profile (the experiment's own curve up to there, then the flat layer at {:.1} cm, both \
         sampled every millimetre): the least E any run can score at that time. Each closure's \
         aligned E (the paper's alignment) is then given above that floor; the target is the \
         best closure within 0.2 cm of it at every time.\n",
        depth * 100.0,
        experiment::STILL_PAST_TOE_M * 100.0,
        depth * 100.0
    );
    let floors: Vec<Option<experiment::Floor>> = profiles.iter().map(|p| experiment::floor(p, depth)).collect();
    let closures: Vec<&Record> = gate.iter().filter(|g| g.ok()).collect();
    let aligned: Vec<Vec<Option<f64>>> =
        closures.iter().map(|g| crate::validate::align::align(g, profiles).paper.e.clone()).collect();
    let mut head = "| t (s) | still points | still layer - depth (cm) | floor E (cm) |".to_string();
    let mut rule = "|---|---|---|---|".to_string();
    for g in &closures {
        head.push_str(&format!(" {} aligned E - floor |", g.closure));
        rule.push_str("---|");
    }
    let _ = writeln!(md, "{head}\n{rule}");
    for (i, (p, f)) in profiles.iter().zip(&floors).enumerate() {
        let mut row = match f {
            Some(f) => format!(
                "| {:.3} | {} | {:+.2} | {:.2} |",
                p.t,
                f.still_points,
                f.still_offset_m * 100.0,
                f.e_floor_m * 100.0
            ),
            None => format!("| {:.3} | 0 | - | - |", p.t),
        };
        for e in &aligned {
            let above = match (e.get(i).copied().flatten(), f) {
                (Some(e), Some(f)) => Some(e - f.e_floor_m),
                _ => None,
            };
            row.push_str(&format!(" {} |", fmt(above, 100.0, 2)));
        }
        let _ = writeln!(md, "{row}");
        if let Some(f) = f {
            let item = format!("data floor t = {:.3} s", p.t);
            checks.push(Check::new(&item, "floor E", f.e_floor_m * 100.0, "cm", None, Kind::Info));
            checks.push(Check::new(&item, "still layer - depth", f.still_offset_m * 100.0, "cm", None, Kind::Info));
            // the best closure at this time, against the floor
            let best = aligned.iter().filter_map(|e| e.get(i).copied().flatten()).reduce(f64::min);
            if let Some(b) = best {
                checks.push(Check::new(
                    &item,
                    "best aligned E - floor",
                    (b - f.e_floor_m) * 100.0,
                    "cm",
                    Some(0.2),
                    Kind::Target,
                ));
            }
        }
    }
    let mean_floor = crate::validate::align::mean(&floors.iter().map(|f| f.map(|f| f.e_floor_m)).collect::<Vec<_>>());
    let _ = writeln!(
        md,
        "\nThe best mean E any run could reach over the eight times: {} cm (the mean floor).\n",
        fmt(mean_floor, 100.0, 2)
    );
    (md, checks)
}
