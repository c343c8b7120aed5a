//! The board: says HELO, takes the parameters, then answers each TICK with
//! the outputs of one control step until DONE, and exits with the worst
//! stack depth reported. The law's refusals (HeliError) go back as FAIL and
//! the board goes on; a broken link ends it with the reason on stderr.
#![no_std]
#![no_main]

use core::fmt::Write;

use cortex_m_rt::entry;
use heli::ControllerParams;
use heli_firmware::board::{hello, Board, INPUTS};
use heli_firmware::link::{self, Fields, Link, LinkError, Payload, Tag};
use heli_firmware::{host, pil_step_begin, pil_step_end, stack};

/// What HELO names this firmware as.
const FIRMWARE: &str = concat!("heli-firmware ", env!("CARGO_PKG_VERSION"));

#[entry]
fn main() -> ! {
    match serve() {
        Ok(()) => host::exit(true),
        Err(e) => host::fail(format_args!("{e}")),
    }
}

fn serve() -> Result<(), LinkError> {
    let mut link = Link::open()?;
    let mut reply = Payload::new();
    hello(&mut reply, FIRMWARE);
    link.send(link::HELLO, reply.as_bytes())?;
    let mut board: Option<Board> = None;
    let mut ticks: u32 = 0;
    loop {
        reply.clear();
        let request = link.receive()?;
        let tag = request.tag;
        let answer = match tag {
            link::PARAMETERS => parameters(request.payload, &mut reply).map(|b| {
                board = Some(b);
                link::READY
            }),
            link::TICK => match board.as_mut() {
                Some(board) => {
                    let answer = tick(board, ticks, request.payload, &mut reply);
                    ticks = ticks.wrapping_add(1);
                    answer
                }
                None => {
                    let _ = write!(reply, "protocol error: TICK before PARM");
                    Err(Fatal)
                }
            },
            link::DONE => {
                let (used, size) = stack::high_water();
                reply.put_u32(used);
                reply.put_u32(size);
                reply.put_u32(ticks);
                link.send(link::STATS, reply.as_bytes())?;
                return Ok(());
            }
            other => {
                let _ = write!(reply, "protocol error: unknown request {}", Tag(&other));
                Err(Fatal)
            }
        };
        match answer {
            Ok(tag) => link.send(tag, reply.as_bytes())?,
            Err(Refused) => link.send(link::FAIL, reply.as_bytes())?,
            Err(Fatal) => {
                link.send(link::FAIL, reply.as_bytes())?;
                host::fail(format_args!(
                    "{}",
                    core::str::from_utf8(reply.as_bytes()).unwrap_or("protocol error")
                ));
            }
        }
    }
}

/// Why a request got FAIL: the law or the parameters refused it (the board
/// goes on), or the link is out of step (the board ends).
enum Failure {
    Refused,
    Fatal,
}
use Failure::{Fatal, Refused};

/// PARM: the start time and the parameter block.
fn parameters(payload: &[u8], reply: &mut Payload) -> Result<Board, Failure> {
    let mut fields = Fields::new(payload);
    let Some(t0) = fields.f64() else {
        let _ = write!(reply, "protocol error: PARM of {} bytes", payload.len());
        return Err(Fatal);
    };
    let params: ControllerParams = match postcard::from_bytes(fields.rest()) {
        Ok(p) => p,
        Err(e) => {
            let _ = write!(
                reply,
                "the parameter block is not heli's ControllerParams: {e}"
            );
            return Err(Fatal);
        }
    };
    Board::new(params, t0).map_err(|e| {
        let _ = write!(reply, "{e}");
        Refused
    })
}

/// TICK: one control step between the instruction counter's markers.
fn tick(
    board: &mut Board,
    n: u32,
    payload: &[u8],
    reply: &mut Payload,
) -> Result<[u8; 4], Failure> {
    let mut fields = Fields::new(payload);
    let header = (fields.u32(), fields.u32(), fields.f64(), fields.f64());
    let mut inputs = [0.0; INPUTS];
    let complete = inputs
        .iter_mut()
        .all(|x| fields.f64().map(|v| *x = v).is_some());
    let (Some(flags), Some(_), Some(t), Some(h)) = header else {
        let _ = write!(reply, "protocol error: TICK of {} bytes", payload.len());
        return Err(Fatal);
    };
    if !complete || !fields.rest().is_empty() {
        let _ = write!(reply, "protocol error: TICK of {} bytes", payload.len());
        return Err(Fatal);
    }
    let step = (flags & link::STEP_FIRST != 0).then_some((t, h));
    pil_step_begin(n);
    let result = board.tick(step, &inputs);
    pil_step_end(n);
    match result {
        Ok(outputs) => {
            for x in outputs {
                reply.put_f64(x);
            }
            Ok(link::OUTPUTS)
        }
        Err(e) => {
            let _ = write!(reply, "{e}");
            Err(Refused)
        }
    }
}
