//! What the faulty test boards share: they boot as the real board does,
//! say HELO and take the parameters, up to their first control step.

use heli_firmware::board::hello;
use heli_firmware::host;
use heli_firmware::link::{self, Link, Payload};

/// Serve as `name` until the first request that is not PARM (a TICK).
pub fn until_first_tick(name: &str) {
    let mut link = Link::open().unwrap_or_else(|e| host::fail(format_args!("{e}")));
    let mut reply = Payload::new();
    hello(&mut reply, name);
    if let Err(e) = link.send(link::HELLO, reply.as_bytes()) {
        host::fail(format_args!("{e}"));
    }
    loop {
        let parameters = match link.receive() {
            Ok(request) => request.tag == link::PARAMETERS,
            Err(e) => host::fail(format_args!("{e}")),
        };
        if !parameters {
            return;
        }
        if let Err(e) = link.send(link::READY, &[]) {
            host::fail(format_args!("{e}"));
        }
    }
}
