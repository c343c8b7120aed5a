//! The binaries of another platform against the host's (x86-64 Linux), the
//! same packaged archives flown by the same test master `archive-master`
//! (tests/src/bin) built natively and for the other platform, which runs
//! under an emulator: win64 under Wine (win64_vs_linux64.rs), AArch64 Linux
//! under QEMU (aarch64_vs_x86_64.rs). Both fly the default experiment,
//! Co-Simulation 0–60 s and Model Exchange 0–10 s, with each plant; their
//! trajectories must agree to 1e-9 up to 30 s. FMU states serialized by one
//! platform must restore exactly on the other.

#![allow(dead_code)]

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

use tests::trajectory::{compare, Trajectory};

use super::importer::{fmu_path, workspace_root};

/// The agreement two platforms must reach, relative to each column's peak.
pub const TOLERANCE: f64 = 1e-9;
/// Agreement is required up to the mass drop; the run goes on to 60 s.
pub const UNTIL: f64 = 30.0;

pub fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR").map_or(workspace_root().join("target"), PathBuf::from)
}

/// The other platform, and how its master is started.
pub struct Foreign {
    /// how reports and file names call the host and the other platform
    pub host_name: &'static str,
    pub name: &'static str,
    /// the archives, below `dist/` (`""`: FMI 2.0, `"fmi3"`)
    pub archives: &'static str,
    /// the other platform's master, `None` (after a notice) when its build
    /// is switched off; panics when it should be there and is not
    pub master: fn() -> PathBuf,
    /// the command that runs `exe` (the other master) on this machine
    pub runner: fn(exe: &Path) -> Command,
    /// a path as the other master names it
    pub path: fn(&Path) -> String,
}

/// Which of the two masters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Side {
    Host,
    Foreign,
}

impl Foreign {
    fn label(&self, side: Side) -> &'static str {
        match side {
            Side::Host => self.host_name,
            Side::Foreign => self.name,
        }
    }

    fn archive(&self, name: &str) -> PathBuf {
        if self.archives.is_empty() {
            fmu_path(name)
        } else {
            fmu_path(&format!("{}/{name}", self.archives))
        }
    }

    fn arg(&self, side: Side, path: &Path) -> String {
        match side {
            Side::Host => path.display().to_string(),
            Side::Foreign => (self.path)(path),
        }
    }

    /// Runs the master of `side` with `args`; its one-line report.
    fn master(&self, side: Side, exe: &Path, args: &[String]) -> String {
        let mut command = match side {
            Side::Host => Command::new(env!("CARGO_BIN_EXE_archive-master")),
            Side::Foreign => (self.runner)(exe),
        };
        let output = command
            .args(args)
            .output()
            .unwrap_or_else(|e| panic!("cannot start the {} master: {e}", self.label(side)));
        let stdout = String::from_utf8_lossy(&output.stdout).trim().to_string();
        assert!(
            output.status.success(),
            "the {} master {args:?} failed ({}): {stdout}\n{}",
            self.label(side),
            output.status,
            String::from_utf8_lossy(&output.stderr)
        );
        stdout
    }

    /// A fresh folder for this case's files (under cargo's target/tmp).
    fn workdir(&self, case: &str) -> PathBuf {
        let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
            .join(format!("{}-vs-{}", self.name, self.host_name))
            .join(case);
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).expect("create the work folder");
        dir
    }

    /// Flies `plant` with the controller on both platforms, `interface`
    /// from 0 to `stop`, and checks the agreement; the figures go to the
    /// test's output and to `summary.txt` in its folder.
    pub fn fly_both(&self, case: &str, plant: &str, interface: &str, stop: f64) {
        let exe = (self.master)();
        let dir = self.workdir(case);
        let (controller, plant) = (self.archive("HeliController"), self.archive(plant));
        let mut reports = Vec::new();
        let mut trajectories = Vec::new();
        for side in [Side::Host, Side::Foreign] {
            let out = dir.join(format!("{}.traj", self.label(side)));
            let args = [
                "fly".to_string(),
                self.arg(side, &controller),
                self.arg(side, &plant),
                "--interface".into(),
                interface.into(),
                "--stop".into(),
                stop.to_string(),
                "--out".into(),
                self.arg(side, &out),
            ];
            reports.push(self.master(side, &exe, &args));
            trajectories.push(Trajectory::read(&out).expect("the master's trajectory"));
        }
        let (host, foreign) = (&trajectories[0], &trajectories[1]);
        assert_eq!(
            host.rows.len(),
            (stop * 1000.0) as usize + 1,
            "one row per ms"
        );
        let until = compare(host, foreign, UNTIL.min(stop)).expect("comparable trajectories");
        let whole = compare(host, foreign, stop).expect("comparable trajectories");
        let summary = format!(
            "{case}: {}\n{}\nup to {} s: {}\nwhole run 0-{stop} s: {}\n",
            reports[0],
            reports[1],
            UNTIL.min(stop),
            until,
            whole
        );
        eprint!("{summary}");
        fs::write(dir.join("summary.txt"), &summary).expect("write the summary");
        assert!(
            until.relative <= TOLERANCE,
            "{} and {} disagree beyond {TOLERANCE}:\n{summary}",
            self.name,
            self.host_name
        );
    }

    /// Each platform saves both FMU states at 25 s (before the mass drop at
    /// 30 s) and flies on to 35 s; each platform then resumes from its own
    /// states and from the other's. The states cross exactly: a state
    /// deserialized and serialized again by the other platform has the same
    /// bytes, and the plant's state outputs at the resume point are the same
    /// bits. A platform resuming its own states continues bit for bit;
    /// resuming the other's, it continues to within the trajectory tolerance
    /// (the builds' libm may differ in the last bit, see README "Platforms").
    pub fn snapshots_cross(&self, plant: &str) {
        let exe = (self.master)();
        let dir = self.workdir(&format!("snapshots-{plant}"));
        let (controller, plant) = (self.archive("HeliController"), self.archive(plant));
        let run = |side: Side, args: &[&str], folders: &[(&str, &Path)]| {
            let mut all = vec![
                args[0].to_string(),
                self.arg(side, &controller),
                self.arg(side, &plant),
            ];
            all.extend(args[1..].iter().map(|a| a.to_string()));
            for (flag, folder) in folders {
                all.push(flag.to_string());
                all.push(self.arg(side, folder));
            }
            eprintln!("{}", self.master(side, &exe, &all));
        };
        let saved = |s: Side| dir.join(format!("saved-by-{}", self.label(s)));
        let resumed = |by: Side, from: Side| {
            dir.join(format!(
                "{}-resumed-by-{}",
                self.label(from),
                self.label(by)
            ))
        };
        let sides = [Side::Host, Side::Foreign];
        for s in sides {
            let out = saved(s);
            run(
                s,
                &["save", "--at", "25", "--stop", "35"],
                &[("--out", &out)],
            );
        }
        for by in sides {
            for from in sides {
                let (from_dir, out) = (saved(from), resumed(by, from));
                run(
                    by,
                    &["resume", "--stop", "35"],
                    &[("--from", &from_dir), ("--out", &out)],
                );
            }
        }
        let read = |d: &Path, f: &str| fs::read(d.join(f)).expect("a state file");
        let continuation =
            |d: &Path| Trajectory::read(&d.join("continuation.traj")).expect("a trajectory");
        for by in sides {
            for from in sides {
                let what = format!(
                    "{}'s states resumed by {}",
                    self.label(from),
                    self.label(by)
                );
                for state in ["controller.fmustate", "plant.fmustate"] {
                    assert!(
                        read(&resumed(by, from), state) == read(&saved(from), state),
                        "{what}: {state} serialized again differs from the original"
                    );
                }
                let (theirs, ours) = (continuation(&saved(from)), continuation(&resumed(by, from)));
                if by == from {
                    assert!(
                        bits(&ours) == bits(&theirs),
                        "{what}: not a bit-identical continuation"
                    );
                    continue;
                }
                for name in STATE_OUTPUTS {
                    let j = theirs.names.iter().position(|n| n == name).expect(name);
                    assert_eq!(
                        ours.rows[0][j].to_bits(),
                        theirs.rows[0][j].to_bits(),
                        "{what}: {name} at the resume point"
                    );
                }
                let d = compare(&ours, &theirs, 35.0).expect("comparable continuations");
                eprintln!(
                    "{what}, against {}'s own continuation: {}",
                    self.label(from),
                    d
                );
                assert!(d.relative <= TOLERANCE, "{what}: {}", d);
            }
        }
    }
}

/// The plant outputs that are its states read out (no arithmetic between
/// state and output).
const STATE_OUTPUTS: [&str; 19] = [
    "plant.p_x",
    "plant.p_y",
    "plant.p_z",
    "plant.v_x",
    "plant.v_y",
    "plant.v_z",
    "plant.R_11",
    "plant.R_12",
    "plant.R_13",
    "plant.R_21",
    "plant.R_22",
    "plant.R_23",
    "plant.R_31",
    "plant.R_32",
    "plant.R_33",
    "plant.omega_x",
    "plant.omega_y",
    "plant.omega_z",
    "plant.mass",
];

fn bits(t: &Trajectory) -> Vec<u64> {
    t.rows.iter().flatten().map(|v| v.to_bits()).collect()
}
