//! `libpil_insn_count.so`, a QEMU TCG plugin (plugin API version 1, QEMU
//! 7.2): the instructions the emulated board executes in each control step,
//! counted exactly between two addresses.
//!
//! `-plugin libpil_insn_count.so,begin=ADDR,end=ADDR,out=PATH`: every
//! translated instruction adds 1 to a counter as it executes (an inline add,
//! no call); the instruction at `begin` (the firmware's `pil_step_begin`)
//! notes the counter, the one at `end` (`pil_step_end`) appends the
//! difference, the instructions from one to the other, to the list that is
//! written to `out` at exit as little-endian u32s, one a step.
//!
//! `unsafe` here is the plugin API's FFI: QEMU calls in through
//! `qemu_plugin_install` and the callbacks, the plugin calls QEMU's
//! functions on the handles QEMU passed it.
#![deny(unsafe_op_in_unsafe_fn)]
#![warn(clippy::undocumented_unsafe_blocks)]

use std::ffi::{c_char, c_int, c_uint, c_void, CStr};
use std::fs;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Mutex, OnceLock};

use qemu_plugin_sys::{
    qemu_info_t, qemu_plugin_cb_flags, qemu_plugin_id_t, qemu_plugin_insn_vaddr, qemu_plugin_op,
    qemu_plugin_register_atexit_cb, qemu_plugin_register_vcpu_insn_exec_cb,
    qemu_plugin_register_vcpu_insn_exec_inline, qemu_plugin_register_vcpu_tb_trans_cb,
    qemu_plugin_tb, qemu_plugin_tb_get_insn, qemu_plugin_tb_n_insns, QEMU_PLUGIN_VERSION,
};

/// The API version this plugin is built for; QEMU refuses a plugin outside
/// its range.
#[no_mangle]
pub static qemu_plugin_version: c_int = QEMU_PLUGIN_VERSION as c_int;

/// What the command line asked for.
struct Options {
    begin: u64,
    end: u64,
    out: String,
}

impl Options {
    /// `begin=ADDR,end=ADDR,out=PATH` as QEMU splits them (ADDR hex with
    /// 0x, or decimal; a Thumb function's odd symbol value is its even
    /// address + 1, so bit 0 is dropped).
    fn parse<'a>(args: impl Iterator<Item = &'a str>) -> Result<Self, String> {
        let (mut begin, mut end, mut out) = (None, None, None);
        for arg in args {
            let (key, value) = arg
                .split_once('=')
                .ok_or_else(|| format!("argument {arg:?} is not KEY=VALUE"))?;
            let address = || {
                let parsed = match value.strip_prefix("0x") {
                    Some(hex) => u64::from_str_radix(hex, 16),
                    None => value.parse(),
                };
                parsed
                    .map(|a| a & !1)
                    .map_err(|_| format!("{key}={value} is not an address"))
            };
            match key {
                "begin" => begin = Some(address()?),
                "end" => end = Some(address()?),
                "out" => out = Some(value.to_string()),
                _ => return Err(format!("unknown argument {key} (begin, end, out)")),
            }
        }
        match (begin, end, out) {
            (Some(begin), Some(end), Some(out)) if begin != end => Ok(Options { begin, end, out }),
            (Some(_), Some(_), Some(_)) => Err("begin and end are the same address".into()),
            _ => Err("begin=ADDR, end=ADDR and out=PATH are all needed".into()),
        }
    }
}

/// The plugin's state: QEMU runs the board's one vCPU in one thread, and
/// the inline adds are not atomic anyway (exact for one vCPU).
struct Counter {
    options: Options,
    /// Instructions executed so far (the inline add's target).
    executed: AtomicU64,
    /// `executed` at the last `begin`.
    at_begin: AtomicU64,
    steps: Mutex<Vec<u32>>,
}

static COUNTER: OnceLock<Counter> = OnceLock::new();

fn counter() -> &'static Counter {
    COUNTER.get().expect("set in qemu_plugin_install")
}

/// QEMU loads the plugin.
///
/// # Safety
/// QEMU passes `argc` valid NUL-terminated strings in `argv`.
#[no_mangle]
pub unsafe extern "C" fn qemu_plugin_install(
    id: qemu_plugin_id_t,
    _info: *const qemu_info_t,
    argc: c_int,
    argv: *mut *mut c_char,
) -> c_int {
    let args = (0..argc.max(0) as usize).map(|i| {
        // SAFETY: argv holds argc valid C strings for the call (the
        // function's contract), read here only.
        unsafe { CStr::from_ptr(*argv.add(i)) }
            .to_str()
            .unwrap_or("")
    });
    let options = match Options::parse(args) {
        Ok(options) => options,
        Err(e) => {
            eprintln!("pil_insn_count: {e}");
            return -1;
        }
    };
    let counter = Counter {
        options,
        executed: AtomicU64::new(0),
        at_begin: AtomicU64::new(0),
        steps: Mutex::new(Vec::with_capacity(1 << 17)),
    };
    if COUNTER.set(counter).is_err() {
        eprintln!("pil_insn_count: loaded twice");
        return -1;
    }
    // SAFETY: `id` is this plugin's, as QEMU passed it; the callbacks have
    // the signatures the API declares.
    unsafe {
        qemu_plugin_register_vcpu_tb_trans_cb(id, Some(on_translate));
        qemu_plugin_register_atexit_cb(id, Some(on_exit), std::ptr::null_mut());
    }
    0
}

/// A block is translated: count each of its instructions, and watch the
/// two markers.
unsafe extern "C" fn on_translate(_id: qemu_plugin_id_t, tb: *mut qemu_plugin_tb) {
    let c = counter();
    // SAFETY: `tb` is the block QEMU is translating, valid during this call.
    let n = unsafe { qemu_plugin_tb_n_insns(tb) };
    for i in 0..n {
        // SAFETY: i < n, the block's instruction count; the handle and the
        // counter's address outlive the translated code (the counter is a
        // static), which is all the registrations keep.
        unsafe {
            let insn = qemu_plugin_tb_get_insn(tb, i);
            qemu_plugin_register_vcpu_insn_exec_inline(
                insn,
                qemu_plugin_op::QEMU_PLUGIN_INLINE_ADD_U64,
                c.executed.as_ptr().cast::<c_void>(),
                1,
            );
            let at = qemu_plugin_insn_vaddr(insn);
            let marker: Option<unsafe extern "C" fn(c_uint, *mut c_void)> = if at == c.options.begin
            {
                Some(on_begin)
            } else if at == c.options.end {
                Some(on_end)
            } else {
                None
            };
            if marker.is_some() {
                qemu_plugin_register_vcpu_insn_exec_cb(
                    insn,
                    marker,
                    qemu_plugin_cb_flags::QEMU_PLUGIN_CB_NO_REGS,
                    std::ptr::null_mut(),
                );
            }
        }
    }
}

unsafe extern "C" fn on_begin(_vcpu: c_uint, _data: *mut c_void) {
    let c = counter();
    c.at_begin
        .store(c.executed.load(Ordering::Relaxed), Ordering::Relaxed);
}

unsafe extern "C" fn on_end(_vcpu: c_uint, _data: *mut c_void) {
    let c = counter();
    let step = c.executed.load(Ordering::Relaxed) - c.at_begin.load(Ordering::Relaxed);
    if let Ok(mut steps) = c.steps.lock() {
        steps.push(u32::try_from(step).unwrap_or(u32::MAX));
    }
}

/// QEMU exits (the board's semihosting exit, or the end of the emulation).
unsafe extern "C" fn on_exit(_id: qemu_plugin_id_t, _data: *mut c_void) {
    let c = counter();
    let steps = c.steps.lock().map(|s| s.clone()).unwrap_or_default();
    let bytes: Vec<u8> = steps.iter().flat_map(|s| s.to_le_bytes()).collect();
    if let Err(e) = fs::write(&c.options.out, bytes) {
        eprintln!("pil_insn_count: cannot write {}: {e}", c.options.out);
    }
}
