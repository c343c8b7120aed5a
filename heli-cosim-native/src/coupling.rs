//! The coupling the runner describes (`heli_cosim.coupling.CouplingPlan`),
//! executed: each [`Link`] of the exchange in order, and each
//! [`Transfer`] of output derivatives in order, on the two instances
//! (index 0 the controller, 1 the plant).

use crate::fmu::{Call, Fmu};
use crate::intermediate::Answerer;

/// One direction of the exchange: the source's real outputs (all of them on
/// recorded steps), those connected to the target, and the target's inputs
/// they set.
pub struct Link {
    pub source: usize,
    pub target: usize,
    /// every real output of the source, as recorded
    outputs: Vec<u32>,
    /// positions into `outputs` of those connected, in connection order
    connected: Vec<usize>,
    /// `outputs` at `connected`: what an unrecorded step reads
    connected_outputs: Vec<u32>,
    /// the target's inputs, in connection order
    inputs: Vec<u32>,
    /// the values of `outputs` last read
    pub all: Vec<f64>,
    /// the values last set to `inputs`
    pub values: Vec<f64>,
}

impl Link {
    pub fn new(
        source: usize,
        target: usize,
        outputs: Vec<u32>,
        connected: Vec<usize>,
        inputs: Vec<u32>,
    ) -> Link {
        let connected_outputs = connected.iter().map(|&i| outputs[i]).collect();
        Link {
            source,
            target,
            all: vec![0.0; outputs.len()],
            values: vec![0.0; inputs.len()],
            outputs,
            connected,
            connected_outputs,
            inputs,
        }
    }

    /// Every output of the source, then the connected ones to the target.
    pub fn exchange(&mut self, fmus: &[Fmu; 2]) -> Call {
        if !self.outputs.is_empty() {
            fmus[self.source].get_real(&self.outputs, &mut self.all)?;
        }
        for (v, &i) in self.values.iter_mut().zip(&self.connected) {
            *v = self.all[i];
        }
        self.set_inputs(fmus)
    }

    /// The connected outputs only, to the target.
    pub fn propagate(&mut self, fmus: &[Fmu; 2]) -> Call {
        if !self.connected_outputs.is_empty() {
            fmus[self.source].get_real(&self.connected_outputs, &mut self.values)?;
        }
        self.set_inputs(fmus)
    }

    fn set_inputs(&self, fmus: &[Fmu; 2]) -> Call {
        if self.inputs.is_empty() {
            return Ok(());
        }
        fmus[self.target].set_real(&self.inputs, &self.values)
    }
}

/// How a transfer reaches its target.
pub enum Delivery {
    /// fmi2SetRealInputDerivatives of the target's inputs
    InputDerivatives,
    /// the target's inputs extrapolated in its intermediate-update callback
    /// (FMI 3.0), from the inputs `link` set at the communication point
    Intermediate { link: usize },
}

/// A source's direct feedthrough along its inputs' rates, added to its
/// first output derivatives (`heli_cosim.coupling.Feedthrough`): the
/// directional derivative of its outputs over `inputs` along the first
/// output derivatives of `rate_outputs` of `rate_source`.
pub struct Feedthrough {
    pub rate_source: usize,
    rate_outputs: Vec<u32>,
    ones: Vec<i32>,
    inputs: Vec<u32>,
    seed: Vec<f64>,
    along: Vec<f64>,
}

impl Feedthrough {
    pub fn new(
        rate_source: usize,
        rate_outputs: Vec<u32>,
        inputs: Vec<u32>,
        n_outputs: usize,
    ) -> Feedthrough {
        Feedthrough {
            rate_source,
            ones: vec![1; rate_outputs.len()],
            seed: vec![0.0; rate_outputs.len()],
            along: vec![0.0; n_outputs],
            rate_outputs,
            inputs,
        }
    }
}

/// The source's output derivatives of orders 1..order of some outputs,
/// handed to the target's inputs each step after the exchange.
pub struct Transfer {
    pub source: usize,
    pub target: usize,
    /// the outputs, once per order
    outputs: Vec<u32>,
    /// 1 for the first block, 2 for the second, ...
    orders: Vec<i32>,
    /// the target's inputs, once per order
    inputs: Vec<u32>,
    rates: Vec<f64>,
    pub delivery: Delivery,
    pub feedthrough: Option<Feedthrough>,
}

impl Transfer {
    pub fn new(
        source: usize,
        target: usize,
        outputs: &[u32],
        inputs: &[u32],
        order: usize,
        delivery: Delivery,
        feedthrough: Option<Feedthrough>,
    ) -> Transfer {
        let orders = (1..=order as i32)
            .flat_map(|k| std::iter::repeat_n(k, outputs.len()))
            .collect();
        Transfer {
            source,
            target,
            outputs: outputs.repeat(order),
            inputs: inputs.repeat(order),
            rates: vec![0.0; order * outputs.len()],
            orders,
            delivery,
            feedthrough,
        }
    }

    /// Read the rates at `t` and deliver them.
    pub fn hand_over(
        &mut self,
        t: f64,
        fmus: &[Fmu; 2],
        links: &[Link],
        answerers: &mut [Option<Answerer>; 2],
    ) -> Call {
        let source = &fmus[self.source];
        source.get_output_derivatives(&self.outputs, &self.orders, &mut self.rates)?;
        if let Some(f) = &mut self.feedthrough {
            fmus[f.rate_source].get_output_derivatives(&f.rate_outputs, &f.ones, &mut f.seed)?;
            let n = f.along.len();
            source.get_directional_derivative(
                &self.outputs[..n],
                &f.inputs,
                &f.seed,
                &mut f.along,
            )?;
            for (rate, d) in self.rates.iter_mut().zip(&f.along) {
                *rate += d;
            }
        }
        match self.delivery {
            Delivery::InputDerivatives => {
                fmus[self.target].set_input_derivatives(&self.inputs, &self.orders, &self.rates)
            }
            Delivery::Intermediate { link } => {
                if let Some(a) = &mut answerers[self.target] {
                    a.extrapolation
                        .start_step(t, &links[link].values, &self.rates);
                }
                Ok(())
            }
        }
    }
}
