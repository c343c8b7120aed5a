//! The test master that flies the packaged FMUs with the binaries of the
//! platform it is built for (`archive-master`, built for linux64 and win64),
//! the trajectory files it writes, and a master that couples the pair by
//! Newton's method on each step (`newton`).

pub mod closed_loop;
pub mod newton;
pub mod trajectory;
