//! The sparsity pattern of the coupled velocity-pressure matrix, in compressed sparse columns.
//!
//! Unknowns are interleaved per cell, `(u_x, u_y, p)` of cell `c` at `3c, 3c + 1, 3c + 2`, and
//! every pair of linked cells owns a dense 3x3 block. Column `3c + j` lists the rows of the
//! blocks of the cells in `neighbours(c)` (sorted, `c` included), so the position of entry
//! `(3r + i, 3c + j)` is `col_ptr[3c + j] + 3 pos(r, c) + i`.

use std::ops::Deref;
use std::sync::Arc;

use super::links::Links;

/// The block pattern and the value positions of each link.
///
/// The structure (which blocks exist) is shared: within a [`window`](super::window) of rotor
/// angles every pose has the same one, and only the links' positions in it are per pose.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BlockPattern {
    structure: Arc<BlockStructure>,
    /// For each link: position of `n` in `p`'s list and of `p` in `n`'s list.
    link_pos: Vec<[usize; 2]>,
}

/// Which 3x3 blocks a [`BlockPattern`] holds.
#[derive(Debug, PartialEq, Eq)]
pub struct BlockStructure {
    /// Column pointers (length `3 n + 1`).
    pub col_ptr: Vec<usize>,
    /// Row indices, sorted within each column.
    pub row_idx: Vec<usize>,
    /// Start of cell `c`'s block list in `nb`.
    nb_offsets: Vec<usize>,
    /// Sorted neighbour lists (each including the cell itself).
    nb: Vec<usize>,
    /// Position of the diagonal block of each cell in its own list.
    diag: Vec<usize>,
    /// For each entry `c` of cell `r`'s list (`nb[nb_offsets[r] + k]`), the position of `r` in
    /// `c`'s list: row access to the column-stored blocks.
    transposed: Vec<usize>,
}

impl Deref for BlockPattern {
    type Target = BlockStructure;

    fn deref(&self) -> &BlockStructure {
        &self.structure
    }
}

impl BlockStructure {
    /// Position of block row cell `r` in column cell `c`'s list.
    fn pos(&self, r: usize, c: usize) -> Option<usize> {
        self.nb[self.nb_offsets[c]..self.nb_offsets[c + 1]]
            .binary_search(&r)
            .ok()
    }
}

impl BlockPattern {
    /// The pattern of `links` in the structure of `other`, or `None` when a link's blocks are
    /// missing from it.
    pub fn in_structure_of(other: &BlockPattern, links: &Links) -> Option<Self> {
        Self::place(Arc::clone(&other.structure), links)
    }

    /// `links` placed in `structure`, or `None` when a link's blocks are missing from it.
    fn place(structure: Arc<BlockStructure>, links: &Links) -> Option<Self> {
        let link_pos = links
            .links
            .iter()
            .map(|l| Some([structure.pos(l.n, l.p)?, structure.pos(l.p, l.n)?]))
            .collect::<Option<Vec<_>>>()?;
        Some(Self {
            structure,
            link_pos,
        })
    }

    /// The pattern of `links`.
    pub fn new(links: &Links) -> Self {
        Self::with_extra_blocks(links, &[])
    }

    /// The pattern of `links` plus blocks coupling each cell pair of `extra` (both ways), which
    /// no link writes: a pattern that serves several poses (see [`window`](super::window)).
    pub fn with_extra_blocks(links: &Links, extra: &[[usize; 2]]) -> Self {
        let n = links.n_cells();
        let mut extra_of: Vec<[usize; 2]> =
            extra.iter().flat_map(|&[a, b]| [[a, b], [b, a]]).collect();
        extra_of.sort_unstable();
        let mut next_extra = 0;
        let mut nb_offsets = vec![0usize; n + 1];
        let mut nb = Vec::with_capacity(n + 2 * links.links.len());
        let mut diag = vec![0usize; n];
        let mut scratch = Vec::new();
        for c in 0..n {
            scratch.clear();
            scratch.push(c);
            for &l in links.links_of(c) {
                let link = &links.links[l];
                scratch.push(if link.p == c { link.n } else { link.p });
            }
            while next_extra < extra_of.len() && extra_of[next_extra][0] == c {
                scratch.push(extra_of[next_extra][1]);
                next_extra += 1;
            }
            scratch.sort_unstable();
            scratch.dedup();
            diag[c] = scratch.binary_search(&c).unwrap();
            nb.extend_from_slice(&scratch);
            nb_offsets[c + 1] = nb.len();
        }
        let mut transposed = Vec::with_capacity(nb.len());
        for r in 0..n {
            for &c in &nb[nb_offsets[r]..nb_offsets[r + 1]] {
                let k = nb[nb_offsets[c]..nb_offsets[c + 1]].binary_search(&r);
                transposed.push(k.expect("the block lists are symmetric"));
            }
        }
        let mut col_ptr = Vec::with_capacity(3 * n + 1);
        col_ptr.push(0);
        let mut row_idx = Vec::with_capacity(9 * nb.len());
        for c in 0..n {
            let list = &nb[nb_offsets[c]..nb_offsets[c + 1]];
            for _j in 0..3 {
                for &r in list {
                    row_idx.extend_from_slice(&[3 * r, 3 * r + 1, 3 * r + 2]);
                }
                col_ptr.push(row_idx.len());
            }
        }
        let structure = Arc::new(BlockStructure {
            col_ptr,
            row_idx,
            nb_offsets,
            nb,
            diag,
            transposed,
        });
        Self::place(structure, links).expect("linked cells are block neighbours")
    }

    /// For each block `(k, c)` of cell `r`'s list (`c = blocks_of(r)[k]`), the position of `r`
    /// in `c`'s list, so that row `3 r + i` holds the entries at `at(c, transposed_of(r)[k], i, j)`.
    pub fn transposed_of(&self, r: usize) -> &[usize] {
        &self.transposed[self.nb_offsets[r]..self.nb_offsets[r + 1]]
    }

    /// Number of stored values.
    pub fn nnz(&self) -> usize {
        self.row_idx.len()
    }

    /// Value position of the entry at row `3 r + i`, column `3 c + j`, where `r` is the
    /// `k`-th block of column cell `c`.
    #[inline]
    pub fn at(&self, c: usize, k: usize, i: usize, j: usize) -> usize {
        self.col_ptr[3 * c + j] + 3 * k + i
    }

    /// Position of the diagonal block of cell `c` in its list.
    #[inline]
    pub fn diag(&self, c: usize) -> usize {
        self.diag[c]
    }

    /// Positions of a link's off-diagonal blocks: `[n in p's list, p in n's list]`.
    #[inline]
    pub fn link(&self, l: usize) -> [usize; 2] {
        self.link_pos[l]
    }

    /// Whether `other` has the same sparsity structure (so a symbolic factorisation carries over).
    pub fn same_structure(&self, other: &BlockPattern) -> bool {
        Arc::ptr_eq(&self.structure, &other.structure)
            || (self.col_ptr == other.col_ptr && self.row_idx == other.row_idx)
    }

    /// The block list of column cell `c`.
    pub fn blocks_of(&self, c: usize) -> &[usize] {
        &self.nb[self.nb_offsets[c]..self.nb_offsets[c + 1]]
    }
}
