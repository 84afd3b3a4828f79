//! Reading a grasp file: at most [`MAX_GRASP_BYTES`] of it, TOML or JSON, its values kept as
//! written until each 3-vector is checked to be exactly three numbers, so that a message
//! can show what was there.

use super::{ConeApproximation, ContactModel, ContactSpec, Grasp, GraspSpec};
use crate::error::{Error, Result};
use graspforce_core::Error as CoreError;
use serde::Deserialize;
use std::path::Path;

/// Grasp files: the strict reader of TOML and JSON text, and of files by name. A trait
/// because [`Grasp`] lives in the core, which reads no files; it is in
/// [`crate::prelude`].
///
/// ```
/// use graspforce::prelude::*;
/// use graspforce::Grasp;
///
/// let text = "friction_sides = 4\n[[contacts]]\nposition = [0.0, 0.0, 1.0]\n\
///             normal = [0.0, 0.0, -1.0]\nfriction = 0.5\nmax_force = 10.0\n";
/// let grasp = Grasp::from_toml_str(text, "one.toml")?;
/// assert_eq!(grasp.len(), 1);
/// # Ok::<(), graspforce::Error>(())
/// ```
pub trait GraspFile: Sized {
    /// Reads a grasp file: JSON when the name ends in `.json`, TOML otherwise. At most
    /// [`MAX_GRASP_BYTES`] are read: a larger file (or a device such as `/dev/zero`) is
    /// refused before it fills memory.
    fn load(path: &Path) -> Result<Self>;
    /// Parses and validates TOML text; `origin` names it in messages.
    fn from_toml_str(text: &str, origin: &str) -> Result<Self>;
    /// Parses and validates JSON text with the same fields as the TOML form.
    fn from_json_str(text: &str, origin: &str) -> Result<Self>;
}

impl GraspFile for Grasp {
    fn load(path: &Path) -> Result<Grasp> {
        let text = read_grasp_text(path)?;
        let origin = path.display().to_string();
        let is_json = path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("json"));
        if is_json {
            Grasp::from_json_str(&text, &origin)
        } else {
            Grasp::from_toml_str(&text, &origin)
        }
    }

    fn from_toml_str(text: &str, origin: &str) -> Result<Grasp> {
        if text.trim().is_empty() {
            return Err(empty(origin));
        }
        census(text, false).check(origin)?;
        let raw: RawGraspSpec = toml::from_str(text).map_err(|e| Error::Parse {
            origin: origin.to_owned(),
            message: cut_long(&format!(
                "not a valid grasp file (TOML): {}",
                e.to_string().trim_end()
            )),
        })?;
        Ok(Grasp::from_spec(&raw.into_spec(origin)?, origin)?)
    }

    fn from_json_str(text: &str, origin: &str) -> Result<Grasp> {
        // A byte order mark, as some editors write, is no JSON but means no harm (TOML takes
        // it).
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        if text.trim().is_empty() {
            return Err(empty(origin));
        }
        census(text, true).check(origin)?;
        let raw: RawGraspSpec = serde_json::from_str(text).map_err(|e| Error::Parse {
            origin: origin.to_owned(),
            message: cut_long(&format!("not a valid grasp file (JSON): {e}")),
        })?;
        Ok(Grasp::from_spec(&raw.into_spec(origin)?, origin)?)
    }
}

/// The most bytes [`Grasp::load`] reads: 64 MiB, a thousand times the largest grasp the
/// offline phase takes ([`super::MAX_WRENCHES`] wrenches need at most that many
/// contacts, a few hundred bytes each).
pub const MAX_GRASP_BYTES: u64 = 64 << 20;

/// The most contacts a grasp file may hold: each makes at least one primitive wrench, and
/// the offline phase takes at most [`super::MAX_WRENCHES`].
const MAX_CONTACTS: usize = super::MAX_WRENCHES;

/// The most keys, array elements, arrays and tables a grasp file may hold: 64 for each of
/// [`MAX_CONTACTS`], several times what a contact has (ten keys, nine numbers). Parsers
/// keep about a hundred bytes for each, so this bounds what a file costs before its
/// contacts are read.
const MAX_VALUES: usize = 64 * MAX_CONTACTS;

/// What a grasp file holds, counted before it is parsed: its contacts (`[[contacts]]`
/// headers and inline tables, `{` in JSON) and its values (every `,`, `=`, `:`, `[` and `{`
/// outside strings and comments). A few bytes of state, one pass.
#[derive(Debug, Default, PartialEq)]
struct Census {
    contacts: usize,
    values: usize,
}

/// Counts what [`Census`] counts in `text`, TOML or `json`.
fn census(text: &str, json: bool) -> Census {
    let b = text.as_bytes();
    let mut c = Census::default();
    let mut line_start = true;
    let mut i = 0;
    // The end of a string that opens at `i` with `quote` (`n` of them): the index past its
    // closing quotes. Backslashes escape in basic strings only.
    let skip = |mut i: usize, quote: u8, n: usize| {
        let escapes = quote == b'"';
        i += n;
        while i < b.len() {
            if escapes && b[i] == b'\\' {
                i += 2;
                continue;
            }
            if b[i] == quote && b[i..].len() >= n && b[i..i + n].iter().all(|&x| x == quote) {
                return i + n;
            }
            if n == 1 && b[i] == b'\n' {
                return i;
            }
            i += 1;
        }
        i
    };
    while i < b.len() {
        let x = b[i];
        match x {
            b'\n' => {
                line_start = true;
                i += 1;
                continue;
            }
            b' ' | b'\t' | b'\r' => {
                i += 1;
                continue;
            }
            b'#' if !json => {
                while i < b.len() && b[i] != b'\n' {
                    i += 1;
                }
                continue;
            }
            b'"' | b'\'' if x == b'"' || !json => {
                let triple = !json && b[i..].starts_with(&[x, x, x]);
                i = skip(i, x, if triple { 3 } else { 1 });
                line_start = false;
                continue;
            }
            b'[' if line_start && !json && b[i..].starts_with(b"[[") => {
                let end = b[i..]
                    .iter()
                    .position(|&y| y == b'\n')
                    .map_or(b.len(), |e| i + e);
                let header = &text[i + 2..end];
                if let Some(name) = header.split("]]").next()
                    && name.trim() == "contacts"
                {
                    c.contacts += 1;
                }
                c.values += 1;
                i = end;
                continue;
            }
            b'{' => {
                c.contacts += 1;
                c.values += 1;
            }
            b',' | b'=' | b':' | b'[' => c.values += 1,
            _ => {}
        }
        line_start = false;
        i += 1;
    }
    if json {
        // The grasp itself is an object.
        c.contacts = c.contacts.saturating_sub(1);
    }
    c
}

impl Census {
    /// Refuses a file with more contacts or values than a grasp may have.
    fn check(&self, origin: &str) -> Result<()> {
        let refuse = |message: String| {
            Err(Error::Parse {
                origin: origin.to_owned(),
                message,
            })
        };
        if self.contacts > MAX_CONTACTS {
            return refuse(format!(
                "the grasp file has {} contacts ([[contacts]] tables and inline tables), more \
                 than the {MAX_CONTACTS} a grasp may have (each makes at least one primitive \
                 wrench, and the offline phase takes at most {}); nothing was parsed",
                self.contacts,
                super::MAX_WRENCHES
            ));
        }
        if self.values > MAX_VALUES {
            return refuse(format!(
                "the grasp file has {} keys, arrays and array elements, more than the \
                 {MAX_VALUES} that {MAX_CONTACTS} contacts may have; nothing was parsed",
                self.values
            ));
        }
        Ok(())
    }
}

/// Values longer than this in a parser's message are cut.
const LONG: usize = 200;
/// The characters kept of a value that is cut.
const KEPT_CHARS: usize = 40;

/// A parser's message with every long value cut to its first [`KEPT_CHARS`] characters and
/// its length: the parts between quotes, backticks and line breaks (a string as the file
/// has it, the source line and the caret under it) longer than [`LONG`] bytes.
pub(crate) fn cut_long(message: &str) -> String {
    if message.len() <= LONG {
        return message.to_owned();
    }
    let mut out = String::with_capacity(LONG * 4);
    let mut rest = message;
    while !rest.is_empty() {
        let end = rest.find(['"', '`', '\'', '\n']).unwrap_or(rest.len());
        let part = &rest[..end];
        if part.len() > LONG {
            out.extend(part.chars().take(KEPT_CHARS));
            out.push_str(&format!("… ({} bytes)", part.len()));
        } else {
            out.push_str(part);
        }
        let delimiter = rest[end..].chars().next();
        if let Some(d) = delimiter {
            out.push(d);
        }
        rest = &rest[end + delimiter.map_or(0, char::len_utf8)..];
    }
    out
}

/// The text of the grasp file `path`: at most [`MAX_GRASP_BYTES`] and one byte more are read
/// (never more, whatever the file is: a device, a pipe), and a larger file is refused.
fn read_grasp_text(path: &Path) -> Result<String> {
    use std::io::Read;
    let limit = MAX_GRASP_BYTES;
    let io = |source| Error::Io {
        path: path.to_owned(),
        action: "cannot read the grasp file",
        source,
    };
    let file = std::fs::File::open(path).map_err(io)?;
    // A regular file's size sizes the buffer; a device or a pipe starts small.
    let hint = file.metadata().map(|m| m.len()).unwrap_or(0).min(limit) as usize;
    let mut bytes = Vec::with_capacity(hint.saturating_add(1));
    file.take(limit.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(io)?;
    if bytes.len() as u64 > limit {
        return Err(Error::InputTooLarge {
            origin: path.display().to_string(),
            what: "grasp file",
            limit,
        });
    }
    String::from_utf8(bytes).map_err(|e| Error::Parse {
        origin: path.display().to_string(),
        message: format!(
            "not a text file: invalid UTF-8 at byte {}; a grasp file is TOML or JSON text",
            e.utf8_error().valid_up_to()
        ),
    })
}

/// A grasp file as parsed, before its 3-vectors are checked: the same fields as
/// [`GraspSpec`], with each 3-vector kept as written so that a wrong length or a
/// non-number is reported with its contact and field (serde's fixed-size arrays would
/// silently drop extra TOML elements).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawGraspSpec {
    friction_sides: Sides,
    #[serde(default)]
    cone_approximation: ConeApproximation,
    contacts: Vec<RawContactSpec>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawContactSpec {
    #[serde(default)]
    model: Option<RawScalar>,
    position: RawVec3,
    normal: RawVec3,
    #[serde(default)]
    friction: Option<f64>,
    max_force: f64,
    #[serde(default)]
    tangent: Option<RawVec3>,
    #[serde(default)]
    torsional_friction: Option<f64>,
    #[serde(default)]
    friction_sides: Option<Sides>,
}

/// A count of cone sides as written: any whole number (the range is checked with the
/// grasp, naming the field); anything else is refused saying what a count is, not in
/// Rust's words (`expected usize`).
#[derive(Clone, Copy)]
struct Sides(usize);

impl<'de> Deserialize<'de> for Sides {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Sides, D::Error> {
        struct Count;
        impl serde::de::Visitor<'_> for Count {
            type Value = Sides;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                let max = super::MAX_WRENCHES;
                write!(f, "a whole number of cone sides, from 3 to {max}")
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> std::result::Result<Sides, E> {
                // Past usize only on 32-bit targets: as many as fit, refused by the range.
                Ok(Sides(usize::try_from(v).unwrap_or(usize::MAX)))
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> std::result::Result<Sides, E> {
                u64::try_from(v)
                    .map_err(|_| E::invalid_value(serde::de::Unexpected::Signed(v), &self))
                    .and_then(|v| self.visit_u64(v))
            }
        }
        d.deserialize_u64(Count)
    }
}

impl RawGraspSpec {
    fn into_spec(self, origin: &str) -> Result<GraspSpec> {
        let contacts = self
            .contacts
            .into_iter()
            .enumerate()
            .map(|(i, c)| {
                let vec3 = |field: &'static str, v: &RawVec3| {
                    v.numbers().ok_or_else(|| CoreError::Contact {
                        origin: origin.to_owned(),
                        contact: i + 1,
                        field,
                        problem: format!(
                            "is {}; it must be an array of exactly three numbers, such as \
                             [0.0, 0.0, 1.0]",
                            v.describe()
                        ),
                    })
                };
                let model = match &c.model {
                    None => ContactModel::Point,
                    Some(m) => parse_model(m).ok_or_else(|| CoreError::Contact {
                        origin: origin.to_owned(),
                        contact: i + 1,
                        field: "model",
                        problem: format!(
                            "is {}; it must be one of \"point\" (the default: a point contact \
                             with friction), \"frictionless\" or \"soft\" (friction and \
                             torsion about the normal)",
                            m.text()
                        ),
                    })?,
                };
                let friction = match (c.friction, model) {
                    (Some(mu), _) => mu,
                    (None, ContactModel::Frictionless) => 0.0,
                    (None, model) => {
                        return Err(CoreError::Contact {
                            origin: origin.to_owned(),
                            contact: i + 1,
                            field: "friction",
                            problem: format!(
                                "is missing; a {} contact needs its friction coefficient \
                                 (a number >= 0), or set model = \"frictionless\"",
                                model.name()
                            ),
                        }
                        .into());
                    }
                };
                Ok(ContactSpec {
                    model,
                    position: vec3("position", &c.position)?,
                    normal: vec3("normal", &c.normal)?,
                    friction,
                    max_force: c.max_force,
                    tangent: c.tangent.as_ref().map(|t| vec3("tangent", t)).transpose()?,
                    torsional_friction: c.torsional_friction,
                    friction_sides: c.friction_sides.map(|n| n.0),
                })
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(GraspSpec {
            friction_sides: self.friction_sides.0,
            cone_approximation: self.cone_approximation,
            contacts,
        })
    }
}

/// A contact model by its name in a grasp file.
fn parse_model(m: &RawScalar) -> Option<ContactModel> {
    let RawScalar::Other(text) = m else {
        return None;
    };
    ContactModel::ALL
        .into_iter()
        .find(|model| *text == format!("{:?}", model.name()))
}

/// The elements of an array kept (the rest only counted), for messages.
const KEPT: usize = 8;

/// A value where a 3-vector belongs, as written.
enum RawVec3 {
    /// An array: its first [`KEPT`] elements and its length.
    Array(Vec<RawScalar>, usize),
    /// Anything else, described.
    Other(String),
}

/// An array element, as written.
enum RawScalar {
    Number(f64, String),
    Other(String),
}

impl RawScalar {
    /// The value as written, for messages.
    fn text(&self) -> &str {
        match self {
            RawScalar::Number(_, t) | RawScalar::Other(t) => t,
        }
    }
}

impl RawVec3 {
    fn numbers(&self) -> Option<[f64; 3]> {
        match self {
            RawVec3::Array(items, 3) => {
                let mut out = [0.0; 3];
                for (o, x) in out.iter_mut().zip(items) {
                    match x {
                        RawScalar::Number(v, _) => *o = *v,
                        RawScalar::Other(_) => return None,
                    }
                }
                Some(out)
            }
            _ => None,
        }
    }

    fn describe(&self) -> String {
        match self {
            RawVec3::Other(d) => d.clone(),
            RawVec3::Array(items, len) => {
                let shown: Vec<&str> = items
                    .iter()
                    .map(|x| match x {
                        RawScalar::Number(_, t) | RawScalar::Other(t) => t.as_str(),
                    })
                    .collect();
                let more = if *len > items.len() { ", ..." } else { "" };
                let others = items
                    .iter()
                    .filter(|x| matches!(x, RawScalar::Other(_)))
                    .count();
                let what = match (*len, others) {
                    (3, _) => format!("{others} of them not numbers"),
                    (n, 0) => format!("{n} numbers"),
                    (n, _) => format!("{n} elements, not all numbers"),
                };
                format!("[{}{more}] ({what})", shown.join(", "))
            }
        }
    }
}

/// Describes scalars as a message shows them; arrays and tables by their kind.
struct Describe;

impl<'de> serde::de::Visitor<'de> for Describe {
    type Value = (Option<f64>, String);

    fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("a value")
    }
    fn visit_bool<E>(self, v: bool) -> std::result::Result<Self::Value, E> {
        Ok((None, v.to_string()))
    }
    fn visit_i64<E>(self, v: i64) -> std::result::Result<Self::Value, E> {
        Ok((Some(v as f64), v.to_string()))
    }
    fn visit_u64<E>(self, v: u64) -> std::result::Result<Self::Value, E> {
        Ok((Some(v as f64), v.to_string()))
    }
    fn visit_f64<E>(self, v: f64) -> std::result::Result<Self::Value, E> {
        Ok((Some(v), format!("{v:?}")))
    }
    fn visit_str<E>(self, v: &str) -> std::result::Result<Self::Value, E> {
        let shown: String = v.chars().take(40).collect();
        Ok((None, format!("{shown:?}")))
    }
    fn visit_unit<E>(self) -> std::result::Result<Self::Value, E> {
        Ok((None, "null".to_owned()))
    }
    fn visit_none<E>(self) -> std::result::Result<Self::Value, E> {
        Ok((None, "null".to_owned()))
    }
    fn visit_seq<A: serde::de::SeqAccess<'de>>(
        self,
        mut seq: A,
    ) -> std::result::Result<Self::Value, A::Error> {
        while seq.next_element::<serde::de::IgnoredAny>()?.is_some() {}
        Ok((None, "an array".to_owned()))
    }
    fn visit_map<A: serde::de::MapAccess<'de>>(
        self,
        mut map: A,
    ) -> std::result::Result<Self::Value, A::Error> {
        while map
            .next_entry::<serde::de::IgnoredAny, serde::de::IgnoredAny>()?
            .is_some()
        {}
        Ok((None, "a table".to_owned()))
    }
}

impl<'de> Deserialize<'de> for RawScalar {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        Ok(match d.deserialize_any(Describe)? {
            (Some(v), text) => RawScalar::Number(v, text),
            (None, text) => RawScalar::Other(text),
        })
    }
}

impl<'de> Deserialize<'de> for RawVec3 {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        struct Array;
        impl<'de> serde::de::Visitor<'de> for Array {
            type Value = RawVec3;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("an array of three numbers")
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(
                self,
                mut seq: A,
            ) -> std::result::Result<RawVec3, A::Error> {
                let mut items = Vec::new();
                let mut len = 0;
                while let Some(x) = seq.next_element::<RawScalar>()? {
                    if items.len() < KEPT {
                        items.push(x);
                    }
                    len += 1;
                }
                Ok(RawVec3::Array(items, len))
            }
            fn visit_bool<E>(self, v: bool) -> std::result::Result<RawVec3, E> {
                Ok(RawVec3::Other(v.to_string()))
            }
            fn visit_i64<E>(self, v: i64) -> std::result::Result<RawVec3, E> {
                Ok(RawVec3::Other(format!("the single number {v}")))
            }
            fn visit_u64<E>(self, v: u64) -> std::result::Result<RawVec3, E> {
                Ok(RawVec3::Other(format!("the single number {v}")))
            }
            fn visit_f64<E>(self, v: f64) -> std::result::Result<RawVec3, E> {
                Ok(RawVec3::Other(format!("the single number {v:?}")))
            }
            fn visit_str<E>(self, v: &str) -> std::result::Result<RawVec3, E> {
                let shown: String = v.chars().take(40).collect();
                Ok(RawVec3::Other(format!("the text {shown:?}")))
            }
            fn visit_unit<E>(self) -> std::result::Result<RawVec3, E> {
                Ok(RawVec3::Other("null".to_owned()))
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                map: A,
            ) -> std::result::Result<RawVec3, A::Error> {
                Ok(RawVec3::Other(Describe.visit_map(map)?.1))
            }
        }
        d.deserialize_any(Array)
    }
}

fn empty(origin: &str) -> Error {
    Error::Parse {
        origin: origin.to_owned(),
        message: "the file is empty; a grasp file sets `friction_sides` and has [[contacts]] \
                  tables with `position`, `normal`, `friction` and `max_force`"
            .to_owned(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_census_counts_contacts_and_values_outside_strings_and_comments() {
        let toml = "friction_sides = 8 # [[contacts]] { , = \n[[contacts]]\nposition = [1, 2, 3]\n\
                    name = \"{ [[contacts]] , \\\" {\"\nx = '{'\ny = '''\n{ , '''\n  [[ contacts ]]\n\
                    contacts = [{ a = 1 }, { b = 2 }]\n[[other]]\n";
        // Two headers, two inline tables; `=` ×8, `,` ×3, `[` ×2 (arrays), two `{`, three
        // headers of array tables.
        assert_eq!(
            census(toml, false),
            Census {
                contacts: 4,
                values: 8 + 3 + 2 + 2 + 3
            }
        );
        let json = r#"{"friction_sides": 8, "contacts": [{"position": [1, 2, 3], "x": "{,:["}]}"#;
        assert_eq!(
            census(json, true),
            Census {
                contacts: 1,
                values: 4 + 4 + 2 + 2
            }
        );
    }

    #[test]
    fn too_many_contacts_are_refused_before_parsing() {
        let one = "[[contacts]]\nposition = [0, 0, 0]\nnormal = [0, 0, 1]\nfriction = 0.5\nmax_force = 1\n";
        let text = format!("friction_sides = 8\n{}", one.repeat(MAX_CONTACTS + 1));
        let e = Grasp::from_toml_str(&text, "g.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("g.toml: the grasp file has 4097 contacts")
                && e.contains("nothing was parsed"),
            "{e}"
        );
        let one =
            r#"{"position": [0, 0, 0], "normal": [0, 0, 1], "friction": 0.5, "max_force": 1}"#;
        let many = vec![one; MAX_CONTACTS + 1].join(",");
        let text = format!(r#"{{"friction_sides": 8, "contacts": [{many}]}}"#);
        let e = Grasp::from_json_str(&text, "g.json")
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("g.json: the grasp file has 4097 contacts"),
            "{e}"
        );
        // A long array where a 3-vector belongs is refused by its count of elements.
        let text = format!(
            "friction_sides = 8\n{one_toml}position2 = [{}]\n",
            "0,".repeat(MAX_VALUES),
            one_toml = "[[contacts]]\n"
        );
        let e = Grasp::from_toml_str(&text, "g.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("keys, arrays and array elements"), "{e}");
    }

    #[test]
    fn long_values_are_cut_in_messages() {
        let long = "A".repeat(100_000);
        let text = format!(
            "friction_sides = 8\n[[contacts]]\nposition = [0, 0, 0]\nnormal = [0, 0, 1]\n\
             friction = \"{long}\"\nmax_force = 1\n"
        );
        let e = Grasp::from_toml_str(&text, "g.toml")
            .unwrap_err()
            .to_string();
        assert!(e.len() < 1000, "{} bytes: {}", e.len(), &e[..1000]);
        assert!(e.contains("AAAA… (100000 bytes)"), "{e}");
        let json = format!(r#"{{"friction_sides": 8, "{long}": 1}}"#);
        let e = Grasp::from_json_str(&json, "g.json")
            .unwrap_err()
            .to_string();
        assert!(e.len() < 1000 && e.contains("… (100000 bytes)"), "{e}");
        // Short messages are as the parser gave them.
        assert_eq!(cut_long("unknown field `x`"), "unknown field `x`");
    }
}
