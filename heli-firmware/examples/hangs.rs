//! A board that stops answering at its first control step (a stuck control
//! loop): heli-pil must give up after its board timeout with a message and a
//! non-zero exit, and end the emulator. The PIL tests fly it.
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
    hello(&mut reply, "hangs (a test board)");
    let _ = link.send(link::HELLO, reply.as_bytes());
    loop {
        match link.receive() {
            Ok(request) if request.tag == link::PARAMETERS => {
                let _ = link.send(link::READY, &[]);
            }
            Ok(_) => loop {
                cortex_m::asm::nop();
            },
            Err(e) => host::fail(format_args!("{e}")),
        }
    }
}
