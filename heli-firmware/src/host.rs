//! Files on the host through Arm semihosting (QEMU's `-semihosting-config
//! enable=on,target=native`): each call a `bkpt 0xab` that QEMU answers with
//! the host's open, read or write, blocking the core until it returns.
//! Reports to the host's stderr and the exit status go the same way.

use core::fmt::{self, Write};

use cortex_m_semihosting::{debug, hio, nr, syscall};

/// A semihosting call that failed: which, and on what.
#[derive(Debug)]
pub enum HostError {
    Open(&'static [u8]),
    /// The host closed its end (a read got no byte) or the read failed.
    Read,
    Write,
}

impl fmt::Display for HostError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            HostError::Open(path) => {
                let name = path.strip_suffix(b"\0").unwrap_or(path);
                let name = core::str::from_utf8(name).unwrap_or("?");
                write!(f, "cannot open the host file {name}")
            }
            HostError::Read => f.write_str("the host closed the link (read)"),
            HostError::Write => f.write_str("the host closed the link (write)"),
        }
    }
}

/// An open host file.
pub struct HostFile {
    handle: usize,
}

impl HostFile {
    /// `path` (NUL-terminated) for reading, in binary mode.
    pub fn open_read(path: &'static [u8]) -> Result<Self, HostError> {
        Self::open(path, nr::open::R_BINARY)
    }

    /// `path` (NUL-terminated) for writing, in binary mode.
    pub fn open_write(path: &'static [u8]) -> Result<Self, HostError> {
        Self::open(path, nr::open::W_TRUNC_BINARY)
    }

    fn open(path: &'static [u8], mode: usize) -> Result<Self, HostError> {
        debug_assert_eq!(path.last(), Some(&0));
        // SAFETY: SYS_OPEN reads `path.len() - 1` bytes from `path`, a
        // NUL-terminated static byte string, and writes nothing.
        let handle = unsafe { syscall!(OPEN, path.as_ptr(), mode, path.len() - 1) };
        if handle as isize == -1 {
            Err(HostError::Open(path))
        } else {
            Ok(HostFile { handle })
        }
    }

    /// Fills `buffer`, in as many reads as the host takes (a FIFO returns
    /// what it has).
    pub fn read_exact(&self, mut buffer: &mut [u8]) -> Result<(), HostError> {
        while !buffer.is_empty() {
            // SAFETY: SYS_READ writes at most `buffer.len()` bytes into
            // `buffer`, which is valid and exclusively borrowed for that
            // long; it returns how many of them it did not write.
            let unread = unsafe { syscall!(READ, self.handle, buffer.as_mut_ptr(), buffer.len()) };
            if unread >= buffer.len() {
                // 0 bytes (end of file) or an error (-1).
                return Err(HostError::Read);
            }
            let read = buffer.len() - unread;
            buffer = &mut buffer[read..];
        }
        Ok(())
    }

    /// Writes all of `data`.
    pub fn write_all(&self, mut data: &[u8]) -> Result<(), HostError> {
        while !data.is_empty() {
            // SAFETY: SYS_WRITE reads at most `data.len()` bytes from `data`
            // and returns how many it did not write.
            let unwritten = unsafe { syscall!(WRITE, self.handle, data.as_ptr(), data.len()) };
            if unwritten >= data.len() {
                return Err(HostError::Write);
            }
            data = &data[data.len() - unwritten..];
        }
        Ok(())
    }
}

/// Says `message` on the host's stderr (one line, `heli-firmware: ` first)
/// and ends the emulation with a failure status.
pub fn fail(message: fmt::Arguments<'_>) -> ! {
    if let Ok(mut stderr) = hio::hstderr() {
        let _ = stderr.write_fmt(format_args!("heli-firmware: {message}\n"));
    }
    exit(false)
}

/// Ends the emulation: QEMU exits with 0 (`success`) or 1.
pub fn exit(success: bool) -> ! {
    debug::exit(if success {
        debug::EXIT_SUCCESS
    } else {
        debug::EXIT_FAILURE
    });
    // On a board without a debugger semihosting is not there: stop here.
    loop {
        cortex_m::asm::wfi();
    }
}
