//! The worst stack depth of the run: cortex-m-rt paints the stack with
//! `STACK_PAINT_VALUE` at reset (feature `paint-stack`); the deepest word no
//! longer painted is the high-water mark.

use cortex_m_rt::STACK_PAINT_VALUE;

extern "C" {
    /// The stack's lowest address (the end of .bss and .uninit).
    static _stack_end: u32;
    /// The stack's top (the initial SP).
    static _stack_start: u32;
}

/// (bytes of stack ever used, the stack's size).
pub fn high_water() -> (u32, u32) {
    // Only the two linker symbols' addresses are taken, never their values.
    let (end, start) = (
        core::ptr::addr_of!(_stack_end) as usize,
        core::ptr::addr_of!(_stack_start) as usize,
    );
    let mut deepest = start;
    let mut word = end;
    while word < start {
        // SAFETY: [end, start) is the stack region cortex-m-rt's link.x
        // reserves in RAM, word-aligned; the words below the current SP are
        // not in use by anyone (no interrupts run), so a volatile read of
        // them races with nothing.
        let value = unsafe { core::ptr::read_volatile(word as *const u32) };
        if value != STACK_PAINT_VALUE {
            deepest = word;
            break;
        }
        word += 4;
    }
    ((start - deepest) as u32, (start - end) as u32)
}
