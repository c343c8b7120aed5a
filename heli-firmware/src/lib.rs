//! heli's controller as flight firmware for a Cortex-M7 with its
//! double-precision FPU: the law of `heli` run as HeliController.fmu runs it
//! (`board`), linked to a processor-in-the-loop host that flies the plant
//! FMU (`link`, over semihosting files, `host`), with the worst stack depth
//! measured (`stack`) and a panic or fault reported to the host and ending
//! the emulation. No heap: every buffer is a fixed array.
#![no_std]

pub mod board;
pub mod host;
pub mod link;
pub mod stack;

use core::panic::PanicInfo;

use cortex_m_rt::{exception, ExceptionFrame};

#[panic_handler]
fn panic(info: &PanicInfo<'_>) -> ! {
    host::fail(format_args!("{info}"))
}

#[exception]
unsafe fn HardFault(frame: &ExceptionFrame) -> ! {
    host::fail(format_args!(
        "hard fault at pc {:#010x} (lr {:#010x})",
        frame.pc(),
        frame.lr()
    ))
}

/// Where the PIL host's instruction counter starts a control step: called
/// before the tick's work, never inlined, so the counter sees its address.
#[no_mangle]
#[inline(never)]
pub extern "C" fn pil_step_begin(tick: u32) -> u32 {
    core::hint::black_box(tick)
}

/// Where the counter ends a control step (after the outputs are computed).
#[no_mangle]
#[inline(never)]
pub extern "C" fn pil_step_end(tick: u32) -> u32 {
    core::hint::black_box(tick.wrapping_add(1))
}
