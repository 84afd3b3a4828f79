//! Values of the numeric flags clap cannot check with a message that says what would be
//! valid: whole numbers in a range, memory sizes.

/// A numeric flag's value: a whole number from `lo` to `hi`, or a message that says what
/// would be valid (clap's own says only `invalid digit found in string`).
pub fn whole_number(s: &str, lo: u64, hi: u64) -> Result<u64, String> {
    let valid = format!("give a whole number from {lo} to {hi}");
    match s.trim().parse::<u64>() {
        Ok(n) if (lo..=hi).contains(&n) => Ok(n),
        Ok(n) => Err(format!("{n} is out of range; {valid}")),
        Err(e) if *e.kind() == std::num::IntErrorKind::PosOverflow => {
            Err(format!("{} is out of range; {valid}", s.trim()))
        }
        Err(_) => Err(format!("`{s}` is not a whole number; {valid}")),
    }
}

/// `4G`, `512M`, `64k` (powers of 1024; `4GB`, `4GiB` too), or a number of bytes; at
/// least 1000 bytes.
pub fn parse_size(s: &str) -> Result<usize, String> {
    let valid = "write e.g. 4G, 512M, 64k or 1000000 (bytes), at least 1000 bytes";
    let t = s.trim();
    let t = t
        .strip_suffix("iB")
        .or_else(|| t.strip_suffix('B'))
        .or_else(|| t.strip_suffix('b'))
        .unwrap_or(t);
    let (num, mult) = match t.chars().last() {
        Some('k' | 'K') => (&t[..t.len() - 1], 1u64 << 10),
        Some('m' | 'M') => (&t[..t.len() - 1], 1 << 20),
        Some('g' | 'G') => (&t[..t.len() - 1], 1 << 30),
        Some('t' | 'T') => (&t[..t.len() - 1], 1 << 40),
        _ => (t, 1),
    };
    let v: f64 = num
        .trim()
        .parse()
        .map_err(|_| format!("`{s}` is not a size; {valid}"))?;
    if !(v.is_finite() && v > 0.0) {
        return Err(format!("`{s}` is not a positive size; {valid}"));
    }
    let bytes = v * mult as f64;
    if bytes < 1000.0 {
        return Err(format!(
            "`{s}` is less than 1000 bytes, too little for any table; {valid}"
        ));
    }
    // Sizes beyond the address space mean "no limit".
    Ok(if bytes >= usize::MAX as f64 {
        usize::MAX
    } else {
        bytes as usize
    })
}

#[cfg(test)]
mod tests {
    use super::{parse_size, whole_number};

    #[test]
    fn whole_numbers_in_range_parse_and_others_say_what_is_valid() {
        assert_eq!(whole_number(" 7 ", 3, 1000), Ok(7));
        assert_eq!(whole_number("1000", 3, 1000), Ok(1000));
        for (bad, why) in [
            ("2", "2 is out of range"),
            ("1001", "1001 is out of range"),
            (
                "99999999999999999999",
                "99999999999999999999 is out of range",
            ),
            ("-3", "`-3` is not a whole number"),
            ("3.5", "`3.5` is not a whole number"),
            ("", "`` is not a whole number"),
        ] {
            let e = whole_number(bad, 3, 1000).unwrap_err();
            assert!(e.starts_with(why), "{bad}: {e}");
            assert!(
                e.ends_with("give a whole number from 3 to 1000"),
                "{bad}: {e}"
            );
        }
    }

    #[test]
    fn sizes_parse_with_units() {
        assert_eq!(parse_size("4G"), Ok(4 << 30));
        assert_eq!(parse_size("512m"), Ok(512 << 20));
        assert_eq!(parse_size("1000"), Ok(1000));
        assert_eq!(parse_size("4GB"), Ok(4 << 30));
        assert_eq!(parse_size("1.5KiB"), Ok(1536));
        assert_eq!(parse_size("1e30G"), Ok(usize::MAX));
        for bad in ["lots", "-1G", "0", "0.5", "100", "nan", "inf", "G", ""] {
            let e = parse_size(bad).unwrap_err();
            assert!(e.contains("at least 1000 bytes"), "{bad}: {e}");
        }
    }
}
