"""Problem sizes at which hydrolab changes method, in one place so that every module that
chooses between a dense and a sparse path decides alike.

``DENSE_UP_TO`` (unknowns of the matrix at hand): up to it dense LAPACK beats the sparse
path, both for a linear solve (a dense LU, ~0.2 ms with its set-up, against a sparse one,
~1.5 ms, at 200 unknowns) and for the well-posedness eigenvalue of
:mod:`hydrolab.problem.wellposed` (a dense generalized ``eigh`` against shift-free Lanczos:
measured on a Q4 plate under the printed convention, one BLAS thread, 24 against 43 ms at
196 concentration dofs and 49 against 29 ms at 225, 753 against 202 ms at 841).
"""
from __future__ import annotations

DENSE_UP_TO = 200
# stored entries of the step matrix; below it qdldl is ahead (its ordering is cheaper on small
# patterns), from it PARDISO (its supernodal solves are faster).  Entries, not unknowns: a Q9
# system has 45 an unknown, a Q4 one 26.  Measured end to end on rollers plates, both cores:
# Q4, 101 BE steps, qdldl ahead at 3·10³ unknowns (8·10⁴ entries: 90-93 against 100 ms), even
# at 5·10³ (1.3·10⁵), PARDISO ahead at 7·10³ (1.9·10⁵: 145-194 against 240-306 ms) and 10⁴;
# Q9, 100 BDF2 steps, qdldl ahead on 12 × 12 cells (8.5·10⁴ entries: 30-33 against 36 ms),
# PARDISO on 16 × 16 (1.5·10⁵: 48-50 against 52-54 ms)
PARDISO_FROM = 120_000
# Chebyshev iterations on a nearby step size's factor beyond which a step size is factored
# itself (hydrolab.solve.nearby); 0: every step size factored
NEARBY_ITERATIONS = 12
# pattern entries up to which a sparsity plan keeps its blocks' index maps (the four blocks'
# slots in the pattern and their column indices, int32: 8 bytes an entry, 0.5 MiB at most)
# instead of making them at each use (11-15 µs each on a 1D mesh, where a run
# makes nine; at 10⁶ unknowns, kept, they would be 0.1 GB beside the factor)
KEEP_MAPS_UP_TO = 1 << 16

__all__ = ["DENSE_UP_TO", "KEEP_MAPS_UP_TO", "NEARBY_ITERATIONS", "PARDISO_FROM"]
