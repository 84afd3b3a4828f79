//! Quantities as a person reads them in messages: "1 instant", "3 instants",
//! "contacts 1, 2 and 4".

/// `n` with the singular or the plural words after it: "1 instant", "3 instants".
pub fn count(n: usize, one: &str, many: &str) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}

/// Contacts by their 1-based numbers, as a person reads them: `contact 3`, `contacts 1, 2
/// and 4`.
pub fn contact_list(numbers: &[usize]) -> String {
    let numbers: Vec<String> = numbers.iter().map(|i| i.to_string()).collect();
    match numbers.as_slice() {
        [] => "no contacts".to_owned(),
        [one] => format!("contact {one}"),
        [rest @ .., last] => format!("contacts {} and {last}", rest.join(", ")),
    }
}
