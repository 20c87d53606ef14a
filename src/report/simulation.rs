//! `simulate`'s report: one run beside the formula as a table, the trajectory's and the
//! frequency scan's CSV columns, and the scan's table.

use super::columns::Column;
use super::si;
use crate::simulate::Sample;
use crate::simulate::report::{FrequencyScan, GaitFigures, ScanPoint, SimulationReport};

/// `simulate`'s table: how the run ended, its damping cases, and the simulated figures beside
/// the formula's.
pub fn simulation_table(r: &SimulationReport) -> String {
    let (s, a) = (&r.simulated, &r.analytic);
    let modes = if r.modes == 1 {
        "1 mode".to_string()
    } else {
        format!("{} modes", r.modes)
    };
    let mut t = format!(
        "{modes}, damping ratio {}, {} periods from rest: {}\n",
        r.damping_ratio,
        r.periods,
        if r.settled && r.orbit_period == 1 {
            format!("settled (the last {} steps agree)", r.averaged_periods)
        } else if r.settled {
            format!(
                "settled to a period-{} orbit (mean over the last {} steps)",
                r.orbit_period, r.averaged_periods
            )
        } else {
            format!(
                "NOT settled: the last {} steps have mean {} and spread {}\n  \
                 (ended at the period limit; try more --max-cycles, more damping, or a looser --settle)",
                r.averaged_periods,
                si(s.step_length, "m"),
                si(s.step_spread, "m")
            )
        }
    );
    if r.cases.len() > 1 {
        t.push_str("damping cases (the worst is reported below):\n");
        for c in &r.cases {
            t.push_str(&format!(
                "  xi = {:<8.4} {:>14}  slip fraction {:.4}  {}\n",
                c.damping_ratio,
                si(c.speed, "m/s"),
                c.slip_fraction,
                if c.settled { "settled" } else { "NOT settled" }
            ));
        }
    }
    let si = si;
    // a spread below the rounding of the step itself is none
    let spread = if s.step_spread <= 1e-12 * s.step_length.abs() {
        0.0
    } else {
        s.step_spread
    };
    let rows = [
        ("", "simulated".to_string(), "formula".to_string()),
        ("average speed", si(s.speed, "m/s"), si(a.speed, "m/s")),
        (
            "step length",
            si(s.step_length, "m"),
            si(a.step_length, "m"),
        ),
        ("step spread", si(spread, "m"), String::new()),
        (
            "slip fraction",
            format!("{:.4}", s.slip_fraction),
            String::new(),
        ),
        ("peak friction", si(s.peak_friction, "N"), String::new()),
    ];
    let vertical = super::search::vertical_line(&s.vertical);
    for (name, simulated, formula) in rows {
        let line = format!("  {name:<26} {simulated:>14} {formula:>14}");
        t.push_str(line.trim_end());
        t.push('\n');
    }
    t.push_str(&format!(
        "  natural frequency f0 (free tip, eq. 30) {}; with the tip stuck the leg's lowest is {}\n",
        si(a.natural_frequency, "Hz"),
        si(s.stick_fundamental, "Hz")
    ));
    match r.relative_difference {
        Some(d) => t.push_str(&format!(
            "  relative difference of speed (simulated - formula)/formula: {:+.2}%\n",
            100.0 * d
        )),
        None => t.push_str("  the formula predicts no net motion (speed 0)\n"),
    }
    t.push_str(&format!("  vertical: {vertical}\n"));
    let frequency = 1.0 / (s.step_length / s.speed);
    let gait = gait_line(s.gait.as_ref(), frequency, s.vertical.simulated);
    t.push_str(&format!("  gait: {gait}\n"));
    t
}

/// The steady gait in words, beside a run from rest at drive frequency `frequency`.
pub fn gait_line(g: Option<&GaitFigures>, frequency: f64, vertical: bool) -> String {
    let Some(g) = g else {
        return if vertical {
            "not solved for with the vertical model (flight makes the period map less smooth): \
             the run's figures stand"
                .to_string()
        } else {
            "the solver found no periodic orbit from the run's end".to_string()
        };
    };
    let largest = g.floquet_multipliers.first().copied().unwrap_or(0.0);
    let orbit = match g.orbit_period {
        1 => String::new(),
        k => format!("period-{k} "),
    };
    if !g.stable {
        return format!(
            "the solver finds an unstable {orbit}gait at {} from the run's end (largest Floquet \
             multiplier {largest:.4}): the run from rest does not stay on it",
            si(g.speed, "m/s")
        );
    }
    if !g.reached_from_rest {
        return format!(
            "the solver finds a stable {orbit}gait at {} from the run's end (largest Floquet \
             multiplier {largest:.4}) that the run from rest has not reached: the figures above \
             are the run's",
            si(g.speed, "m/s")
        );
    }
    let estimate = g.startup_estimate.map_or(String::new(), |e| {
        format!(" (the multiplier alone predicts {e:.0})")
    });
    match g.startup_periods {
        Some(n) => format!(
            "stable {orbit}gait (largest Floquet multiplier {largest:.4}); from rest it reaches \
             99% of its speed in {n} periods, {}{estimate}",
            si(n as f64 / frequency, "s")
        ),
        None => format!("stable {orbit}gait (largest Floquet multiplier {largest:.4})"),
    }
}

/// `simulate --csv`: each sample of the trajectory, SI, in the shortest round-trip form.
pub fn sample_columns<'a>() -> Vec<Column<'a, Sample>> {
    let exact = |name: &'static str, unit, f: fn(&Sample) -> f64| {
        Column::text(name, move |s: &Sample| format!("{:?}", f(s))).with_unit(unit)
    };
    vec![
        exact("time", "s", |s| s.time),
        exact("voltage", "V", |s| s.voltage),
        exact("tip_position", "m", |s| s.tip),
        exact("body_position", "m", |s| s.body),
        exact("centre_of_mass", "m", |s| s.centre_of_mass),
        exact("friction_force", "N", |s| s.friction),
        exact("normal_force", "N", |s| s.normal_force),
        exact("tip_height", "m", |s| s.tip_height),
        Column::text("phase", |s: &Sample| {
            match (s.flying, s.slipping) {
                (true, _) => "flight",
                (false, true) => "slip",
                (false, false) => "stick",
            }
            .to_string()
        }),
    ]
}

/// `simulate --frequency-scan --csv`: each scanned frequency's speeds.
pub fn scan_columns<'a>() -> Vec<Column<'a, ScanPoint>> {
    vec![
        Column::number("frequency", "Hz", |p: &ScanPoint| p.frequency),
        Column::number("simulated_speed", "m/s", |p: &ScanPoint| p.simulated_speed),
        Column::number("analytic_speed", "m/s", |p: &ScanPoint| p.analytic_speed),
        Column::text("settled", |p: &ScanPoint| p.settled.to_string()),
    ]
}

/// The frequency scan's table under `title`: each frequency's speeds, the peak, and how far
/// the formula agrees.
pub fn scan_table(title: &str, modes: usize, scan: &FrequencyScan) -> String {
    let mut t = format!(
        "{title}: frequency scan, {modes} modes\n  {:>12} {:>14} {:>14} {:>9} {:>8}\n",
        "frequency", "simulated", "formula", "diff", "settled"
    );
    for p in &scan.points {
        t.push_str(&format!(
            "  {:>12} {:>14} {:>14} {:>+8.1}% {:>8}\n",
            si(p.frequency, "Hz"),
            si(p.simulated_speed, "m/s"),
            si(p.analytic_speed, "m/s"),
            100.0 * (p.simulated_speed - p.analytic_speed) / p.analytic_speed,
            p.settled
        ));
    }
    t.push_str(&format!(
        "simulated speed peaks at {}\n",
        si(scan.peak_frequency, "Hz")
    ));
    t.push_str(&match scan.agreement_ceiling {
        Some(f) => format!(
            "the formula agrees within 10% at every scanned frequency up to {}\n",
            si(f, "Hz")
        ),
        None => "the formula is off by more than 10% already at the lowest scanned frequency\n"
            .to_string(),
    });
    t
}
