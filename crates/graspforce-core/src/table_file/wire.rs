//! The payload's wire types: the table's arrays as postcard encodes them, private to the
//! loader (which validates what it decodes) and to the writer.

use crate::grasp::{ConeApproximation, Contact, ContactModel};
use crate::linalg::{Mat6, Vec6};
use crate::polytope::Basis;
use crate::table::{ForceMap, Seed};
use alloc::borrow::Cow;
use alloc::vec;
use alloc::vec::Vec;
use serde::{Deserialize, Serialize};

/// The payload: the table's own types, borrowed when saving and owned when loading.
#[derive(Serialize, Deserialize)]
#[allow(missing_docs)]
pub struct TableData<'a> {
    pub friction_sides: u32,
    pub cone_approximation: ConeApproximation,
    pub contacts: Cow<'a, [WireContact]>,
    pub wrench: Cow<'a, [Vec6]>,
    pub local: Cow<'a, [[f64; 3]]>,
    pub object: Cow<'a, [[f64; 3]]>,
    pub torsion: Cow<'a, [f64]>,
    pub whitening: Mat6,
    pub internal: Cow<'a, [Vec6]>,
    pub vertices: Cow<'a, [Vec6]>,
    pub incidence: (Cow<'a, [u32]>, Cow<'a, [u32]>),
    pub adjacency: (Cow<'a, [u32]>, Cow<'a, [u32]>),
    pub facet_bases: Cow<'a, [[u32; 2]]>,
    pub unmatched: (u64, u64),
    pub bases: Cow<'a, [Basis]>,
    pub force_maps: Cow<'a, [ForceMap]>,
    pub seeds: Cow<'a, [Seed]>,
    pub offline_ns: u64,
}

/// A contact as the payload holds it: the fields of a [`Contact`], in its order (the
/// layout of the files written while `Contact` itself was encoded). The loader checks
/// each before it becomes a `Contact` (`verify`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[allow(missing_docs)]
pub struct WireContact {
    pub position: [f64; 3],
    pub normal: [f64; 3],
    pub tangent: [f64; 3],
    pub bitangent: [f64; 3],
    pub friction: f64,
    pub max_force: f64,
    pub model: ContactModel,
    pub torsional_friction: f64,
    pub friction_sides: Option<usize>,
}

impl From<&Contact> for WireContact {
    fn from(c: &Contact) -> WireContact {
        WireContact {
            position: c.position(),
            normal: c.normal(),
            tangent: c.tangent(),
            bitangent: c.bitangent(),
            friction: c.friction(),
            max_force: c.max_force(),
            model: c.model(),
            torsional_friction: c.torsional_friction(),
            friction_sides: c.friction_sides(),
        }
    }
}

/// A version 1 contact: a point contact with friction.
#[derive(Deserialize)]
pub(super) struct ContactV1 {
    position: [f64; 3],
    normal: [f64; 3],
    tangent: [f64; 3],
    bitangent: [f64; 3],
    friction: f64,
    max_force: f64,
}

/// The version 1 payload: point contacts, no torsion, force maps of three rows.
#[derive(Deserialize)]
pub(super) struct TableDataV1 {
    pub(super) friction_sides: u32,
    pub(super) contacts: Vec<ContactV1>,
    pub(super) wrench: Vec<Vec6>,
    pub(super) local: Vec<[f64; 3]>,
    pub(super) object: Vec<[f64; 3]>,
    pub(super) whitening: Mat6,
    pub(super) internal: Vec<Vec6>,
    pub(super) vertices: Vec<Vec6>,
    pub(super) incidence: (Vec<u32>, Vec<u32>),
    pub(super) adjacency: (Vec<u32>, Vec<u32>),
    pub(super) facet_bases: Vec<[u32; 2]>,
    pub(super) unmatched: (u64, u64),
    pub(super) bases: Vec<Basis>,
    pub(super) force_maps: Vec<[[f64; 6]; 3]>,
    pub(super) seeds: Vec<Seed>,
    pub(super) offline_ns: u64,
}

impl TableDataV1 {
    /// The same table in today's payload: every contact a point contact, every torsion 0.
    pub(super) fn upgrade(self) -> TableData<'static> {
        let contacts: Vec<WireContact> = self
            .contacts
            .into_iter()
            .map(|c| WireContact {
                position: c.position,
                normal: c.normal,
                tangent: c.tangent,
                bitangent: c.bitangent,
                friction: c.friction,
                max_force: c.max_force,
                model: ContactModel::Point,
                torsional_friction: 0.0,
                friction_sides: None,
            })
            .collect();
        let k = self.wrench.len();
        TableData {
            friction_sides: self.friction_sides,
            cone_approximation: ConeApproximation::Inscribed,
            contacts: Cow::Owned(contacts),
            wrench: Cow::Owned(self.wrench),
            local: Cow::Owned(self.local),
            object: Cow::Owned(self.object),
            torsion: Cow::Owned(vec![0.0; k]),
            whitening: self.whitening,
            internal: Cow::Owned(self.internal),
            vertices: Cow::Owned(self.vertices),
            incidence: (self.incidence.0.into(), self.incidence.1.into()),
            adjacency: (self.adjacency.0.into(), self.adjacency.1.into()),
            facet_bases: Cow::Owned(self.facet_bases),
            unmatched: self.unmatched,
            bases: Cow::Owned(self.bases),
            force_maps: Cow::Owned(
                self.force_maps
                    .into_iter()
                    .map(|d| [d[0], d[1], d[2], [0.0; 6]])
                    .collect(),
            ),
            seeds: Cow::Owned(self.seeds),
            offline_ns: self.offline_ns,
        }
    }
}
