"""One sparsity plan per problem for the unknowns y = [u (dim per node, interleaved), c].

Every bilinear form of the model couples the unknowns of two nodes of one cell, so every
matrix of a run (a step matrix, a Newton tangent, a block) lives on one pattern: the mesh's
node graph with a full (dim + 1) × (dim + 1) block at each pair of neighbouring nodes.  Row
``dim·i + r`` (u) and row ``n_u + i`` (c) both hold, in increasing column order, the u columns
``dim·j + s`` of i's neighbours j, then their c columns ``n_u + j``.

A block (test field × trial field: K_s is u × u, M is u × c) has the same layout on its own
rows and columns.  Element matrices are mapped once to slots of their block by arithmetic on
the node graph (no sort of the element entries); a term's values are one ``bincount`` there,
a block is its values with the block's pattern, and a step matrix a weighted sum of blocks
placed on the whole pattern by index arrays made once.

>>> plan = Plan(np.array([[0, 1], [1, 2]]), 3, 1)       # two line cells, 1D: 6 unknowns
>>> plan.nnz, plan.n_u
(28, 3)
>>> k = np.array([[[1.0, -1.0], [-1.0, 1.0]]] * 2)
>>> plan.block(plan.values("c", "c", k), "c", "c").toarray().tolist()
[[1.0, -1.0, 0.0], [-1.0, 2.0, -1.0], [0.0, -1.0, 1.0]]
"""
from __future__ import annotations

from functools import cached_property

import numpy as np
import scipy.sparse as sp

from .. import sizes
from ..errors import InputError

FIELDS = ("u", "c")


class Plan:
    """The node graph of ``cells`` (n_el, nen) of a mesh with ``n_nodes`` nodes in ``dim``
    dimensions, the whole pattern (``indptr``, ``indices``: CSR of (n, n), n = (dim + 1) ·
    n_nodes, ``nnz`` entries) and the layout of every block on it."""

    def __init__(self, cells: np.ndarray, n_nodes: int, dim: int):
        cells = np.asarray(cells)
        self.n_nodes, self.dim = int(n_nodes), int(dim)
        self.n_u = self.dim * self.n_nodes
        self.n = self.n_u + self.n_nodes
        keys = (cells[:, :, None] * self.n_nodes + cells[:, None, :]).ravel()
        self._pairs, pair_of = np.unique(keys, return_inverse=True)      # node pairs (i, j)
        self._pair_of = pair_of.reshape(cells.shape + cells.shape[1:])  # (n_el, nen, nen)
        small = np.int32 if self._pairs.size < 2**31 - 1 else np.int64   # node and pair numbers
        self._pair_of = self._pair_of.astype(small)
        self._i, self._j = (x.astype(small) for x in np.divmod(self._pairs, self.n_nodes))
        self._deg = np.bincount(self._i, minlength=self.n_nodes)
        self._first = np.concatenate([[0], np.cumsum(self._deg)])[:-1]  # node i's first pair
        self._k = (np.arange(self._pairs.size) - self._first[self._i]).astype(small)  # j among i's
        width = (self.dim + 1) * self._deg
        indptr = np.concatenate([[0], np.cumsum(np.concatenate([np.repeat(width, self.dim), width]))])
        self.nnz = int(indptr[-1])
        self.index = np.int32 if self.nnz < 2**31 - 1 else np.int64    # as scipy would store
        self.indptr = indptr.astype(self.index)
        self.nnz_u = int(self.indptr[self.n_u])          # the entries of the u rows
        self.indices = self._full_indices()
        # read-only: the matrices of the plan share these two arrays (no copy per matrix)
        self.indptr.flags.writeable = self.indices.flags.writeable = False

    def _full_indices(self) -> np.ndarray:
        """The whole pattern's column indices, (nnz,): node i's row of columns (the u
        columns dim·j + s of its neighbours j, then their c columns n_u + j) once for each
        of its dim u rows, then once for its c row (in one scatter and one gather)."""
        d, n_pairs, deg = self.dim, self._pairs.size, self._deg
        start = (d + 1) * self._first                       # node i's row of columns in ``row``
        row = np.empty((d + 1) * n_pairs, dtype=self.index)
        row[_ragged(start, d * deg, d * n_pairs)] = (d * self._j[:, None] + np.arange(d)).ravel()
        row[_ragged(start + d * deg, deg, n_pairs)] = self.n_u + self._j
        u_rows = _ragged(np.repeat(start, d), np.repeat((d + 1) * deg, d), d * row.size)
        return np.concatenate([row[u_rows], row])

    def _width(self, field: str) -> int:
        if field not in FIELDS:
            raise InputError(f"field = {field!r} is out of range: allowed one of {FIELDS}")
        return self.dim if field == "u" else 1

    # -- blocks -----------------------------------------------------------------------------
    def _slot(self, pair, test: str, trial: str, r: int, s: int) -> np.ndarray:
        """The block slot of (component r of node i, component s of node j), node pairs
        ``pair`` (i, j): row ``n_r·i + r`` of the block, offset ``n_s·k + s`` in it."""
        n_r, n_s = self._width(test), self._width(trial)
        indptr = self._block_indptr(test, trial)
        return indptr[n_r * self._i[pair] + r] + n_s * self._k[pair] + s

    def _block_layout(self, test: str, trial: str):
        """(indptr, indices) of the (test × trial) block: node i's n_r rows each hold the
        n_s columns of every neighbour j, in order (one ragged gather of the pairs' columns).
        The indices are kept (read-only) on a small plan and made at each call on a large
        one (a block is built once; kept, the four blocks' would be 0.1 GB beside the
        factor at 10⁶ unknowns)."""
        indptr = self._block_indptr(test, trial)
        return indptr, self._kept_map(("layout", test, trial), lambda: self._columns(test, trial))

    def _columns(self, test: str, trial: str) -> np.ndarray:
        n_r, n_s = self._width(test), self._width(trial)
        indptr = self._block_indptr(test, trial)
        columns = (n_s * self._j[:, None] + np.arange(n_s)).ravel()    # node by node
        first = np.repeat(n_s * self._first, n_r)                      # node i's segment
        return columns[_ragged(first, np.diff(indptr), int(indptr[-1]))].astype(self.index)

    def _kept_map(self, key: tuple, make) -> np.ndarray:
        """``make()``, kept read-only under ``key`` when the pattern has at most
        ``sizes.KEEP_MAPS_UP_TO`` entries (a small plan: its maps cost more to make than
        to keep), made at each call otherwise."""
        if self.nnz > sizes.KEEP_MAPS_UP_TO:
            return make()
        if key not in self._maps:
            out = make()
            out.flags.writeable = False
            self._maps[key] = out
        return self._maps[key]

    @cached_property
    def _maps(self) -> dict:
        return {}

    def _block_indptr(self, test: str, trial: str) -> np.ndarray:
        """The (test × trial) block's row pointers (read-only, kept)."""
        if (test, trial) not in self._indptrs:
            n_r, n_s = self._width(test), self._width(trial)
            widths = np.repeat(n_s * self._deg, n_r)                      # per block row
            indptr = np.concatenate([[0], np.cumsum(widths)]).astype(self.index)
            indptr.flags.writeable = False                                # blocks share it
            self._indptrs[test, trial] = indptr
        return self._indptrs[test, trial]

    @cached_property
    def _indptrs(self) -> dict:
        return {}

    def to_full(self, test: str, trial: str) -> np.ndarray:
        """The slot in the whole pattern of every entry of the block, (block nnz,): block row
        (i, r) is a contiguous run of full row (i, r), after its u columns if trial is c.
        Kept (read-only) on a small plan, made at each call on a large one: a few ms at 10⁵
        unknowns, against 0.1 GB kept beside the factor at 10⁶."""
        return self._kept_map(("full", test, trial), lambda: self._full_slots(test, trial))

    def _full_slots(self, test: str, trial: str) -> np.ndarray:
        n_r = self._width(test)
        nodes = np.repeat(np.arange(self.n_nodes), n_r)
        rows = (self.dim * nodes + np.tile(np.arange(n_r), self.n_nodes) if test == "u"
                else self.n_u + nodes)
        start = self.indptr[rows].astype(np.int64) + (0 if trial == "u" else self.dim * self._deg[nodes])
        indptr = self._block_indptr(test, trial)
        return _ragged(start, np.diff(indptr), int(indptr[-1])).astype(self.index)

    def slots(self, test: str, trial: str, pair_of: np.ndarray | None = None) -> np.ndarray:
        """The block slot of every entry of element matrices (n, m·n_test, m·n_trial) of a form
        whose rows are the ``test`` field ("u": dim interleaved dofs per node, "c": one) and
        columns the ``trial`` field; ``pair_of`` (n, m, m): the node pairs of other local node
        sets (facets, :meth:`facet_pairs`), the cells' by default."""
        pair = self._pair_of if pair_of is None else pair_of
        n_r, n_s = self._width(test), self._width(trial)
        n, m = pair.shape[0], pair.shape[1]
        out = np.empty((n, m, n_r, m, n_s), dtype=self.index)
        every = np.arange(self._pairs.size)
        for r in range(n_r):
            base = self._slot(every, test, trial, r, 0).astype(self.index)[pair]   # one gather
            for s in range(n_s):
                out[:, :, r, :, s] = base + s
        return out.reshape(n, m * n_r, m * n_s)

    def facet_pairs(self, facets: np.ndarray) -> np.ndarray:
        """The node pairs (n_f, nfn, nfn) of facets (n_f, nfn) whose nodes share a cell."""
        keys = facets[:, :, None] * self.n_nodes + facets[:, None, :]
        at = np.minimum(np.searchsorted(self._pairs, keys), self._pairs.size - 1)
        if not np.array_equal(self._pairs[at], keys):
            raise InputError("facets: a facet's nodes do not share a cell of the plan's mesh")
        return at

    # -- values -----------------------------------------------------------------------------
    def block_nnz(self, test: str, trial: str) -> int:
        """The entries of the (test × trial) block."""
        return int(self._block_indptr(test, trial)[-1])

    def sums(self, test: str, trial: str, stacks: list) -> list:
        """:meth:`values` of several stacks of element matrices of one block (the cells'
        slots found once)."""
        slots = self.slots(test, trial).ravel()
        return [np.bincount(slots, np.ravel(m), minlength=self.block_nnz(test, trial)) for m in stacks]

    def values(self, test: str, trial: str, matrices: np.ndarray, pair_of=None,
               keep: bool = False) -> np.ndarray:
        """Σ of element matrices (see :meth:`slots`) on the (test × trial) block, (block nnz,);
        ``keep`` keeps the cells' slots for the next call (a Newton tangent, every iteration)."""
        if pair_of is None and (test, trial) in self._kept:
            slots = self._kept[test, trial]
        else:
            slots = self.slots(test, trial, pair_of).ravel()
            if keep and pair_of is None:
                self._kept[test, trial] = slots
        return np.bincount(slots, matrices.ravel(), minlength=self.block_nnz(test, trial))

    @cached_property
    def _kept(self) -> dict:
        return {}

    def block(self, values: np.ndarray, test: str, trial: str) -> sp.csr_matrix:
        """The (test × trial) block of ``values`` (block nnz,) as CSR: K_s is ("u", "u")
        (its row pointers, and on a small plan its indices, the plan's read-only arrays: as
        for :meth:`csr`, change the pattern of a ``copy()``)."""
        indptr, indices = self._block_layout(test, trial)
        shape = (self._width(test) * self.n_nodes, self._width(trial) * self.n_nodes)
        out = sp.csr_matrix((values, indices, indptr), shape=shape)
        out.has_canonical_format = True
        return out

    def place(self, blocks: dict, rows: str | None = None) -> np.ndarray:
        """Σ over ``blocks`` {(test, trial): values} on the whole pattern, (nnz,), or on the
        rows of one field only (``rows`` "u": ``nnz_u`` entries, "c": the rest); the blocks,
        distinct keys, never share a slot."""
        lo, hi = {None: (0, self.nnz), "u": (0, self.nnz_u), "c": (self.nnz_u, self.nnz)}[rows]
        out = np.zeros(hi - lo)
        for (test, trial), values in blocks.items():
            if rows is not None and test != rows:
                raise InputError(f"block ({test}, {trial}) is not on the {rows} rows")
            out[self.to_full(test, trial) - lo] = values
        return out

    def lumped(self, values: np.ndarray) -> np.ndarray:
        """Row-sum lumping of a (c × c) block's values: each row's sum on its diagonal."""
        nodes = np.arange(self.n_nodes)
        pair = np.searchsorted(self._pairs, nodes * self.n_nodes + nodes)
        indptr = self._block_indptr("c", "c")
        out = np.zeros(values.size)
        out[self._slot(pair, "c", "c", 0, 0)] = np.add.reduceat(values, indptr[:-1])
        return out

    # -- the whole pattern ------------------------------------------------------------------
    @cached_property
    def row_of(self) -> np.ndarray:
        """The row of every slot, (nnz,)."""
        return np.repeat(np.arange(self.n, dtype=self.index), np.diff(self.indptr))

    def is_pattern_of(self, a: sp.csr_matrix) -> bool:
        """Whether CSR ``a`` stores exactly this pattern."""
        return (a.shape == (self.n, self.n) and a.nnz == self.nnz
                and np.array_equal(a.indptr, self.indptr) and np.array_equal(a.indices, self.indices))

    def csr(self, values: np.ndarray) -> sp.csr_matrix:
        """The (n, n) CSR matrix of ``values`` (nnz,) on the plan's own index arrays
        (read-only: a method that would change the pattern in place, such as
        ``eliminate_zeros``, needs a ``copy()`` first)."""
        out = sp.csr_matrix((values, self.indices, self.indptr), shape=(self.n, self.n))
        out.has_canonical_format = True
        return out

    def row_block(self, values: np.ndarray, field: str) -> sp.csr_matrix:
        """The rows of ``field`` as CSR ((n_u, n) for "u", (n_c, n) for "c") from the values
        of those rows alone (``nnz_u`` entries for "u", the rest for "c")."""
        lo, hi = (0, self.n_u) if field == "u" else (self.n_u, self.n)
        indptr, indices = self._rows_pattern(field)
        out = sp.csr_matrix((values, indices, indptr), shape=(hi - lo, self.n))
        out.has_canonical_format = True
        return out

    def row_dense(self, values: np.ndarray, field: str) -> np.ndarray:
        """The rows of ``field`` as a dense array ((n_u, n) or (n_c, n)) from the values of
        those rows (see :meth:`row_block`): for the products of a small system."""
        indptr, indices = self._rows_pattern(field)
        out = np.zeros((indptr.size - 1, self.n))
        out[np.repeat(np.arange(indptr.size - 1), np.diff(indptr)), indices] = values
        return out

    def _rows_pattern(self, field: str) -> tuple:
        """(indptr, indices) of the rows of ``field``, read-only and shared by the row blocks:
        the u rows' indices a view of the pattern's, the c rows' one copy (scipy copies a
        view of under half its array at every matrix: three c row blocks, three copies)."""
        if field not in self._rows:
            lo, hi = (0, self.n_u) if field == "u" else (self.n_u, self.n)
            a, b = self.indptr[lo], self.indptr[hi]
            indptr = self.indptr[lo:hi + 1] - a
            indices = self.indices[a:b] if 2 * (b - a) >= self.nnz else self.indices[a:b].copy()
            indptr.flags.writeable = indices.flags.writeable = False
            self._rows[field] = (indptr, indices)
        return self._rows[field]

    @cached_property
    def _rows(self) -> dict:
        return {}


def _ragged(starts: np.ndarray, widths: np.ndarray, total: int) -> np.ndarray:
    """Concatenated runs ``starts[k] + arange(widths[k])``, (total,) = Σ widths."""
    begin = np.concatenate([[0], np.cumsum(widths)[:-1]])
    return np.arange(total) + np.repeat(starts - begin, widths)


__all__ = ["FIELDS", "Plan"]
