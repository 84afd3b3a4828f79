//! Fallible growth of the arrays that grow with a grasp: an allocation the system refuses
//! (an address-space limit, `ulimit -v`, or memory exhausted) is an error that names its
//! size, never an abort.

use alloc::vec::Vec;

/// Makes room for `extra` more items in `v` (growing it as a push would, by doubling), or
/// fails with the bytes asked for.
pub fn try_grow<T>(v: &mut Vec<T>, extra: usize) -> Result<(), usize> {
    if v.capacity() - v.len() >= extra {
        return Ok(());
    }
    v.try_reserve(extra).map_err(|_| {
        let want = v
            .len()
            .saturating_add(extra)
            .max(v.capacity().saturating_mul(2));
        want.saturating_mul(core::mem::size_of::<T>())
    })
}

/// A vector of `n` copies of `value`, or the bytes it would take when the system refuses
/// them.
pub fn try_filled<T: Clone>(n: usize, value: T) -> Result<Vec<T>, usize> {
    let mut v = Vec::new();
    v.try_reserve_exact(n)
        .map_err(|_| n.saturating_mul(core::mem::size_of::<T>()))?;
    v.resize(n, value);
    Ok(v)
}

/// The items of `iter` (of exactly `n` items) in a vector, or the bytes it would take
/// when the system refuses them.
pub fn try_collect<T>(n: usize, iter: impl Iterator<Item = T>) -> Result<Vec<T>, usize> {
    let mut v = Vec::new();
    v.try_reserve_exact(n)
        .map_err(|_| n.saturating_mul(core::mem::size_of::<T>()))?;
    v.extend(iter);
    Ok(v)
}
