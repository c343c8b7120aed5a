//! Text at compile time: what `const` checks of a variable table compare
//! ([`str_eq`]) and the messages they panic with ([`Message`]).

/// Whether `a` and `b` are the same text (`==` in a `const fn`).
pub const fn str_eq(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

/// A message built at compile time, for a `const` check's panic:
/// `panic!("{}", Message::new().push("a ").number(7).as_str())`. Cut at
/// [`Message::CAPACITY`] bytes.
#[derive(Clone, Copy)]
pub struct Message {
    bytes: [u8; Message::CAPACITY],
    len: usize,
}

impl Message {
    pub const CAPACITY: usize = 200;

    pub const fn new() -> Message {
        Message {
            bytes: [b' '; Message::CAPACITY],
            len: 0,
        }
    }

    /// The message followed by `text`.
    pub const fn push(mut self, text: &str) -> Message {
        let text = text.as_bytes();
        let mut k = 0;
        // Whole characters only, so that the cut stays UTF-8.
        while k < text.len() && self.len < Message::CAPACITY {
            self.bytes[self.len] = text[k];
            self.len += 1;
            k += 1;
        }
        while self.len > 0 && k < text.len() && text[k] & 0xC0 == 0x80 {
            self.len -= 1;
            k -= 1;
        }
        self
    }

    /// The message followed by `n` in decimal.
    pub const fn number(mut self, mut n: u32) -> Message {
        let mut digits = [0u8; 10];
        let mut d = digits.len();
        loop {
            d -= 1;
            digits[d] = b'0' + (n % 10) as u8;
            n /= 10;
            if n == 0 {
                break;
            }
        }
        while d < digits.len() && self.len < Message::CAPACITY {
            self.bytes[self.len] = digits[d];
            self.len += 1;
            d += 1;
        }
        self
    }

    pub const fn as_str(&self) -> &str {
        match core::str::from_utf8(self.bytes.split_at(self.len).0) {
            Ok(text) => text,
            Err(_) => "(a message cut inside a character)",
        }
    }
}

impl Default for Message {
    fn default() -> Self {
        Message::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn str_eq_is_equality() {
        assert!(str_eq("q_w", "q_w") && str_eq("", ""));
        assert!(!str_eq("q_w", "q_x") && !str_eq("q", "q_w"));
    }

    #[test]
    fn a_message_is_cut_at_its_capacity_between_characters() {
        let long = "ω".repeat(Message::CAPACITY);
        let m = Message::new().push("x").push(&long);
        assert_eq!(m.as_str().len(), Message::CAPACITY - 1);
        assert!(m.as_str().ends_with('ω'));
        assert_eq!(
            Message::new().number(0).number(4_294_967_295).as_str(),
            "04294967295"
        );
    }
}
