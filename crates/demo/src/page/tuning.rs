//! Gains and margins of the position loop against the paper's Table 2.

use steerfeel_report::{
    Axis, Cell, Figure, GainScheduleChart, Report, Rgb, Series, Table, XyChart,
};

use super::common::TABLE2_COLOR;
use crate::Summary;
use steerfeel_core::calibration::{SCHEDULE_SPEEDS_MPS, TABLE2_KD_S, TABLE2_KP};
use steerfeel_sim::margin_sweep::{MarginsTable, MIN_GAIN_MARGIN_DB, MIN_PHASE_MARGIN_DEG};

/// Gain schedules, margins against speed, and the table at Table 2's speeds.
pub fn tuning_section(r: &mut Report, s: &Summary, margins: &MarginsTable) {
    let t = &s.tuning;
    let sec = r.section("Position-loop gains and margins (paper Table 2)");
    sec.paragraph(format!(
        "The PID position loop's gain schedule against the paper's Table 2, and the gain and phase \
         margins of the linearized column EPS loop with each, hands off and with a relaxed grip. \
         Ours: smallest gain margin {:.1} dB, smallest phase margin {:.1} deg ({}). Table 2: {:.1} \
         dB, {:.1} deg ({}).",
        t.ours_min_gain_margin_db,
        t.ours_min_phase_margin_deg,
        if t.ours_meets_criteria {
            "at least 6 dB and 45 deg at every speed"
        } else {
            "below 6 dB / 45 deg somewhere"
        },
        t.table2_min_gain_margin_db,
        t.table2_min_phase_margin_deg,
        if t.table2_meets_criteria {
            "meets 6 dB / 45 deg everywhere".to_string()
        } else {
            format!(
                "misses 6 dB / 45 deg at {} km/h",
                t.table2_failing_speeds_kph
                    .iter()
                    .map(|v| format!("{v:.0}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        }
    ));
    let kph: Vec<f64> = margins.rows.iter().map(|p| p.speed_kph).collect();
    let table_kph: Vec<f64> = SCHEDULE_SPEEDS_MPS.iter().map(|v| v * 3.6).collect();
    for (id, name, unit, table2, ours) in [
        (
            "gains-p",
            "P gain",
            "",
            TABLE2_KP.to_vec(),
            margins.rows.iter().map(|p| p.ours.kp).collect::<Vec<_>>(),
        ),
        (
            "gains-d",
            "D gain",
            "s",
            TABLE2_KD_S.to_vec(),
            margins.rows.iter().map(|p| p.ours.kd_s).collect(),
        ),
    ] {
        let y = if unit.is_empty() {
            Axis::unitless(name)
        } else {
            Axis::new(name, unit)
        };
        sec.figure(Figure::new(
            id,
            format!(
                "{name} against speed: Table 2 (bars) and the schedule our controller runs (line, \
                 interpolated every 5 km/h)."
            ),
            GainScheduleChart::new(
                format!("{name} schedule"),
                Axis::new("Speed", "km/h"),
                y,
                Series::line("Table 2", &table_kph, &table2).with_color(TABLE2_COLOR),
                Series::line("ours", &kph, &ours).with_color(Rgb(0, 0, 0)),
            ),
        ));
    }
    type Pick = fn(&steerfeel_sim::margin_sweep::LoopPoint) -> f64;
    // Table 2 first, so our schedule is drawn on top where the two coincide (above 20 km/h).
    let pm: [(&str, bool, Pick); 4] = [
        ("Table 2, hands off", true, |p| p.phase_margin_hands_off_deg),
        ("Table 2, hands on", true, |p| p.phase_margin_hands_on_deg),
        ("ours, hands off", false, |p| p.phase_margin_hands_off_deg),
        ("ours, hands on", false, |p| p.phase_margin_hands_on_deg),
    ];
    let gm: [(&str, bool, Pick); 4] = [
        ("Table 2, hands off", true, |p| p.gain_margin_hands_off_db),
        ("Table 2, hands on", true, |p| p.gain_margin_hands_on_db),
        ("ours, hands off", false, |p| p.gain_margin_hands_off_db),
        ("ours, hands on", false, |p| p.gain_margin_hands_on_db),
    ];
    for (id, title, axis, unit, limit, picks) in [
        (
            "margins-phase",
            "Phase margin",
            "Phase margin",
            "deg",
            MIN_PHASE_MARGIN_DEG,
            pm,
        ),
        (
            "margins-gain",
            "Gain margin",
            "Gain margin",
            "dB",
            MIN_GAIN_MARGIN_DB,
            gm,
        ),
    ] {
        let mut chart = XyChart::new(
            format!("{title} against speed"),
            Axis::new("Speed", "km/h"),
            Axis::new(axis, unit),
        );
        for (i, (label, table2, pick)) in picks.iter().enumerate() {
            let ys: Vec<f64> = margins
                .rows
                .iter()
                .map(|p| pick(if *table2 { &p.table2 } else { &p.ours }))
                .collect();
            let color = if *table2 { TABLE2_COLOR } else { Rgb(0, 0, 0) };
            let series = if i % 2 == 0 {
                Series::line(*label, &kph, &ys)
            } else {
                Series::line_points(*label, &kph, &ys)
            };
            chart = chart.with_series(series.with_color(color));
        }
        chart = chart.with_target(Series::line(
            format!("required {limit:.0} {unit}"),
            &[0.0, 140.0],
            &[limit, limit],
        ));
        sec.figure(Figure::new(
            id,
            format!(
                "{title} of the position loop against speed with our schedule and with Table 2, \
                 hands off and relaxed hands on; the dashed line is the required {limit:.0} {unit}. \
                 Where the schedules have the same gains (20 km/h and up) their lines coincide."
            ),
            chart,
        ));
    }
    let mut tab = Table::new([
        "speed, km/h",
        "Table 2 P",
        "Table 2 D, s",
        "ours P",
        "ours D, s",
        "Table 2 min GM, dB",
        "Table 2 min PM, deg",
        "ours min GM, dB",
        "ours min PM, deg",
        "ours bandwidth, rad/s",
    ])
    .with_caption("Gains and margins at Table 2's speeds (minimum over hands off and on).");
    for p in margins
        .rows
        .iter()
        .filter(|p| (p.speed_kph / 20.0).fract() == 0.0)
    {
        tab.push_row(vec![
            Cell::number(p.speed_kph, 0),
            Cell::number(p.table2.kp, 2),
            Cell::number(p.table2.kd_s, 2),
            Cell::number(p.ours.kp, 2),
            Cell::number(p.ours.kd_s, 2),
            Cell::number(p.table2.min_gain_margin_db(), 1),
            Cell::number(p.table2.min_phase_margin_deg(), 1),
            Cell::number(p.ours.min_gain_margin_db(), 1),
            Cell::number(p.ours.min_phase_margin_deg(), 1),
            Cell::number(p.ours.bandwidth_hands_on_radps, 0),
        ]);
    }
    sec.table(tab);
    measured_section(sec, s);
}

/// The margins measured in the closed loop by sine injection, beside the model's above.
fn measured_section(sec: &mut steerfeel_report::Section, s: &Summary) {
    let m = &s.measured_margins;
    sec.paragraph(format!(
        "The same question asked of the real loop (docs/loop-margins.md; `steerfeel margins`): a \
         sine of three times the column's breakaway friction added to the personalized controller's assist command, stepped from 0.3 to \
         80 Hz, on the realistic plant and sensors, the wheel held on center by nothing, a relaxed \
         or firm arm, or the steering robot, normal style. The whole controller is in the loop, \
         not only the position loop: {} of {} conditions meet 6 dB and 45 deg. Where the model \
         above and the measurement differ, the measurement is the car's answer: hands off the \
         cancellation of the torsion-bar torque closes a loop through the steering wheel's 9.5 Hz \
         mode that the model leaves out.",
        m.meeting_bar, m.conditions
    ));
    let mut speeds: Vec<f64> = m.rows.iter().map(|r| r.speed_kph).collect();
    speeds.sort_by(f64::total_cmp);
    speeds.dedup();
    let mut header = vec!["tracker".to_string(), "hands".to_string()];
    header.extend(speeds.iter().map(|v| format!("{v:.0} km/h")));
    let mut t = Table::new(header).with_caption(
        "Measured gain margin (dB) / phase margin (deg), `-` where the band has no crossover, \
         `!` under 6 dB (either way: the gain may rise or, below a low-frequency crossover, \
         fall) or 45 deg.",
    );
    let mut keys: Vec<(String, &str)> = Vec::new();
    for r in &m.rows {
        let k = (format!("{:?}", r.tracker), r.hands);
        if !keys.contains(&k) {
            keys.push(k);
        }
    }
    let f = |x: Option<f64>, bar: f64, digits: usize| match x {
        None => "-".to_string(),
        Some(v) => format!("{v:.digits$}{}", if v < bar { "!" } else { "" }),
    };
    for (tracker, hands) in keys {
        let mut row = vec![Cell::text(tracker.to_uppercase()), Cell::text(hands)];
        for &v in &speeds {
            let cell = m
                .rows
                .iter()
                .find(|r| {
                    format!("{:?}", r.tracker) == tracker && r.hands == hands && r.speed_kph == v
                })
                .map_or("".to_string(), |r| {
                    let g = &r.margins;
                    let gm = match (g.gain_margin_db, g.lower_gain_margin_db) {
                        (Some(a), Some(b)) => Some(a.min(b)),
                        (a, b) => a.or(b),
                    };
                    format!(
                        "{} / {}",
                        f(gm, MIN_GAIN_MARGIN_DB, 1),
                        f(g.phase_margin_deg, MIN_PHASE_MARGIN_DEG, 0)
                    )
                });
            row.push(Cell::text(cell));
        }
        t.push_row(row);
    }
    sec.table(t);
}
