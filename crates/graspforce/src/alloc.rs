//! Fallible growth of the arrays that grow with a grasp: an allocation the system refuses
//! (an address-space limit, `ulimit -v`, or memory exhausted) is an error that names its
//! size, never an abort. The vectors' are the core's ([`graspforce_core::fallible`]).

use std::collections::HashMap;
use std::hash::{BuildHasher, Hash};

pub(crate) use graspforce_core::fallible::{try_collect, try_filled, try_grow};

/// [`try_grow`] for a hash map.
pub(crate) fn try_grow_map<K: Eq + Hash, V, S: BuildHasher>(
    m: &mut HashMap<K, V, S>,
    extra: usize,
) -> Result<(), usize> {
    if m.capacity() - m.len() >= extra {
        return Ok(());
    }
    m.try_reserve(extra).map_err(|_| {
        let want = m
            .len()
            .saturating_add(extra)
            .max(m.capacity().saturating_mul(2));
        want.saturating_mul(std::mem::size_of::<(K, V)>() + 1)
    })
}
