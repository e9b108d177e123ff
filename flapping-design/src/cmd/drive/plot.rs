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
        lines: vec![RefLine {
            label: format!("constant-speed steady state f* = {f_star:.4} Hz"),
            value: f_star,
            vertical: false,
            color: PALETTE[1],
        }],
        legend: Some(plotters::prelude::SeriesLabelPosition::LowerRight),
        ..Panel::against_time(
            "Spin-up from rest: crank (flapping) frequency",
            "frequency [Hz]",
            0.3,
            vec![
                Series::line(
                    "crank speed / 2 pi",
                    col(|r| r.crank_frequency_hz),
                    PALETTE[0],
                )
                .thin(),
                Series::line("1 / period of each revolution", per_rev, PALETTE[2]).with_markers(),
            ],
        )
    };
    let forces = Panel::against_time(
        "Lift and thrust",
        "force [N]",
        0.25,
        vec![
            Series::line("lift", col(|r| r.lift_n), PALETTE[0]).thin(),
            Series::line("thrust", col(|r| r.thrust_n), PALETTE[1]).thin(),
        ],
    );
    let battery = Panel::against_time(
        "Battery",
        "voltage [V], current [A]",
        0.3,
        vec![
            Series::line("terminal voltage", col(|r| r.battery_voltage_v), PALETTE[0]),
            Series::line(
                "open-circuit voltage",
                col(|r| r.open_circuit_voltage_v),
                PALETTE[5],
            )
            .dashed(),
            Series::line("battery current", col(|r| r.battery_current_a), PALETTE[1]).thin(),
        ],
    );
    let soc = Panel::against_time(
        "State of charge",
        "SOC [%]",
        0.2,
        vec![Series::line(
            "state of charge",
            col(|r| 100.0 * r.state_of_charge),
            PALETTE[2],
        )],
    );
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
        legend: Some(plotters::prelude::SeriesLabelPosition::UpperLeft),
        ..Panel::against_time(
            "Energy budget",
            "energy [J]",
            0.1,
            vec![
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
        )
    };
    save(path, &[freq, forces, battery, soc, budget], 1000, 340)
}
