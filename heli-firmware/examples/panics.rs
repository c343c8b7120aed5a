//! A board whose firmware panics at its first control step: what heli-pil
//! must report (the panic's message, from the board's stderr) and end on,
//! with a non-zero exit. The PIL tests fly it.
#![no_std]
#![no_main]

use cortex_m_rt::entry;
use heli_firmware::board::hello;
use heli_firmware::host;
use heli_firmware::link::{self, Link, Payload};

#[entry]
fn main() -> ! {
    let Ok(mut link) = Link::open() else {
        host::fail(format_args!("no link"))
    };
    let mut reply = Payload::new();
    hello(&mut reply, "panics (a test board)");
    let _ = link.send(link::HELLO, reply.as_bytes());
    loop {
        match link.receive() {
            Ok(request) if request.tag == link::PARAMETERS => {
                let _ = link.send(link::READY, &[]);
            }
            Ok(_) => panic!("the test board's control step panics"),
            Err(e) => host::fail(format_args!("{e}")),
        }
    }
}
