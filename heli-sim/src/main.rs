//! `heli-sim`: the paper's scenario flown in-process as a co-simulation
//! (controller and plant exchanging values at each communication step), with
//! a CSV of the run and a summary on stdout. The CSV's columns are outputs of
//! the two FMUs, named and read by the FMUs' own variable rows.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::process::ExitCode;

use clap::error::ErrorKind;
use clap::{CommandFactory, Parser};
use fmi_core::{ValueReference, Variable};
use heli::sim::{self, Sample, SimConfig};
use heli::{ControllerParams, PlantParams, PlantState};

/// The paper's scenario flown in-process (no FMI calls): controller and
/// plant exchanging values at each communication step; a summary on stdout,
/// with --csv the run as a CSV (its columns the FMUs' output names).
#[derive(Parser, Debug)]
#[command(name = "heli-sim", version)]
struct Cli {
    /// Write the run to this CSV file.
    #[arg(long, value_name = "PATH")]
    csv: Option<String>,
    /// Stop time [s] (the run starts at 0 s).
    #[arg(long, value_name = "S", value_parser = positive, default_value_t = SimConfig::default().stop_time)]
    stop_time: f64,
    /// Communication step [s].
    #[arg(long, value_name = "S", value_parser = positive, default_value_t = SimConfig::default().step)]
    step: f64,
    /// Fraction of the mass lost at the mass drop (0 disables).
    #[arg(long, value_name = "F", default_value_t = PlantParams::default().mass_drop_fraction)]
    mass_drop_fraction: f64,
    /// Interval of the CSV rows [s].
    #[arg(long, value_name = "S", value_parser = positive, default_value_t = 0.01)]
    output_interval: f64,
}

/// A number, finite and > 0.
fn positive(text: &str) -> Result<f64, String> {
    let x: f64 = text
        .parse()
        .map_err(|_| format!("'{text}' is not a number"))?;
    if x.is_finite() && x > 0.0 {
        Ok(x)
    } else {
        Err(format!("{x} is not finite and > 0"))
    }
}

/// Where a column's value comes from: an output of the plant or of the
/// controller, by its value reference.
#[derive(Clone, Copy, Debug)]
enum Source {
    Plant(ValueReference),
    Controller(ValueReference),
}

/// A column of the CSV: an FMU's output row.
#[derive(Clone, Copy, Debug)]
struct Column {
    name: &'static str,
    source: Source,
}

impl Column {
    fn plant(row: &Variable) -> Column {
        Column {
            name: row.name,
            source: Source::Plant(row.value_reference),
        }
    }

    fn controller(row: &Variable) -> Column {
        Column {
            name: row.name,
            source: Source::Controller(row.value_reference),
        }
    }
}

/// The plant output `name`.
fn plant_output(name: &str) -> Column {
    let row = plant_interface::outputs::ROWS
        .iter()
        .find(|r| r.name == name);
    Column::plant(row.unwrap_or_else(|| panic!("the plant has no output {name}")))
}

/// The CSV's columns after `t`: the plant's position and velocity (its
/// outputs in the groups p and v), its attitude angles, the controller's
/// outputs on no bus, the actuators (its outputs on their bus), the plant's
/// mass.
fn columns() -> Vec<Column> {
    let plant = &plant_interface::outputs::ROWS;
    let controller = &heli_controller::outputs::ROWS;
    let actuators = heli_bus::ACTUATORS.terminal.name;
    let mut cols: Vec<Column> = plant
        .iter()
        .filter(|r| r.group == "p" || r.group == "v")
        .map(Column::plant)
        .collect();
    cols.extend(["phi", "theta", "psi"].map(plant_output));
    cols.extend(
        controller
            .iter()
            .filter(|r| r.terminal.is_empty())
            .map(Column::controller),
    );
    cols.extend(
        controller
            .iter()
            .filter(|r| r.terminal == actuators)
            .map(Column::controller),
    );
    cols.push(plant_output("mass"));
    cols
}

fn write_header(w: &mut impl Write, columns: &[Column]) -> std::io::Result<()> {
    let names: Vec<&str> = columns.iter().map(|c| c.name).collect();
    writeln!(w, "t,{}", names.join(","))
}

fn write_row(w: &mut impl Write, columns: &[Column], s: &Sample) -> std::io::Result<()> {
    let m = &s.plant.meas;
    let measured = PlantState {
        p: m.p,
        v: m.v,
        r: m.r,
        omega: m.omega,
    };
    let value = |source| match source {
        Source::Plant(vr) => plant_interface::outputs::get(&measured, || s.plant.mass, vr),
        Source::Controller(vr) => heli_controller::outputs::get(&s.control, vr),
    };
    let mut line = format!("{:e}", s.t);
    for c in columns {
        let v = value(c.source).expect("a column is an output row");
        line.push_str(&format!(",{v:e}"));
    }
    writeln!(w, "{line}")
}

fn main() -> ExitCode {
    let args = Cli::parse();
    let config = SimConfig {
        stop_time: args.stop_time,
        step: args.step,
        output_every: ((args.output_interval / args.step).round() as usize).max(1),
        ..SimConfig::default()
    };
    let plant = PlantParams {
        mass_drop_fraction: args.mass_drop_fraction,
        ..PlantParams::default()
    };
    if let Err(e) = plant.validate() {
        Cli::command()
            .error(
                ErrorKind::ValueValidation,
                format!("--mass-drop-fraction: {e}"),
            )
            .exit();
    }
    let mut writer = match &args.csv {
        Some(path) => match File::create(path) {
            Ok(f) => Some(BufWriter::new(f)),
            Err(e) => {
                eprintln!("cannot write {path}: {e}");
                return ExitCode::from(2);
            }
        },
        None => None,
    };
    let columns = columns();
    if let Some(w) = writer.as_mut() {
        if let Err(e) = write_header(w, &columns) {
            eprintln!("write failed: {e}");
            return ExitCode::FAILURE;
        }
    }
    let mut summary = heli::sim::Summary::default();
    let mut io_error = None;
    let result = sim::run(plant, ControllerParams::default(), &config, |s| {
        summary.add(s);
        if let Some(w) = writer.as_mut() {
            if let Err(e) = write_row(w, &columns, s) {
                io_error.get_or_insert(e);
            }
        }
    });
    if let Some(e) = io_error.or_else(|| writer.and_then(|mut w| w.flush().err())) {
        eprintln!("write failed: {e}");
        return ExitCode::FAILURE;
    }
    print!("{summary}");
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("simulation stopped: {e}");
            ExitCode::FAILURE
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_columns_are_the_fmus_outputs_in_the_csvs_order() {
        let names: Vec<&str> = columns().iter().map(|c| c.name).collect();
        assert_eq!(
            names.join(","),
            "p_x,p_y,p_z,v_x,v_y,v_z,phi,theta,psi,p_c_x,p_c_y,p_c_z,p_e_x,p_e_y,p_e_z,\
             e_R_x,e_R_y,e_R_z,e_R_norm,sigma_hat_x,sigma_hat_y,sigma_hat_z,zeta_hat_x,\
             zeta_hat_y,zeta_hat_z,U_x,U_y,U_z,T_m,T_t,a_s,b_s,mass"
        );
    }

    #[test]
    fn a_row_reads_each_column_from_the_sample() {
        let mut rows = Vec::new();
        let config = SimConfig {
            stop_time: 0.002,
            ..SimConfig::default()
        };
        let (plant, controller) = (PlantParams::default(), ControllerParams::default());
        sim::run(plant, controller, &config, |s| rows.push(*s)).unwrap();
        let s = rows.last().unwrap();
        let mut out = Vec::new();
        write_row(&mut out, &columns(), s).unwrap();
        let line = String::from_utf8(out).unwrap();
        let values: Vec<f64> = line.trim().split(',').map(|v| v.parse().unwrap()).collect();
        let c = &s.control;
        let expect = [
            s.t,
            s.plant.meas.p.x,
            s.plant.meas.v.z,
            c.e_r.norm(),
            c.t_m,
            s.plant.mass,
        ];
        assert_eq!(values.len(), 34);
        let at = [0, 1, 6, 19, 29, 33];
        for (k, e) in at.iter().zip(expect) {
            assert_eq!(values[*k], e, "column {k}");
        }
        assert_eq!(values[7], heli::so3::euler_zyx(&s.plant.meas.r).0);
    }
}
