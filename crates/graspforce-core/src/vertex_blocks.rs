//! The vertices of the polar polytope laid out for eq. 17, `p(w) = max_l w·u_l`: blocks of
//! eight vertices stored coordinate by coordinate, so that eight inner products are six
//! vector multiply-adds and the running maximum is kept per lane.

use crate::linalg::Vec6;
use alloc::vec::Vec;

const LANES: usize = 8;

/// Eight vertices, coordinate-major: `c[i][lane]` is coordinate `i` of vertex `8 b + lane`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C, align(64))]
struct Block {
    c: [[f64; LANES]; 6],
}

/// All vertices, in blocks (the last block padded with copies of the last vertex).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct VertexBlocks {
    blocks: Vec<Block>,
    len: usize,
}

impl VertexBlocks {
    /// Lays out `vertices` (at least one).
    pub fn new(vertices: &[Vec6]) -> VertexBlocks {
        let last = vertices.last().copied().unwrap_or([0.0; 6]);
        let blocks = vertices
            .chunks(LANES)
            .map(|chunk| {
                let mut b = Block {
                    c: [[0.0; LANES]; 6],
                };
                for lane in 0..LANES {
                    let u = chunk.get(lane).unwrap_or(&last);
                    for (i, &x) in u.iter().enumerate() {
                        b.c[i][lane] = x;
                    }
                }
                b
            })
            .collect();
        VertexBlocks {
            blocks,
            len: vertices.len(),
        }
    }

    /// Memory held, in bytes.
    pub fn heap_bytes(&self) -> usize {
        self.blocks.capacity() * core::mem::size_of::<Block>()
    }

    /// `(l, w·u_l)` with the largest `w·u_l` (the lowest such `l` within each lane).
    #[inline]
    pub fn best(&self, w: &Vec6) -> (u32, f64) {
        let mut best = [f64::NEG_INFINITY; LANES];
        let mut at = [0u32; LANES];
        for (bi, b) in self.blocks.iter().enumerate() {
            let mut d = [0.0; LANES];
            for (&wi, ci) in w.iter().zip(&b.c) {
                for (dl, &x) in d.iter_mut().zip(ci) {
                    *dl += wi * x;
                }
            }
            for lane in 0..LANES {
                let better = d[lane] > best[lane];
                best[lane] = if better { d[lane] } else { best[lane] };
                at[lane] = if better { bi as u32 } else { at[lane] };
            }
        }
        let mut out = (0u32, f64::NEG_INFINITY);
        for lane in 0..LANES {
            let l = (at[lane] as usize * LANES + lane).min(self.len - 1) as u32;
            if best[lane] > out.1 || (best[lane] == out.1 && l < out.0) {
                out = (l, best[lane]);
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use alloc::vec::Vec;

    #[test]
    fn blocked_maximum_equals_the_plain_scan() {
        let vertices: Vec<Vec6> = (0..37)
            .map(|i| {
                let x = i as f64;
                [
                    x.sin(),
                    (1.7 * x).cos(),
                    (0.3 * x).sin(),
                    x.cos(),
                    (2.9 * x).sin(),
                    0.1,
                ]
            })
            .collect();
        let blocks = VertexBlocks::new(&vertices);
        for k in 0..50 {
            let y = k as f64 * 0.37;
            let w = [y.cos(), y.sin(), (2.0 * y).cos(), 0.5, -(y.sin()), 1.0];
            let (l, v) = blocks.best(&w);
            let dots: Vec<f64> = vertices
                .iter()
                .map(|u| u.iter().zip(&w).map(|(a, b)| a * b).sum())
                .collect();
            let max = dots.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            assert!((v - max).abs() < 1e-12);
            assert!((dots[l as usize] - max).abs() < 1e-12);
        }
    }
}
