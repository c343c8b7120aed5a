//! The inputs of an FMU extrapolated inside its step from the values and the
//! output derivatives at the communication point, as the runner's fmpy
//! master computes them for FMI 3.0's intermediate update
//! (`heli_cosim/intermediate.py`), operation for operation so that both give
//! the same doubles: u + u' s (+ u'' s²/2), and the measured attitude on
//! SO(3), R exp((ω s + ω' s²/2)^×) with ω = (RᵀṘ)^∨, ω' = (RᵀR̈)^∨.
//!
//! numpy evaluates the reference's 3×3 products through OpenBLAS, whose
//! kernels accumulate each entry with fused multiply-adds in the order of the
//! inner index from a zero accumulator: [`product`] does the same. Its dot
//! product of a 3-vector with itself is the plain left-to-right sum.

pub type Matrix3 = [[f64; 3]; 3];

/// (AᵀB if `transpose_a`, else AB) entry by entry: acc = 0, then
/// acc = fma(a_ik, b_kj, acc) for k = 0, 1, 2 (numpy's matmul of 3×3 doubles).
#[inline(always)]
fn product_of(a: &Matrix3, b: &Matrix3, transpose_a: bool) -> Matrix3 {
    let mut c = [[0.0; 3]; 3];
    for (i, row) in c.iter_mut().enumerate() {
        for (j, entry) in row.iter_mut().enumerate() {
            let mut acc = 0.0;
            for (k, b_k) in b.iter().enumerate() {
                let a_ik = if transpose_a { a[k][i] } else { a[i][k] };
                acc = a_ik.mul_add(b_k[j], acc);
            }
            *entry = acc;
        }
    }
    c
}

/// [`product_of`] compiled for the CPU's fused multiply-add instruction
/// (the same results as the C library's `fma`, which `mul_add` calls
/// without it, a function call each).
///
/// # Safety
/// The CPU must have FMA.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "fma")]
unsafe fn product_fma(a: &Matrix3, b: &Matrix3, transpose_a: bool) -> Matrix3 {
    product_of(a, b, transpose_a)
}

fn fused_product(a: &Matrix3, b: &Matrix3, transpose_a: bool) -> Matrix3 {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("fma") {
        // SAFETY: the CPU has FMA (just checked).
        return unsafe { product_fma(a, b, transpose_a) };
    }
    product_of(a, b, transpose_a)
}

/// Aᵀ B as numpy computes `a.T @ b`.
pub fn transpose_product(a: &Matrix3, b: &Matrix3) -> Matrix3 {
    fused_product(a, b, true)
}

/// (m - mᵀ)/2 as a vector: the ω of a skew-symmetric ω^×.
pub fn vee(m: &Matrix3) -> [f64; 3] {
    [
        0.5 * (m[2][1] - m[1][2]),
        0.5 * (m[0][2] - m[2][0]),
        0.5 * (m[1][0] - m[0][1]),
    ]
}

/// exp(w^×) by Rodrigues' formula (its series near w = 0).
#[inline(always)]
pub fn so3_exp(w: [f64; 3]) -> Matrix3 {
    let theta2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
    let k = [[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]];
    let (a, b) = if theta2 < 1e-12 {
        (1.0 - theta2 / 6.0, 0.5 - theta2 / 24.0)
    } else {
        let theta = theta2.sqrt();
        (theta.sin() / theta, (1.0 - theta.cos()) / theta2)
    };
    let kk = product_of(&k, &k, false);
    let mut e = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            let eye = if i == j { 1.0 } else { 0.0 };
            e[i][j] = (eye + a * k[i][j]) + b * kk[i][j];
        }
    }
    e
}

/// The nine entries at `at` (R_11, R_12, ..., R_33) of `values` as a matrix.
fn matrix_at(values: &[f64], at: &[usize; 9]) -> Matrix3 {
    let mut m = [[0.0; 3]; 3];
    for (n, &i) in at.iter().enumerate() {
        m[n / 3][n % 3] = values[i];
    }
    m
}

/// The extrapolation of one step: set at each communication point
/// ([`Extrapolation::start_step`]), evaluated at the times inside the step
/// ([`Extrapolation::at`]).
pub struct Extrapolation {
    /// 1 or 2
    order: usize,
    /// positions of R_11..R_33 among the inputs, if all nine are there
    attitude: Option<[usize; 9]>,
    t: f64,
    /// the inputs at the communication point
    base: Vec<f64>,
    /// their derivatives of orders 1..order, order after order
    rates: Vec<f64>,
    r0: Matrix3,
    body_rates: [[f64; 3]; 2],
}

impl Extrapolation {
    pub fn new(n: usize, order: usize, attitude: Option<[usize; 9]>) -> Extrapolation {
        Extrapolation {
            order,
            attitude,
            t: 0.0,
            base: vec![0.0; n],
            rates: vec![0.0; order * n],
            r0: [[0.0; 3]; 3],
            body_rates: [[0.0; 3]; 2],
        }
    }

    /// The inputs as set at the communication point `t` and their rates
    /// there (`order` blocks of the inputs' length).
    pub fn start_step(&mut self, t: f64, base: &[f64], rates: &[f64]) {
        self.t = t;
        self.base.copy_from_slice(base);
        self.rates.copy_from_slice(rates);
        if let Some(at) = &self.attitude {
            self.r0 = matrix_at(base, at);
            let n = base.len();
            for (k, rate) in self.rates.chunks_exact(n).enumerate() {
                self.body_rates[k] = vee(&transpose_product(&self.r0, &matrix_at(rate, at)));
            }
        }
    }

    /// The inputs at `time` into `u` (as long as the inputs).
    pub fn at(&self, time: f64, u: &mut [f64]) {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("fma") {
            // SAFETY: the CPU has FMA (just checked).
            return unsafe { self.at_fma(time, u) };
        }
        self.at_any(time, u)
    }

    /// [`Extrapolation::at`] compiled for the CPU's fused multiply-add (its
    /// products only: no other operation is contracted).
    ///
    /// # Safety
    /// The CPU must have FMA.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "fma")]
    unsafe fn at_fma(&self, time: f64, u: &mut [f64]) {
        self.at_any(time, u)
    }

    #[inline(always)]
    fn at_any(&self, time: f64, u: &mut [f64]) {
        let s = time - self.t;
        let n = u.len();
        let half_s2 = 0.5 * s * s;
        let (first, second) = self.rates.split_at(n);
        let linear = u.iter_mut().zip(self.base.iter().zip(first));
        if self.order > 1 {
            for ((ui, (b, r)), q) in linear.zip(second) {
                *ui = (b + r * s) + q * half_s2;
            }
        } else {
            for (ui, (b, r)) in linear {
                *ui = b + r * s;
            }
        }
        if let Some(at) = &self.attitude {
            let mut w = self.body_rates[0].map(|x| x * s);
            if self.order > 1 {
                for (wi, ri) in w.iter_mut().zip(self.body_rates[1]) {
                    *wi += ri * half_s2;
                }
            }
            let r = product_of(&self.r0, &so3_exp(w), false);
            for (n, &i) in at.iter().enumerate() {
                u[i] = r[n / 3][n % 3];
            }
        }
    }
}
