//! A board whose firmware panics at its first control step: what heli-pil
//! must report (the panic's message, from the board's stderr) and end on,
//! with a non-zero exit. The PIL tests fly it.
#![no_std]
#![no_main]

mod faulty;

use cortex_m_rt::entry;

#[entry]
fn main() -> ! {
    faulty::until_first_tick("panics (a test board)");
    panic!("the test board's control step panics")
}
