//! A board that stops answering at its first control step (a stuck control
//! loop): heli-pil must give up after its board timeout with a message and a
//! non-zero exit, and end the emulator. The PIL tests fly it.
#![no_std]
#![no_main]

mod faulty;

use cortex_m_rt::entry;

#[entry]
fn main() -> ! {
    faulty::until_first_tick("hangs (a test board)");
    loop {
        cortex_m::asm::nop();
    }
}
