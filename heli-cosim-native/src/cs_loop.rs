//! heli-cosim's Co-Simulation loop, per step as `heli_cosim.cosim` describes
//! it: on a recorded step every output is exchanged and recorded, else the
//! connected ones; the output derivatives handed over; doStep of the
//! controller, then of the plant (each with its answerer, if it takes its
//! inputs inside the step).

use crate::coupling::{Link, Transfer};
use crate::fmu::{CallFailed, Fmu, StepEnd};
use crate::intermediate::Answerer;

/// The communication points t_k = start + k step (not accumulated), a record
/// every `every` steps.
#[derive(Clone, Copy)]
pub struct Grid {
    pub start: f64,
    pub step: f64,
    pub n_steps: u64,
    pub every: u64,
}

impl Grid {
    pub fn t(&self, k: u64) -> f64 {
        self.start + k as f64 * self.step
    }
}

/// Why a run stopped short.
#[derive(Debug)]
pub enum Stop {
    /// an FMI call returned a status above Warning
    Call(CallFailed),
    /// an FMI 3.0 doStep of instance `side` (0 controller, 1 plant) asked
    /// to terminate or returned early
    StepEnded {
        side: usize,
        end: StepEnd,
        t: f64,
        h: f64,
    },
    /// the FMU refused a set of its intermediate-update callback
    Callback(CallFailed),
}

/// The table the rows go to: `rows` × `columns` doubles, row by row.
pub struct Table {
    pub data: *mut f64,
    pub rows: usize,
    pub columns: usize,
}

pub struct Loop {
    pub fmus: [Fmu; 2],
    pub links: Vec<Link>,
    pub transfers: Vec<Transfer>,
    pub answerers: [Option<Answerer>; 2],
    pub grid: Grid,
    pub table: Table,
    /// where each instance's outputs start in a row (after t)
    pub offsets: [usize; 2],
    /// the next step
    pub k: u64,
    /// the time of the step in progress (of the last one after a run)
    pub t: f64,
    /// rows recorded
    pub recorded: usize,
}

// SAFETY: a Loop is moved to no other thread; the runner releases the GIL
// around `run` on the thread that owns it (Python::detach asks for Send only
// to keep Python objects out of the closure, and a Loop holds none).
unsafe impl Send for Loop {}

impl Loop {
    /// Steps `self.k` up to `k_end` (exclusive).
    pub fn run(&mut self, k_end: u64) -> Result<(), Stop> {
        let grid = self.grid;
        while self.k < k_end {
            let k = self.k;
            let t = grid.t(k);
            self.t = t;
            if k % grid.every == 0 {
                self.exchange()?;
                self.record(t);
            } else {
                for link in &mut self.links {
                    link.propagate(&self.fmus).map_err(Stop::Call)?;
                }
            }
            for transfer in &mut self.transfers {
                transfer
                    .hand_over(t, &self.fmus, &self.links, &mut self.answerers)
                    .map_err(Stop::Call)?;
            }
            let h = grid.t(k + 1) - t;
            for side in 0..2 {
                self.do_step(side, t, h)?;
            }
            self.k = k + 1;
        }
        Ok(())
    }

    /// The outputs at the stop time, recorded if the stop time is on the record grid.
    pub fn finish(&mut self) -> Result<(), Stop> {
        let t = self.grid.t(self.grid.n_steps);
        self.t = t;
        self.exchange()?;
        if self.grid.n_steps % self.grid.every == 0 {
            self.record(t);
        }
        Ok(())
    }

    fn exchange(&mut self) -> Result<(), Stop> {
        for link in &mut self.links {
            link.exchange(&self.fmus).map_err(Stop::Call)?;
        }
        Ok(())
    }

    fn record(&mut self, t: f64) {
        if self.recorded >= self.table.rows {
            return; // the grid has no more rows than the table (checked when made)
        }
        let columns = self.table.columns;
        // SAFETY: `data` holds rows × columns doubles (checked when made),
        // kept alive and unaliased by the buffer the loop holds; the row is
        // in range (above).
        let row = unsafe {
            std::slice::from_raw_parts_mut(self.table.data.add(self.recorded * columns), columns)
        };
        row[0] = t;
        for link in &self.links {
            let at = self.offsets[link.source];
            row[at..at + link.all.len()].copy_from_slice(&link.all);
        }
        self.recorded += 1;
    }

    fn do_step(&mut self, side: usize, t: f64, h: f64) -> Result<(), Stop> {
        let fmu = &self.fmus[side];
        let (end, refused) = match &mut self.answerers[side] {
            Some(answerer) => answerer.during(fmu, || fmu.do_step(t, h)),
            None => (fmu.do_step(t, h), None),
        };
        let end = end.map_err(Stop::Call)?;
        if end.terminate || end.early_return {
            return Err(Stop::StepEnded { side, end, t, h });
        }
        match refused {
            Some(failed) => Err(Stop::Callback(failed)),
            None => Ok(()),
        }
    }
}
