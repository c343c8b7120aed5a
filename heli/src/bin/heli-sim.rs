//! `heli-sim`: the paper's scenario flown in-process as a co-simulation
//! (controller and plant exchanging values at each communication step), with
//! a CSV of the run and a summary on stdout.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::process::ExitCode;

use heli::sim::{self, Sample, SimConfig};
use heli::{ControllerParams, PlantParams};

const USAGE: &str = "usage: heli-sim [--csv PATH] [--stop-time S] [--step S] \
[--mass-drop-fraction F] [--output-interval S]";

const COLUMNS: &str =
    "t,p_x,p_y,p_z,v_x,v_y,v_z,phi,theta,psi,p_c_x,p_c_y,p_c_z,p_e_x,p_e_y,p_e_z,\
e_R_x,e_R_y,e_R_z,e_R_norm,sigma_hat_x,sigma_hat_y,sigma_hat_z,zeta_hat_x,zeta_hat_y,zeta_hat_z,\
U_x,U_y,U_z,T_m,T_t,a_s,b_s,mass";

struct Args {
    csv: Option<String>,
    config: SimConfig,
    mass_drop_fraction: f64,
}

fn parse_args() -> Result<Args, String> {
    let mut csv = None;
    let mut config = SimConfig::default();
    let mut mass_drop_fraction = PlantParams::default().mass_drop_fraction;
    let mut output_interval = 0.01;
    let mut args = std::env::args().skip(1);
    while let Some(flag) = args.next() {
        if flag == "--help" || flag == "-h" {
            return Err(USAGE.to_string());
        }
        let value = args
            .next()
            .ok_or_else(|| format!("{flag} needs a value\n{USAGE}"))?;
        let number = || {
            value
                .parse::<f64>()
                .map_err(|_| format!("{flag}: '{value}' is not a number"))
        };
        match flag.as_str() {
            "--csv" => csv = Some(value.clone()),
            "--stop-time" => config.stop_time = number()?,
            "--step" => config.step = number()?,
            "--mass-drop-fraction" => mass_drop_fraction = number()?,
            "--output-interval" => output_interval = number()?,
            _ => return Err(format!("unknown flag {flag}\n{USAGE}")),
        }
    }
    let valid = config.step > 0.0 && config.stop_time > config.start_time; // false for NaN
    if !valid {
        return Err("--step must be > 0 and --stop-time > 0".into());
    }
    config.output_every = ((output_interval / config.step).round() as usize).max(1);
    Ok(Args {
        csv,
        config,
        mass_drop_fraction,
    })
}

fn write_row(w: &mut impl Write, s: &Sample) -> std::io::Result<()> {
    let m = &s.plant.meas;
    let c = &s.control;
    let (phi, theta, psi) = heli::so3::euler_zyx(&m.r);
    let mut row = vec![s.t];
    row.extend(m.p.iter().chain(m.v.iter()));
    row.extend([phi, theta, psi]);
    row.extend(c.reference.p.iter().chain(c.p_e.iter()).chain(c.e_r.iter()));
    row.push(c.e_r.norm());
    row.extend(
        c.sigma_hat
            .iter()
            .chain(c.zeta_hat.iter())
            .chain(c.u.iter()),
    );
    row.extend([c.t_m, c.t_t, c.a_s, c.b_s, s.plant.mass]);
    let line: Vec<String> = row.iter().map(|v| format!("{v:e}")).collect();
    writeln!(w, "{}", line.join(","))
}

fn main() -> ExitCode {
    let args = match parse_args() {
        Ok(a) => a,
        Err(msg) => {
            eprintln!("{msg}");
            return ExitCode::from(2);
        }
    };
    let plant = PlantParams {
        mass_drop_fraction: args.mass_drop_fraction,
        ..PlantParams::default()
    };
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
    if let Some(w) = writer.as_mut() {
        if let Err(e) = writeln!(w, "{COLUMNS}") {
            eprintln!("write failed: {e}");
            return ExitCode::FAILURE;
        }
    }
    let mut summary = heli::sim::Summary::default();
    let mut io_error = None;
    let result = sim::run(plant, ControllerParams::default(), &args.config, |s| {
        summary.add(s);
        if let Some(w) = writer.as_mut() {
            if let Err(e) = write_row(w, s) {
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
