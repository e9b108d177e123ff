//! The five-panel plot of the monolithic run, `drive.png`.

use std::path::Path;

use anyhow::Result;

use super::crossings::crossings;
use super::monolithic::Row;
use crate::plot::{save, Panel, RefLine, Series, PALETTE};

/// Plots frequency, forces, battery, state of charge and the energy budget against time;
/// `f_star` is the constant-speed steady state [Hz].
pub fn plot(rows: &[Row], f_star: f64, path: &Path) -> Result<()> {
    let col = |y: fn(&Row) -> f64| rows.iter().map(|r| (r.time_s, y(r))).collect::<Vec<_>>();
    // One point per revolution: 1 / its period, at its middle.
    let per_rev: Vec<(f64, f64)> = crossings(rows, 0.0)
        .windows(2)
        .map(|c| (0.5 * (c[0].0 + c[1].0), 1.0 / (c[1].0 - c[0].0)))
        .collect();
    let freq = Panel {
        title: "Spin-up from rest: crank (flapping) frequency".into(),
        x_label: "time t [s]".into(),
        y_label: "frequency [Hz]".into(),
        series: vec![
            Series::line(
                "crank speed / 2 pi",
                col(|r| r.crank_frequency_hz),
                PALETTE[0],
            )
            .thin(),
            Series::line("1 / period of each revolution", per_rev, PALETTE[2]).with_markers(),
        ],
        lines: vec![RefLine {
            label: format!("constant-speed steady state f* = {f_star:.4} Hz"),
            value: f_star,
            vertical: false,
            color: PALETTE[1],
        }],
        headroom: 0.3,
        legend: Some(plotters::prelude::SeriesLabelPosition::LowerRight),
        ..Default::default()
    };
    let forces = Panel {
        title: "Lift and thrust".into(),
        x_label: "time t [s]".into(),
        y_label: "force [N]".into(),
        series: vec![
            Series::line("lift", col(|r| r.lift_n), PALETTE[0]).thin(),
            Series::line("thrust", col(|r| r.thrust_n), PALETTE[1]).thin(),
        ],
        headroom: 0.25,
        ..Default::default()
    };
    let battery = Panel {
        title: "Battery".into(),
        x_label: "time t [s]".into(),
        y_label: "voltage [V], current [A]".into(),
        series: vec![
            Series::line("terminal voltage", col(|r| r.battery_voltage_v), PALETTE[0]),
            Series::line(
                "open-circuit voltage",
                col(|r| r.open_circuit_voltage_v),
                PALETTE[5],
            )
            .dashed(),
            Series::line("battery current", col(|r| r.battery_current_a), PALETTE[1]).thin(),
        ],
        headroom: 0.3,
        ..Default::default()
    };
    let soc = Panel {
        title: "State of charge".into(),
        x_label: "time t [s]".into(),
        y_label: "SOC [%]".into(),
        series: vec![Series::line(
            "state of charge",
            col(|r| 100.0 * r.state_of_charge),
            PALETTE[2],
        )],
        headroom: 0.2,
        ..Default::default()
    };
    let (k0, p0) = (rows[0].kinetic_energy_j, rows[0].potential_energy_j);
    let stored: Vec<(f64, f64)> = rows
        .iter()
        .map(|r| {
            (
                r.time_s,
                r.kinetic_energy_j + r.potential_energy_j - k0 - p0,
            )
        })
        .collect();
    let budget = Panel {
        title: "Energy budget".into(),
        x_label: "time t [s]".into(),
        y_label: "energy [J]".into(),
        series: vec![
            Series::line(
                "battery energy (int V_oc i_b)",
                col(|r| r.battery_energy_j),
                PALETTE[0],
            ),
            Series::line("aerodynamic work", col(|r| r.aero_work_j), PALETTE[1]),
            Series::line(
                "motor + gear + battery losses",
                col(Row::losses),
                PALETTE[2],
            ),
            Series::line("gear loss", col(|r| r.gear_loss_j), PALETTE[4]).thin(),
            Series::line("copper loss", col(|r| r.copper_loss_j), PALETTE[3]).thin(),
            Series::line("stored mechanical energy change", stored, PALETTE[5]).dashed(),
        ],
        headroom: 0.1,
        legend: Some(plotters::prelude::SeriesLabelPosition::UpperLeft),
        ..Default::default()
    };
    save(path, &[freq, forces, battery, soc, budget], 1000, 340)
}
