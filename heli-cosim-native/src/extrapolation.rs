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

/// A B as numpy computes `a @ b`.
pub fn product(a: &Matrix3, b: &Matrix3) -> Matrix3 {
    product_of(a, b, false)
}

/// Aᵀ B as numpy computes `a.T @ b`.
pub fn transpose_product(a: &Matrix3, b: &Matrix3) -> Matrix3 {
    product_of(a, b, true)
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
pub fn so3_exp(w: [f64; 3]) -> Matrix3 {
    let theta2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
    let k = [[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]];
    let (a, b) = if theta2 < 1e-12 {
        (1.0 - theta2 / 6.0, 0.5 - theta2 / 24.0)
    } else {
        let theta = theta2.sqrt();
        (theta.sin() / theta, (1.0 - theta.cos()) / theta2)
    };
    let kk = product(&k, &k);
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
        let s = time - self.t;
        let n = u.len();
        let half_s2 = 0.5 * s * s;
        for (i, ui) in u.iter_mut().enumerate() {
            *ui = self.base[i] + self.rates[i] * s;
            if self.order > 1 {
                *ui += self.rates[n + i] * half_s2;
            }
        }
        if let Some(at) = &self.attitude {
            let mut w = self.body_rates[0].map(|x| x * s);
            if self.order > 1 {
                for (wi, ri) in w.iter_mut().zip(self.body_rates[1]) {
                    *wi += ri * half_s2;
                }
            }
            let r = product(&self.r0, &so3_exp(w));
            for (n, &i) in at.iter().enumerate() {
                u[i] = r[n / 3][n % 3];
            }
        }
    }
}
