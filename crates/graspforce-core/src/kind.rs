//! The online methods by name: [`MethodKind`], which every method's errors name.

use crate::error::{Error, Result};
use alloc::borrow::ToOwned;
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

impl FromStr for MethodKind {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        MethodKind::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| Error::UnknownMethod(s.to_owned()))
    }
}
