//! The online methods by name: [`MethodKind`], which every method's errors name.

use alloc::borrow::ToOwned;
use alloc::string::String;
use core::fmt;
use core::str::FromStr;

/// The online methods, by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum MethodKind {
    /// The exact walk over simplicial bases (the default).
    Walk,
    /// Section IV-B and eq. 11 as published.
    Paper,
    /// `max_l w·u_l` over every vertex (eq. 17) and eq. 11.
    AllVertices,
    /// A linear program per instant.
    Simplex,
}

impl MethodKind {
    /// Every method, in the order of Table I plus the exact walk.
    pub const ALL: [MethodKind; 4] = [
        MethodKind::Simplex,
        MethodKind::AllVertices,
        MethodKind::Paper,
        MethodKind::Walk,
    ];

    /// The method's name: `walk`, `paper`, `all-vertices`, `simplex`.
    pub fn name(self) -> &'static str {
        match self {
            MethodKind::Walk => "walk",
            MethodKind::Paper => "paper",
            MethodKind::AllVertices => "all-vertices",
            MethodKind::Simplex => "simplex",
        }
    }
}

impl fmt::Display for MethodKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The names of the methods, as [`MethodKind::name`] gives them, in the order a refusal
/// lists them.
const NAMES: [&str; 4] = ["walk", "paper", "all-vertices", "simplex"];

/// A method name that is not known: an argument's word, not an error of the library's
/// computations (the command line reports it as a usage error).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown method `{name}`: choose one of {}", Choices(self.choices))]
#[non_exhaustive]
pub struct UnknownMethod {
    /// The name given.
    pub name: String,
    /// The names that are valid: `walk`, `paper`, `all-vertices`, `simplex`.
    pub choices: &'static [&'static str],
}

/// A list of names, comma-separated.
struct Choices(&'static [&'static str]);

impl fmt::Display for Choices {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, name) in self.0.iter().enumerate() {
            if i > 0 {
                f.write_str(", ")?;
            }
            f.write_str(name)?;
        }
        Ok(())
    }
}

impl FromStr for MethodKind {
    type Err = UnknownMethod;
    fn from_str(s: &str) -> Result<Self, UnknownMethod> {
        MethodKind::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| UnknownMethod {
                name: s.to_owned(),
                choices: &NAMES,
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use alloc::string::ToString;

    /// Every name parses to its method, and a refusal names the word and every method.
    #[test]
    fn names_parse_and_a_refusal_lists_them() {
        for kind in MethodKind::ALL {
            assert_eq!(kind.name().parse::<MethodKind>(), Ok(kind));
            assert!(NAMES.contains(&kind.name()));
        }
        assert_eq!(NAMES.len(), MethodKind::ALL.len());
        let e = "fastest".parse::<MethodKind>().unwrap_err();
        assert_eq!(e.name, "fastest");
        assert_eq!(
            e.to_string(),
            "unknown method `fastest`: choose one of walk, paper, all-vertices, simplex"
        );
    }
}
