//! `heli_cosim_native`: the runner's native master. The runner makes and
//! initialises both instances through fmpy and describes the coupling once
//! (`heli_cosim.coupling.CouplingPlan`); this module executes that
//! description on the same instances, through the C functions fmpy loaded
//! (their addresses and the instances' handles), with no Python per step:
//! the Co-Simulation loop ([`CsLoop`], with FMI 3.0's intermediate update
//! answered natively) and the Model Exchange right-hand side ([`MeRhs`]).
//! One concept a module: the FMU calls ([`fmu`]), the coupling ([`coupling`]),
//! the extrapolation ([`extrapolation`]) and its callback ([`intermediate`]),
//! the loop ([`cs_loop`]) and the right-hand side ([`me`]); this file is the
//! Python face of them.
#![deny(unsafe_op_in_unsafe_fn)]
#![warn(clippy::undocumented_unsafe_blocks)]

mod coupling;
mod cs_loop;
mod extrapolation;
mod fmu;
mod intermediate;
mod me;

use std::collections::HashMap;

use pyo3::buffer::PyBuffer;
use pyo3::create_exception;
use pyo3::exceptions::{PyException, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyTuple;

use coupling::{Delivery, Feedthrough, Link, Transfer};
use cs_loop::{Grid, Loop, Stop, Table};
use extrapolation::Extrapolation;
use fmu::{CallFailed, Fmu};
use intermediate::Answerer;

create_exception!(
    heli_cosim_native,
    CallError,
    PyException,
    "An FMI call returned a status above Warning: args (function, status)."
);
create_exception!(heli_cosim_native, StepEnded, PyException, "An FMI 3.0 doStep asked to terminate or returned early: args (side, terminate, early_return, last_time, t, h).");
create_exception!(
    heli_cosim_native,
    CallbackError,
    PyException,
    "The FMU refused a set in its intermediate-update callback: args (function, status)."
);

/// One instance as Python passes it: (FMI version 2 or 3, the instance's
/// handle, {C function name: address}).
type FmuArg = (u8, usize, HashMap<String, usize>);
/// (source, target, the source's real outputs, positions of the connected
/// ones, the target's inputs).
type LinkArg = (usize, usize, Vec<u32>, Vec<usize>, Vec<u32>);
/// (source, target, outputs, inputs, order, the link whose inputs an
/// intermediate delivery extrapolates (None: input derivatives), the
/// positions of R_11..R_33 among the inputs, the feedthrough: (the
/// instance whose outputs' rates feed the source's inputs, those outputs,
/// those inputs)).
type TransferArg = (
    usize,
    usize,
    Vec<u32>,
    Vec<u32>,
    usize,
    Option<usize>,
    Option<Vec<usize>>,
    Option<(usize, Vec<u32>, Vec<u32>)>,
);

fn unsupported(version: u8) -> PyErr {
    PyValueError::new_err(format!(
        "FMI version {version}: the native master runs 2 and 3"
    ))
}

fn fmus(args: Vec<FmuArg>) -> PyResult<[Fmu; 2]> {
    let made: Vec<Fmu> = args
        .into_iter()
        .map(|(version, component, functions)| {
            // SAFETY: the runner passes each instance's own handle and the
            // addresses of the functions fmpy loaded from its binary, and
            // keeps the instance alive and unfreed while this object lives.
            unsafe { Fmu::new(version, component, &functions) }.ok_or_else(|| unsupported(version))
        })
        .collect::<PyResult<_>>()?;
    made.try_into()
        .map_err(|_| PyValueError::new_err("two instances: the controller and the plant"))
}

fn links(args: Vec<LinkArg>) -> PyResult<Vec<Link>> {
    args.into_iter()
        .map(|(source, target, outputs, connected, inputs)| {
            if source > 1 || target > 1 || connected.len() != inputs.len() || connected.iter().any(|&i| i >= outputs.len()) {
                return Err(PyValueError::new_err("a link's sides are 0 or 1, its positions within its outputs, one a connected input"));
            }
            Ok(Link::new(source, target, outputs, connected, inputs))
        })
        .collect()
}

fn attitude(at: Option<Vec<usize>>, n: usize) -> PyResult<Option<[usize; 9]>> {
    at.map(|v| {
        let at: [usize; 9] = v
            .try_into()
            .map_err(|_| PyValueError::new_err("the attitude is nine positions"))?;
        if at.iter().any(|&i| i >= n) {
            return Err(PyValueError::new_err(
                "an attitude position beyond the inputs",
            ));
        }
        Ok(at)
    })
    .transpose()
}

fn stop_error(stop: Stop) -> PyErr {
    match stop {
        Stop::Call(failed) => CallError::new_err((failed.function, failed.status)),
        Stop::StepEnded { side, end, t, h } => {
            StepEnded::new_err((side, end.terminate, end.early_return, end.last_time, t, h))
        }
        Stop::Callback(failed) => CallbackError::new_err((failed.function, failed.status)),
    }
}

/// The Co-Simulation loop on two initialised instances, recording into a
/// float64 table (rows × columns, C order) the runner allocated.
#[pyclass(unsendable)]
struct CsLoop {
    inner: Loop,
    /// the table's buffer, held (and so kept alive) while the loop writes it
    _table: PyBuffer<f64>,
}

#[pymethods]
impl CsLoop {
    #[new]
    fn new(
        fmus_: Vec<FmuArg>,
        links_: Vec<LinkArg>,
        transfers: Vec<TransferArg>,
        grid: (f64, f64, u64, u64),
        table: &Bound<'_, PyAny>,
    ) -> PyResult<CsLoop> {
        let fmus = fmus(fmus_)?;
        let links = links(links_)?;
        let (start, step, n_steps, every) = grid;
        if every == 0 {
            return Err(PyValueError::new_err("record every 0 steps"));
        }
        let mut answerers: [Option<_>; 2] = [None, None];
        let mut made = Vec::new();
        for (source, target, outputs, inputs, order, link, at, along) in transfers {
            if source > 1
                || target > 1
                || outputs.len() != inputs.len()
                || !(1..=2).contains(&order)
            {
                return Err(PyValueError::new_err(
                    "a transfer's sides are 0 or 1, one input an output, order 1 or 2",
                ));
            }
            let delivery =
                match link {
                    None => Delivery::InputDerivatives,
                    Some(l)
                        if l < links.len()
                            && links[l].target == target
                            && links[l].values.len() == inputs.len() =>
                    {
                        Delivery::Intermediate { link: l }
                    }
                    Some(_) => return Err(PyValueError::new_err(
                        "an intermediate transfer extrapolates the inputs of a link to its target",
                    )),
                };
            let feedthrough = match along {
                None => None,
                Some((rate_source, rate_outputs, ins))
                    if rate_source <= 1 && rate_outputs.len() == ins.len() =>
                {
                    Some(Feedthrough::new(
                        rate_source,
                        rate_outputs,
                        ins,
                        outputs.len(),
                    ))
                }
                Some(_) => {
                    return Err(PyValueError::new_err(
                        "a feedthrough's source is 0 or 1, one rate an input",
                    ))
                }
            };
            let transfer = Transfer::new(
                source,
                target,
                &outputs,
                &inputs,
                order,
                delivery,
                feedthrough,
            );
            if let Delivery::Intermediate { .. } = transfer.delivery {
                if !fmus[target].is_fmi3() || answerers[target].is_some() {
                    return Err(PyValueError::new_err(
                        "one intermediate transfer to an FMI 3.0 instance",
                    ));
                }
                let n = inputs.len();
                let extrapolation = Extrapolation::new(n, order, attitude(at, n)?);
                answerers[target] = Some(Answerer::new(inputs, extrapolation));
            }
            made.push(transfer);
        }
        let buffer = PyBuffer::<f64>::get(table)?;
        let shape = buffer.shape().to_vec();
        let data = buffer
            .as_slice_ptr()
            .filter(|_| !buffer.readonly() && shape.len() == 2);
        let Some(data) = data else {
            return Err(PyValueError::new_err(
                "the table is a writable C-contiguous 2-D float64 array",
            ));
        };
        let columns = shape[1];
        let widths = [0, 1].map(|side| {
            links
                .iter()
                .filter(|l| l.source == side)
                .map(|l| l.all.len())
                .sum::<usize>()
        });
        // a row: t, the controller's outputs, the plant's
        let offsets = [1, 1 + widths[0]];
        if offsets[1] + widths[1] > columns || (n_steps / every + 1) as usize > shape[0] {
            return Err(PyValueError::new_err(
                "the table has too few rows or columns for the grid and the outputs",
            ));
        }
        let inner = Loop {
            fmus,
            links,
            transfers: made,
            answerers,
            grid: Grid {
                start,
                step,
                n_steps,
                every,
            },
            table: Table {
                data: data.as_ptr().cast(),
                rows: shape[0],
                columns,
            },
            offsets,
            k: 0,
            t: start,
            recorded: 0,
        };
        Ok(CsLoop {
            inner,
            _table: buffer,
        })
    }

    /// Steps up to `k_end` (exclusive), the GIL released; raises
    /// CallError, StepEnded or CallbackError at the step that failed.
    fn run(&mut self, py: Python<'_>, k_end: u64) -> PyResult<()> {
        let k_end = k_end.min(self.inner.grid.n_steps);
        let inner = &mut self.inner;
        py.detach(|| inner.run(k_end)).map_err(stop_error)
    }

    /// The exchange at the stop time (recorded if on the grid).
    fn finish(&mut self) -> PyResult<()> {
        self.inner.finish().map_err(stop_error)
    }

    /// The next step (the failing one after an error).
    #[getter]
    fn k(&self) -> u64 {
        self.inner.k
    }

    /// Its time.
    #[getter]
    fn t(&self) -> f64 {
        self.inner.t
    }

    /// The rows written.
    #[getter]
    fn recorded(&self) -> usize {
        self.inner.recorded
    }
}

/// The Model Exchange right-hand side on two instances in continuous-time mode.
#[pyclass(unsendable)]
struct MeRhs {
    inner: me::Rhs,
}

#[pymethods]
impl MeRhs {
    #[new]
    fn new(fmus_: Vec<FmuArg>, links_: Vec<LinkArg>, states: (usize, usize)) -> PyResult<MeRhs> {
        Ok(MeRhs {
            inner: me::Rhs {
                fmus: fmus(fmus_)?,
                links: links(links_)?,
                states: [states.0, states.1],
            },
        })
    }

    /// The derivatives at (t, x) into dx (both float64, of both instances'
    /// states, controller first); raises CallError.
    fn evaluate(&mut self, t: f64, x: PyBuffer<f64>, dx: PyBuffer<f64>) -> PyResult<()> {
        let n = self.inner.len();
        let (Some(px), Some(pdx)) = (x.as_slice_ptr(), dx.as_slice_ptr()) else {
            return Err(PyValueError::new_err(
                "x and dx are C-contiguous float64 arrays",
            ));
        };
        if px.len() != n || pdx.len() != n || dx.readonly() {
            return Err(PyValueError::new_err(format!(
                "x and dx: {n} states each, dx writable"
            )));
        }
        // SAFETY: both buffers are held for the call; x is only read; dx is
        // writable, and a distinct array from x (the runner's own buffer).
        let (x, dx) = unsafe { (&*(px.as_ptr() as *const [f64]), &mut *pdx.as_ptr()) };
        self.inner
            .evaluate(t, x, dx)
            .map_err(|CallFailed { function, status }| CallError::new_err((function, status)))
    }
}

/// The names of the C functions the native master calls on an instance of
/// FMI version `version` (2 or 3): those whose addresses `CsLoop` and `MeRhs`
/// take.
#[pyfunction]
fn functions(py: Python<'_>, version: u8) -> PyResult<Bound<'_, PyTuple>> {
    PyTuple::new(
        py,
        fmu::symbols(version).ok_or_else(|| unsupported(version))?,
    )
}

/// The address of the native fmi3IntermediateUpdateCallback, for fmpy's
/// FMU3Slave.instantiate(intermediateUpdate=...).
#[pyfunction]
fn intermediate_update_address() -> usize {
    // typed as the header's callback, so that its signature is checked
    let callback: fmi_sys::fmi3::fmi3IntermediateUpdateCallback =
        Some(intermediate::intermediate_update);
    callback.map_or(0, |f| f as *const () as usize)
}

/// The extrapolation of `base` with `rates` (order blocks) from the
/// communication point `t` to `time` (for the runner's tests against its
/// fmpy master's).
#[pyfunction]
fn extrapolate(
    order: usize,
    attitude_: Option<Vec<usize>>,
    t: f64,
    base: Vec<f64>,
    rates: Vec<f64>,
    time: f64,
) -> PyResult<Vec<f64>> {
    let n = base.len();
    if !(1..=2).contains(&order) || rates.len() != order * n {
        return Err(PyValueError::new_err(
            "order 1 or 2, and order blocks of rates as long as base",
        ));
    }
    let mut e = Extrapolation::new(n, order, attitude(attitude_, n)?);
    e.start_step(t, &base, &rates);
    let mut u = vec![0.0; n];
    e.at(time, &mut u);
    Ok(u)
}

#[pymodule]
fn heli_cosim_native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<CsLoop>()?;
    m.add_class::<MeRhs>()?;
    m.add_function(wrap_pyfunction!(functions, m)?)?;
    m.add_function(wrap_pyfunction!(intermediate_update_address, m)?)?;
    m.add_function(wrap_pyfunction!(extrapolate, m)?)?;
    m.add("CallError", m.py().get_type::<CallError>())?;
    m.add("StepEnded", m.py().get_type::<StepEnded>())?;
    m.add("CallbackError", m.py().get_type::<CallbackError>())?;
    Ok(())
}
