//! Numbers and lists of contacts in messages, phrased one way for every message.

use alloc::borrow::ToOwned;
use alloc::format;
use alloc::string::{String, ToString};
use alloc::vec::Vec;

/// `the grasp`, `contact 3`, `contacts 2 and 5`, `contacts 1, 2 and 4` (1-based numbers).
pub fn contacts_text(contacts: &[usize]) -> String {
    match contacts {
        [] => "the grasp".to_owned(),
        [c] => format!("contact {c}"),
        [init @ .., last] => {
            let init: Vec<String> = init.iter().map(|c| c.to_string()).collect();
            format!("contacts {} and {last}", init.join(", "))
        }
    }
}

/// A number for a message: plain where that is short, in exponent form otherwise (a
/// number near `f64::MAX` printed plainly has over 300 digits).
pub fn short_number(x: f64) -> String {
    let plain = format!("{x}");
    if plain.len() <= 16 {
        plain
    } else {
        format!("{x:e}")
    }
}
