//! The board's link to the processor-in-the-loop host: fixed frames, one
//! reply to each request (docs/firmware.md has the table).
//!
//! A frame is an 8-byte header, its tag (four ASCII bytes) and the payload's
//! length (u32, little-endian), then the payload; numbers are little-endian,
//! reals f64. The board says first what it carries (HELO: the names of its
//! inputs and outputs, which the host checks against the controller FMU it
//! stands in for), so the host never assumes a layout.

use core::fmt::{self, Write};

use crate::host::{HostError, HostFile};

/// HELO's first bytes: this is a PIL board.
pub const MAGIC: [u8; 8] = *b"heli-pil";
/// The frames' layout; the host refuses a board of another version.
pub const VERSION: u32 = 1;
/// The longest payload either side sends.
pub const MAX_PAYLOAD: usize = 1024;

/// Board to host, once at boot: MAGIC, VERSION, the numbers of inputs and
/// outputs, their names and the firmware's name, each NUL-terminated.
pub const HELLO: [u8; 4] = *b"HELO";
/// Host to board: the start time (f64), then the parameter block
/// (postcard of `heli::ControllerParams`). Reply READY or FAIL.
pub const PARAMETERS: [u8; 4] = *b"PARM";
/// The parameters are taken; the controller sits at the start time.
pub const READY: [u8; 4] = *b"OKAY";
/// Host to board, each communication point: flags (u32, bit 0: first step
/// the internal states over [t, t + h] with the inputs held since the last
/// TICK), 4 bytes of padding, t and h (f64), then the inputs at the new time
/// (f64 each, HELO's order). Reply OUTPUTS or FAIL.
pub const TICK: [u8; 4] = *b"TICK";
/// TICK's flag: step before evaluating.
pub const STEP_FIRST: u32 = 1;
/// The outputs at the current time (f64 each, HELO's order).
pub const OUTPUTS: [u8; 4] = *b"OUTS";
/// Host to board: the run is over. Reply STATS, then the board exits.
pub const DONE: [u8; 4] = *b"DONE";
/// The worst stack depth of the run and the stack's size (u32 bytes each),
/// and the TICKs served (u32).
pub const STATS: [u8; 4] = *b"STAT";
/// A request the board refused, with its reason (UTF-8); after a protocol
/// error the board exits.
pub const FAIL: [u8; 4] = *b"FAIL";

/// A frame's payload, assembled or read in place.
pub struct Payload {
    bytes: [u8; MAX_PAYLOAD],
    len: usize,
}

impl Payload {
    pub const fn new() -> Self {
        Payload {
            bytes: [0; MAX_PAYLOAD],
            len: 0,
        }
    }

    pub fn clear(&mut self) {
        self.len = 0;
    }

    pub fn as_bytes(&self) -> &[u8] {
        &self.bytes[..self.len]
    }

    /// Appends `data`, as much of it as fits.
    pub fn put(&mut self, data: &[u8]) {
        let n = data.len().min(MAX_PAYLOAD - self.len);
        self.bytes[self.len..self.len + n].copy_from_slice(&data[..n]);
        self.len += n;
    }

    pub fn put_u32(&mut self, x: u32) {
        self.put(&x.to_le_bytes());
    }

    pub fn put_f64(&mut self, x: f64) {
        self.put(&x.to_le_bytes());
    }

    /// `s` and its terminating NUL.
    pub fn put_name(&mut self, s: &str) {
        self.put(s.as_bytes());
        self.put(&[0]);
    }
}

impl Default for Payload {
    fn default() -> Self {
        Payload::new()
    }
}

impl Write for Payload {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        self.put(s.as_bytes());
        Ok(())
    }
}

/// Reads a request's fields in order; a payload too short for them is an
/// error the board reports, never a read past its end.
pub struct Fields<'a> {
    bytes: &'a [u8],
}

impl<'a> Fields<'a> {
    pub fn new(bytes: &'a [u8]) -> Self {
        Fields { bytes }
    }

    fn take<const N: usize>(&mut self) -> Option<[u8; N]> {
        let (head, rest) = self.bytes.split_first_chunk::<N>()?;
        self.bytes = rest;
        Some(*head)
    }

    pub fn u32(&mut self) -> Option<u32> {
        self.take().map(u32::from_le_bytes)
    }

    pub fn f64(&mut self) -> Option<f64> {
        self.take().map(f64::from_le_bytes)
    }

    /// What is left.
    pub fn rest(self) -> &'a [u8] {
        self.bytes
    }
}

/// A request as read: its tag and payload.
pub struct Request<'a> {
    pub tag: [u8; 4],
    pub payload: &'a [u8],
}

/// Why the link failed: the host went away, or sent what no request is.
#[derive(Debug)]
pub enum LinkError {
    Host(HostError),
    /// A request longer than MAX_PAYLOAD (the link is out of step).
    TooLong {
        tag: [u8; 4],
        len: u32,
    },
}

impl From<HostError> for LinkError {
    fn from(e: HostError) -> Self {
        LinkError::Host(e)
    }
}

impl fmt::Display for LinkError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LinkError::Host(e) => write!(f, "{e}"),
            LinkError::TooLong { tag, len } => write!(
                f,
                "protocol error: request {} of {len} bytes, more than {MAX_PAYLOAD}",
                Tag(tag)
            ),
        }
    }
}

/// A tag as its four characters (bytes outside ASCII as escapes).
pub struct Tag<'a>(pub &'a [u8; 4]);

impl fmt::Display for Tag<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for &b in self.0 {
            if b.is_ascii_graphic() {
                f.write_char(b as char)?;
            } else {
                write!(f, "\\x{b:02x}")?;
            }
        }
        Ok(())
    }
}

/// The two host files of the link: requests in, replies out.
pub struct Link {
    requests: HostFile,
    replies: HostFile,
    buffer: Payload,
}

impl Link {
    /// The host's FIFOs in QEMU's working directory: `to_board` and
    /// `from_board` (each open blocks until the host has the other end).
    pub fn open() -> Result<Self, LinkError> {
        let requests = HostFile::open_read(b"to_board\0")?;
        let replies = HostFile::open_write(b"from_board\0")?;
        Ok(Link {
            requests,
            replies,
            buffer: Payload::new(),
        })
    }

    /// The next request (its payload valid until the next call).
    pub fn receive(&mut self) -> Result<Request<'_>, LinkError> {
        let mut header = [0u8; 8];
        self.requests.read_exact(&mut header)?;
        let mut fields = Fields::new(&header);
        let tag = fields.u32().expect("8 bytes").to_le_bytes();
        let len = fields.u32().expect("8 bytes");
        if len as usize > MAX_PAYLOAD {
            return Err(LinkError::TooLong { tag, len });
        }
        let payload = &mut self.buffer.bytes[..len as usize];
        self.requests.read_exact(payload)?;
        Ok(Request { tag, payload })
    }

    pub fn send(&mut self, tag: [u8; 4], payload: &[u8]) -> Result<(), LinkError> {
        let mut header = [0u8; 8];
        header[..4].copy_from_slice(&tag);
        header[4..].copy_from_slice(&(payload.len() as u32).to_le_bytes());
        self.replies.write_all(&header)?;
        self.replies.write_all(payload)?;
        Ok(())
    }
}
