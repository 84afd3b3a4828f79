//! Compressed sparse rows: one contiguous array of items and the offsets of each row.
use alloc::vec::Vec;

/// Rows of `u32` items stored contiguously (adjacency lists, incidence sets).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Csr {
    offsets: Vec<u32>,
    items: Vec<u32>,
}

impl Csr {
    /// An empty table with capacity for `rows` rows and `items` items.
    pub fn with_capacity(rows: usize, items: usize) -> Csr {
        let mut offsets = Vec::with_capacity(rows + 1);
        offsets.push(0);
        Csr {
            offsets,
            items: Vec::with_capacity(items),
        }
    }

    /// Builds from offsets (`rows + 1` entries, starting at 0, non-decreasing) and items.
    pub fn from_parts(offsets: Vec<u32>, items: Vec<u32>) -> Option<Csr> {
        let ok = offsets.first() == Some(&0)
            && offsets.windows(2).all(|w| w[0] <= w[1])
            && offsets.last().map(|&l| l as usize) == Some(items.len());
        ok.then_some(Csr { offsets, items })
    }

    /// Makes room for `rows` more rows of `items` items in all, or fails with the bytes
    /// asked for.
    pub fn try_reserve(&mut self, rows: usize, items: usize) -> Result<(), usize> {
        crate::fallible::try_grow(&mut self.offsets, rows)?;
        crate::fallible::try_grow(&mut self.items, items)
    }

    /// Appends a row.
    pub fn push_row(&mut self, row: &[u32]) {
        if self.offsets.is_empty() {
            self.offsets.push(0);
        }
        self.items.extend_from_slice(row);
        self.offsets.push(self.items.len() as u32);
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.offsets.len().saturating_sub(1)
    }

    /// Row `i`.
    #[inline]
    pub fn row(&self, i: usize) -> &[u32] {
        let a = self.offsets[i] as usize;
        let b = self.offsets[i + 1] as usize;
        &self.items[a..b]
    }

    /// The offsets (`rows + 1` entries).
    pub fn offsets(&self) -> &[u32] {
        &self.offsets
    }

    /// All items, row after row.
    pub fn items(&self) -> &[u32] {
        &self.items
    }
}
