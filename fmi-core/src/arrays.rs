//! Checks over the arrays of a call, without early exit: a call's arrays
//! hold a few dozen elements, and these compile to vector compares instead
//! of a call to memcmp or a loop of branches.

use crate::variable::ValueReference;

/// Whether two arrays of value references are the same.
#[inline(always)]
pub(crate) fn same_refs(a: &[ValueReference], b: &[ValueReference]) -> bool {
    a.len() == b.len() && a.iter().zip(b).fold(true, |same, (x, y)| same & (x == y))
}

/// Whether every value is finite.
#[inline(always)]
pub(crate) fn all_finite(values: &[f64]) -> bool {
    values.iter().fold(true, |ok, x| ok & x.is_finite())
}
