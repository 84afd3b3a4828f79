//! Wrench streams: the paper's teapot trajectory (Section V) and CSV files.

use crate::error::{Error, Result};
use crate::linalg::Vec6;
use std::f64::consts::PI;
use std::io::{BufRead, BufReader, Read};
use std::path::Path;

/// The external wrench `w_ext` at time `t` (seconds).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WrenchSample {
    /// Time in seconds.
    pub t: f64,
    /// `[fx, fy, fz, tx, ty, tz]` acting on the object.
    pub w_ext: Vec6,
}

/// The columns of a wrench CSV, in order.
pub const CSV_HEADER: [&str; 7] = ["t", "fx", "fy", "fz", "tx", "ty", "tz"];

/// The paper's dynamic external wrench (Section V), periodic with period 5 s.
pub fn teapot_wrench(t: f64) -> Vec6 {
    let a = 2.0 + 0.5 * (2.4 * PI * t).sin();
    let s12 = (1.2 * PI * t).sin();
    let c04 = (0.4 * PI * t).cos();
    [
        0.5 * (2.4 * PI * t).cos(),
        a * (0.4 * PI * t).sin(),
        a * c04 - 5.0,
        s12.cos() * c04.sin(),
        s12.sin(),
        s12.cos() * c04.cos(),
    ]
}

/// The teapot trajectory at `t = 0, 0.005, …, 4.995` (1000 instants of 5 ms).
pub fn teapot() -> Vec<WrenchSample> {
    (0..1000)
        .map(|i| {
            let t = i as f64 * 0.005;
            WrenchSample {
                t,
                w_ext: teapot_wrench(t),
            }
        })
        .collect()
}

/// The names of the built-in trajectories.
pub const TRAJECTORIES: [&str; 1] = ["teapot"];

/// A trajectory name that is not built in: an argument's word, not an error of the
/// library's computations (the command line reports it as a usage error).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown trajectory `{name}`: the built-in trajectory is `{}`", choices.join("`, `"))]
#[non_exhaustive]
pub struct UnknownTrajectory {
    /// The name given.
    pub name: String,
    /// The names that are valid ([`TRAJECTORIES`]).
    pub choices: &'static [&'static str],
}

/// A built-in trajectory by name (one of [`TRAJECTORIES`]).
pub fn named(name: &str) -> std::result::Result<Vec<WrenchSample>, UnknownTrajectory> {
    match name {
        "teapot" => Ok(teapot()),
        other => Err(UnknownTrajectory {
            name: other.to_owned(),
            choices: &TRAJECTORIES,
        }),
    }
}

/// The longest line a wrench stream may have, in bytes (a row is a few hundred bytes; a longer
/// line, as from `/dev/zero` or a binary file, ends the reading instead of filling memory).
pub const MAX_LINE_BYTES: usize = 1 << 20;

/// Opens a wrench CSV file and checks its header.
pub fn open(path: &Path) -> Result<Reader<std::io::BufReader<std::fs::File>>> {
    let io = |source| Error::Io {
        path: path.to_owned(),
        action: "cannot read the wrench file",
        source,
    };
    if path.is_dir() {
        return Err(io(std::io::Error::new(
            std::io::ErrorKind::IsADirectory,
            "it is a directory; give a CSV file",
        )));
    }
    let file = std::fs::File::open(path).map_err(io)?;
    Reader::new(
        std::io::BufReader::with_capacity(1 << 16, file),
        &path.display().to_string(),
    )
}

/// Reads a wrench stream with header `t,fx,fy,fz,tx,ty,tz`.
pub fn read_csv(path: &Path) -> Result<Vec<WrenchSample>> {
    open(path)?.collect()
}

/// Parses a wrench stream from any reader; `origin` names it in messages. Stops at the first
/// bad line; [`Reader`] reads past bad lines, one sample at a time.
pub fn parse_csv<R: Read>(reader: R, origin: &str) -> Result<Vec<WrenchSample>> {
    Reader::new(BufReader::new(reader), origin)?.collect()
}

/// A wrench stream read one line at a time, in memory that does not grow with the stream.
///
/// [`Reader::new`] reads and checks the header; each [`Iterator::next`] then reads one row
/// and gives its sample, or an [`Error::Wrenches`] naming the line. A row that is wrong (a
/// field that is not a finite number, a wrong number of fields) is an error for that row
/// alone: the next call reads the next row. An error reading the input, or a line longer
/// than [`MAX_LINE_BYTES`], ends the stream ([`Reader::ended`]). Blank lines are skipped;
/// fields may be padded with spaces or quoted, lines may end in `\r\n`.
///
/// ```
/// use graspforce::trajectory::Reader;
/// let text = "t,fx,fy,fz,tx,ty,tz\n0,1,2,3,4,5,6\n0.1,1,2,x,4,5,6\n0.2,0,0,-3,0,0,0\n";
/// let rows: Vec<_> = Reader::new(text.as_bytes(), "w.csv").unwrap().collect();
/// assert_eq!(rows.len(), 3);
/// assert!(rows[1].as_ref().unwrap_err().to_string().starts_with("w.csv: line 3:"));
/// assert_eq!(rows[2].as_ref().unwrap().t, 0.2);
/// ```
pub struct Reader<R> {
    input: R,
    origin: String,
    line: usize,
    buf: Vec<u8>,
    time: Option<f64>,
    ended: bool,
}

impl<R: BufRead> Reader<R> {
    /// Reads the header of `input` (blank lines before it are skipped) and checks it is
    /// `t,fx,fy,fz,tx,ty,tz`; `origin` names the input in messages.
    pub fn new(input: R, origin: &str) -> Result<Reader<R>> {
        let mut r = Reader {
            input,
            origin: origin.to_owned(),
            line: 0,
            buf: Vec::new(),
            time: None,
            ended: false,
        };
        loop {
            if !r.read_line()? {
                return Err(r.bad(format!(
                    "the file is empty; expected the header `{}`",
                    CSV_HEADER.join(",")
                )));
            }
            let text = r.text()?;
            let text = if r.line == 1 {
                text.strip_prefix('\u{feff}').unwrap_or(text)
            } else {
                text
            };
            if text.trim().is_empty() {
                continue;
            }
            let names: Vec<&str> = text.split(',').map(field).collect();
            if names != CSV_HEADER {
                return Err(r.bad(format!(
                    "the header is `{}`; expected `{}`",
                    names.join(","),
                    CSV_HEADER.join(",")
                )));
            }
            return Ok(r);
        }
    }

    /// The name of the input, as messages give it.
    pub fn origin(&self) -> &str {
        &self.origin
    }

    /// The 1-based line of the row last read (the header is line 1, or later after blank
    /// lines).
    pub fn line(&self) -> usize {
        self.line
    }

    /// The time of the row last read, when its `t` field is a finite number, even if
    /// another field is wrong.
    pub fn time(&self) -> Option<f64> {
        self.time
    }

    /// True once the stream has ended: at its end, after an error reading it, or after a
    /// line too long to be a row.
    pub fn ended(&self) -> bool {
        self.ended
    }

    fn bad(&self, problem: String) -> Error {
        Error::Wrenches {
            origin: self.origin.clone(),
            line: self.line,
            problem,
        }
    }

    /// Reads the next line into `buf`; false at the end of the input.
    fn read_line(&mut self) -> Result<bool> {
        self.buf.clear();
        self.line += 1;
        let bad = |r: &Self, problem: String| Error::Wrenches {
            origin: r.origin.clone(),
            line: r.line,
            problem,
        };
        loop {
            let chunk = match self.input.fill_buf() {
                Ok(chunk) => chunk,
                Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
                Err(e) => {
                    self.ended = true;
                    return Err(bad(self, format!("cannot read: {e}")));
                }
            };
            if chunk.is_empty() {
                return Ok(!self.buf.is_empty());
            }
            let (take, whole) = match find_byte(chunk, b'\n') {
                Some(i) => (i + 1, true),
                None => (chunk.len(), false),
            };
            if self.buf.len() + take - usize::from(whole) > MAX_LINE_BYTES {
                self.ended = true;
                return Err(bad(
                    self,
                    format!(
                        "the line is longer than {MAX_LINE_BYTES} bytes; a wrench row is \
                         `t,fx,fy,fz,tx,ty,tz` (is this a CSV file?)"
                    ),
                ));
            }
            self.buf.extend_from_slice(&chunk[..take]);
            self.input.consume(take);
            if whole {
                return Ok(true);
            }
        }
    }

    /// The line in `buf`, without its line end.
    fn text(&self) -> Result<&str> {
        let text = std::str::from_utf8(&self.buf)
            .map_err(|_| self.bad("the line is not text (UTF-8)".to_owned()))?;
        let text = text.strip_suffix('\n').unwrap_or(text);
        Ok(text.strip_suffix('\r').unwrap_or(text))
    }

    /// The row in `buf`: a sample, `None` for a blank line, or what is wrong with it.
    fn row(&mut self) -> Result<Option<WrenchSample>> {
        let (time, row) = parse_row(&self.buf);
        self.time = time;
        row.map_err(|problem| self.bad(problem))
    }

    /// The next line when it lies whole in the input's buffer, parsed where it lies (the
    /// common case, without a copy), as [`Reader::read_line`] and [`Reader::row`] would
    /// read it; `None` when it does not lie whole there (`read_line` then gathers it) or
    /// the read was interrupted (`read_line` tries again).
    fn row_in_place(&mut self) -> Option<Result<Option<WrenchSample>>> {
        let chunk = match self.input.fill_buf() {
            Ok(chunk) => chunk,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => return None,
            Err(e) => {
                self.line += 1;
                self.ended = true;
                self.time = None;
                return Some(Err(self.bad(format!("cannot read: {e}"))));
            }
        };
        if chunk.is_empty() {
            // The end, read once (a terminal would wait for more if read again).
            self.line += 1;
            self.ended = true;
            return Some(Ok(None));
        }
        let end = find_byte(chunk, b'\n')?;
        if end > MAX_LINE_BYTES {
            return None;
        }
        let (time, row) = parse_row(&chunk[..=end]);
        self.input.consume(end + 1);
        self.line += 1;
        self.time = time;
        Some(row.map_err(|problem| self.bad(problem)))
    }
}

/// One line of a wrench stream, its line end included: its `t` when that is a finite
/// number (even if another field is wrong), and its sample, `None` for a blank line, or
/// what is wrong with it.
fn parse_row(
    line: &[u8],
) -> (
    Option<f64>,
    std::result::Result<Option<WrenchSample>, String>,
) {
    let Ok(text) = std::str::from_utf8(line) else {
        return (None, Err("the line is not text (UTF-8)".to_owned()));
    };
    let text = text.strip_suffix('\n').unwrap_or(text);
    let text = text.strip_suffix('\r').unwrap_or(text);
    let mut fields = [""; 7];
    let mut count = 0;
    let mut blank = true;
    let mut rest = Some(text);
    // The fields between commas (a byte search: faster than `split` on short fields).
    while let Some(line) = rest {
        let f = match find_byte(line.as_bytes(), b',') {
            Some(comma) => {
                rest = Some(&line[comma + 1..]);
                field(&line[..comma])
            }
            None => {
                rest = None;
                field(line)
            }
        };
        if let Some(slot) = fields.get_mut(count) {
            *slot = f;
        }
        blank &= f.is_empty();
        count += 1;
    }
    if blank {
        return (None, Ok(None));
    }
    let t = fields[0].parse::<f64>();
    let time = t.clone().ok().filter(|t| t.is_finite());
    if count != CSV_HEADER.len() {
        let problem = format!(
            "has {count} field{}; expected {} ({})",
            if count == 1 { "" } else { "s" },
            CSV_HEADER.len(),
            CSV_HEADER.join(",")
        );
        return (time, Err(problem));
    }
    let mut v = [0.0; 7];
    for (i, (f, x)) in fields.iter().zip(v.iter_mut()).enumerate() {
        let parsed = match i {
            0 => t.clone(),
            _ => f.parse::<f64>(),
        };
        match parsed {
            Ok(y) if y.is_finite() => *x = y,
            Ok(_) => {
                let problem = format!(
                    "column `{}` is `{f}`; every value must be finite",
                    CSV_HEADER[i]
                );
                return (time, Err(problem));
            }
            Err(_) => {
                let problem = format!("column `{}` is `{f}`, not a number", CSV_HEADER[i]);
                return (time, Err(problem));
            }
        }
    }
    let sample = WrenchSample {
        t: v[0],
        w_ext: [v[1], v[2], v[3], v[4], v[5], v[6]],
    };
    (time, Ok(Some(sample)))
}

impl<R: Read> Reader<BufReader<R>> {
    /// True when the next row is already read from the input, whole, and waits in the
    /// buffer, so that the next [`Iterator::next`] does not wait for the input (false when
    /// in doubt, as for a blank line). A program answering a live stream hands its answers
    /// on when this is false, before a read that may wait: each row is then answered at
    /// once, and rows that arrive faster than they are answered go out in large blocks.
    pub fn row_waiting(&self) -> bool {
        let buffer = self.input.buffer();
        find_byte(buffer, b'\n').is_some_and(|end| {
            buffer[..end]
                .iter()
                .any(|&b| b.is_ascii_alphanumeric() || b == b'-' || b == b'+' || b == b'.')
        })
    }
}

impl<R: BufRead> Iterator for Reader<R> {
    type Item = Result<WrenchSample>;

    fn next(&mut self) -> Option<Result<WrenchSample>> {
        while !self.ended {
            match self.row_in_place() {
                Some(Ok(None)) => continue,
                Some(Ok(Some(s))) => return Some(Ok(s)),
                Some(Err(e)) => return Some(Err(e)),
                None => {}
            }
            match self.read_line() {
                Ok(false) => self.ended = true,
                Ok(true) => match self.row() {
                    Ok(None) => {}
                    Ok(Some(s)) => return Some(Ok(s)),
                    Err(e) => return Some(Err(e)),
                },
                Err(e) => {
                    self.time = None;
                    return Some(Err(e));
                }
            }
        }
        None
    }
}

/// A field without the spaces around it and without its quotes (`"1.5"` is `1.5`).
fn field(f: &str) -> &str {
    // A field that starts and ends with an ASCII byte that is neither a space nor a quote
    // (the common case, tested without decoding) is trimmed already.
    let plain = |b: &u8| b.is_ascii() && !b.is_ascii_whitespace() && *b != b'"';
    if f.as_bytes().first().is_some_and(plain) && f.as_bytes().last().is_some_and(plain) {
        return f;
    }
    let f = f.trim();
    match f.strip_prefix('"').and_then(|g| g.strip_suffix('"')) {
        Some(inner) => inner.trim(),
        None => f,
    }
}

/// The first place of `needle` in `hay`, eight bytes at a time (a row is a few hundred
/// bytes, searched for its line end and its commas).
fn find_byte(hay: &[u8], needle: u8) -> Option<usize> {
    const ONES: u64 = 0x0101_0101_0101_0101;
    const HIGH: u64 = 0x8080_8080_8080_8080;
    let pattern = ONES * u64::from(needle);
    let mut words = hay.chunks_exact(8);
    let mut offset = 0;
    for word in &mut words {
        let bytes: [u8; 8] = word.try_into().expect("chunks of 8");
        let x = u64::from_le_bytes(bytes) ^ pattern;
        // The high bit of each byte of `x` that is zero, and perhaps of bytes above one that
        // is (a borrow): the lowest is the first zero byte.
        let zero = x.wrapping_sub(ONES) & !x & HIGH;
        if zero != 0 {
            return Some(offset + (zero.trailing_zeros() / 8) as usize);
        }
        offset += 8;
    }
    let rest = words.remainder();
    rest.iter().position(|&b| b == needle).map(|i| offset + i)
}

/// Writes a wrench stream in the same format.
pub fn write_csv<W: std::io::Write>(samples: &[WrenchSample], out: W) -> std::io::Result<()> {
    let mut w = csv::Writer::from_writer(out);
    w.write_record(CSV_HEADER)?;
    for s in samples {
        let mut row = vec![s.t.to_string()];
        row.extend(s.w_ext.iter().map(|x| x.to_string()));
        w.write_record(&row)?;
    }
    w.flush()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every built-in name gives its trajectory; another is refused with the name given and
    /// the names that are valid.
    #[test]
    fn a_trajectory_by_name() {
        for name in TRAJECTORIES {
            assert!(!named(name).unwrap().is_empty(), "{name}");
        }
        let e = named("kettle").unwrap_err();
        assert_eq!((e.name.as_str(), e.choices), ("kettle", &TRAJECTORIES[..]));
        assert_eq!(
            e.to_string(),
            "unknown trajectory `kettle`: the built-in trajectory is `teapot`"
        );
    }

    /// The word-at-a-time search against a byte-by-byte one, on every length up to 40 and
    /// every place of the byte, with bytes around it that differ from it by one bit, by
    /// 0x80 and not at all (a second copy after the first).
    #[test]
    fn find_byte_finds_the_first_copy() {
        for needle in [b'\n', b',', 0u8, 0x80, 0xff] {
            for len in 0..40 {
                for fill in [
                    b'a',
                    needle ^ 1,
                    needle ^ 0x80,
                    needle.wrapping_sub(1),
                    0,
                    0xff,
                ] {
                    let mut hay = vec![fill; len];
                    let want = hay.iter().position(|&b| b == needle);
                    assert_eq!(find_byte(&hay, needle), want, "{needle} {len} {fill}");
                    for at in 0..len {
                        hay.fill(fill);
                        hay[at] = needle;
                        if at + 3 < len {
                            hay[at + 3] = needle;
                        }
                        let want = hay.iter().position(|&b| b == needle);
                        assert_eq!(find_byte(&hay, needle), want, "{needle} {len} {fill} {at}");
                    }
                }
            }
        }
    }

    #[test]
    fn teapot_starts_as_the_formula_says() {
        let w = teapot_wrench(0.0);
        // t = 0: [0.5, 0, 2 - 5, cos(0) sin(1), sin(0), cos(0) cos(1)].
        let want = [0.5, 0.0, -3.0, 1f64.sin(), 0.0, 1f64.cos()];
        for a in 0..6 {
            assert!((w[a] - want[a]).abs() < 1e-15);
        }
        let traj = teapot();
        assert_eq!(traj.len(), 1000);
        assert!((traj[999].t - 4.995).abs() < 1e-12);
    }

    #[test]
    fn csv_round_trips_and_names_bad_lines() {
        let traj = teapot();
        let mut buf = Vec::new();
        write_csv(&traj[..5], &mut buf).unwrap();
        let back = parse_csv(buf.as_slice(), "x.csv").unwrap();
        assert_eq!(back, traj[..5]);
        let text = "t,fx,fy,fz,tx,ty,tz\n0,1,2,3,4,5,6\n0.1,1,2,x,4,5,6\n";
        let e = parse_csv(text.as_bytes(), "x.csv").unwrap_err().to_string();
        assert!(e.contains("x.csv: line 3") && e.contains("`fz`"), "{e}");
        let text = "t,fx,fy,fz,tx,ty,tz\n0,1,2,3,4,5,NaN\n";
        let e = parse_csv(text.as_bytes(), "x.csv").unwrap_err().to_string();
        assert!(e.contains("line 2") && e.contains("finite"), "{e}");
        let text = "t,fx,fy,fz,tx,ty\n";
        let e = parse_csv(text.as_bytes(), "x.csv").unwrap_err().to_string();
        assert!(e.contains("line 1") && e.contains("expected `t,fx"), "{e}");
        let text = "t,fx,fy,fz,tx,ty,tz\n0,1,2,3\n";
        let e = parse_csv(text.as_bytes(), "x.csv").unwrap_err().to_string();
        assert!(e.contains("line 2") && e.contains("has 4 fields"), "{e}");
    }

    #[test]
    fn the_reader_goes_on_past_bad_rows_and_names_them() {
        let text = "t,fx,fy,fz,tx,ty,tz\n0,1,2,3,4,5,6\n\n0.1,1,2,x,4,5,6\n0.2,1,2\n\
                    zz,1,2,3,4,5,6\n0.3,0,0,-3,0,0,1e-33\n";
        let mut r = Reader::new(text.as_bytes(), "w.csv").unwrap();
        assert_eq!(r.line(), 1);
        assert_eq!(r.next().unwrap().unwrap().w_ext[5], 6.0);
        assert_eq!(r.line(), 2);
        let e = r.next().unwrap().unwrap_err().to_string();
        assert!(e.starts_with("w.csv: line 4: column `fz` is `x`"), "{e}");
        assert_eq!(r.time(), Some(0.1));
        let e = r.next().unwrap().unwrap_err().to_string();
        assert!(e.contains("line 5: has 3 fields"), "{e}");
        assert_eq!(r.time(), Some(0.2));
        let e = r.next().unwrap().unwrap_err().to_string();
        assert!(e.contains("line 6: column `t`"), "{e}");
        assert_eq!(r.time(), None);
        assert!(!r.ended());
        let s = r.next().unwrap().unwrap();
        assert_eq!((r.line(), s.t, s.w_ext[5]), (7, 0.3, 1e-33));
        assert!(r.next().is_none());
        assert!(r.ended());
    }

    #[test]
    fn spaces_quotes_crlf_and_a_byte_order_mark_are_read() {
        let text =
            "\u{feff}t, fx,fy,fz,tx,ty,\"tz\"\r\n\r\n 1 ,\"2\",3,4,5,6,7\r\n8,9,10,11,12,13,14";
        let v = parse_csv(text.as_bytes(), "w.csv").unwrap();
        assert_eq!(v.len(), 2);
        assert_eq!(v[0].t, 1.0);
        assert_eq!(v[0].w_ext, [2.0, 3.0, 4.0, 5.0, 6.0, 7.0]);
        assert_eq!(v[1].w_ext[5], 14.0);
    }

    #[test]
    fn a_line_too_long_ends_the_stream_without_filling_memory() {
        use std::io::Read as _;
        let zeros = std::io::BufReader::new(std::io::repeat(0));
        let e = Reader::new(zeros, "/dev/zero").err().unwrap().to_string();
        assert!(
            e.contains("/dev/zero: line 1") && e.contains("longer than"),
            "{e}"
        );
        let head = "t,fx,fy,fz,tx,ty,tz\n0,1,2,3,4,5,6\n".as_bytes();
        let input = std::io::BufReader::new(head.chain(std::io::repeat(b'7')));
        let mut r = Reader::new(input, "w.csv").unwrap();
        assert!(r.next().unwrap().is_ok());
        let e = r.next().unwrap().unwrap_err().to_string();
        assert!(e.contains("line 3") && e.contains("longer than"), "{e}");
        assert!(r.ended() && r.next().is_none());
        // A long line that fits is a row like any other.
        // A line of exactly the limit is a row like any other; one byte more is not.
        let row = |len: usize| {
            format!(
                "t,fx,fy,fz,tx,ty,tz\n0,1,2,3,4,5,{}6\n",
                "0".repeat(len - 13)
            )
        };
        let v = parse_csv(row(MAX_LINE_BYTES).as_bytes(), "w").unwrap();
        assert_eq!(v[0].w_ext[5], 6.0);
        assert!(parse_csv(row(MAX_LINE_BYTES + 1).as_bytes(), "w").is_err());
    }

    #[test]
    fn a_row_is_waiting_only_when_it_lies_whole_in_the_buffer() {
        let text = "t,fx,fy,fz,tx,ty,tz\n0,1,2,3,4,5,6\n\n1,1,2,3,4,5,6\n2,1,2";
        let mut r = Reader::new(BufReader::new(text.as_bytes()), "w").unwrap();
        assert!(r.row_waiting());
        assert_eq!(r.next().unwrap().unwrap().t, 0.0);
        // A blank line next: in doubt, not waiting.
        assert!(!r.row_waiting());
        assert_eq!(r.next().unwrap().unwrap().t, 1.0);
        assert_eq!(r.line(), 4);
        // A line without its end: the next read may wait for the rest.
        assert!(!r.row_waiting());
        let e = r.next().unwrap().unwrap_err().to_string();
        assert!(e.contains("line 5: has 3 fields"), "{e}");
        assert!(r.next().is_none() && !r.row_waiting());
    }

    #[test]
    fn bytes_that_are_not_text_are_an_error_for_their_line() {
        let mut bytes = b"t,fx,fy,fz,tx,ty,tz\n0,1,2,3,4,5,\xff\n1,1,2,3,4,5,6\n".to_vec();
        let rows: Vec<_> = Reader::new(bytes.as_slice(), "w").unwrap().collect();
        assert!(
            rows[0]
                .as_ref()
                .unwrap_err()
                .to_string()
                .contains("line 2: the line is not text")
        );
        assert_eq!(rows[1].as_ref().unwrap().t, 1.0);
        bytes[0] = 0xfe;
        assert!(Reader::new(bytes.as_slice(), "w").is_err());
    }
}
