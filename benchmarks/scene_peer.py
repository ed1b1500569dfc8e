"""Mandel's problem and Cryer's sphere, as the shipped gallery scenes state them, written with
scikit-fem's public API (:class:`ScenePeer`), and in NGSolve (:class:`NgsolveScene`):
peers that solve the same discrete problem as hydrolab on the same grids.

The equations (Biot's, in hydrolab's form: the paper's Eqs. (31)-(32) with the signs
hydrolab derives, as ``hydrolab/problem/system.py`` states them): the stress
σ = λ tr(ε) I + 2μ ε + χ RT c I (χ = −1 for the "swelling" convention of both scenes; the
material constants of Table 1, which the scenes keep: E = 1.08 MPa, ν = 0.1,
D = 4.9e-10 m²/s, c0 = 159 mol/m³, RT = 8.314 · 298 J/mol), equilibrium ∇·σ = 0 and the
conservation of ions ∂t(c + c0 ∇·u) = ∇·(D ∇c).  Weakly, for all v and q,

    ∫ ε(v):C:ε(u) + χRT ∫ c ∇·v = ∫_Γ t̄·v  (+ the plate's resultant)          (31)
    ∫ q (ċ + c0 ∇·u̇) + ∫ D ∇c·∇q = 0                                          (32)

so with Q1 for u (interleaved per node) and c, K u + χRT B c = F and c0 Bᵀ u̇ + X ċ + Kc c = 0,
B = ∫ (∇·v) c.  In plane strain (Mandel) dV = dx dy per metre of thickness; on a body of
revolution (Cryer, x = r, y = z) dV = 2πr dr dz and the strains are (ε_rr, ε_zz, 2ε_rz,
ε_θθ) with the hoop strain ε_θθ = u_r / r, so that ∇·u = ∂r u_r + u_r/r + ∂z u_z.

* Mandel (the quarter 0 ≤ x ≤ a, 0 ≤ y ≤ b): u_x = 0 on x = 0, u_y = 0 on y = 0, c = 0 on
  x = a; the top y = b is a rigid frictionless plate: its nodes' u_y are one unknown (a tie:
  y = T z, the tied rows summed), on which the plate's force F (N/m, a step at t = 0+)
  is the load.
* Cryer (the quarter disc r² + z² ≤ R²): u_r = 0 on the axis, u_z = 0 on the equator,
  c = 0 on the surface, and on the surface the pressure p (Pa, a step at t = 0+):
  t̄ = −p n, F = −∫_Γ p n·v 2πr ds.

Time: both scenes start at rest (c = 0, no load at t = 0) and take the load at t = 0+
undrained: equilibrium under the load with the ion content m(y) = c0 Bᵀu + X c of every
node kept, [[K, χRT B], [c0 Bᵀ, X]] y⁺ = [F; m(y0)] (the step of any scheme as Δt → 0).
Then the scene's grid: one backward-Euler step, then variable-step BDF2 with the
coefficients of Hairer, Nørsett & Wanner (*Solving ODEs I*, §III.5), ω = Δt_n/Δt_{n−1},
a0 = (1+2ω)/(1+ω), a1 = 1+ω, a2 = ω²/(1+ω):
a0 m(y_{n+1}) + Δt Kc c_{n+1} = a1 m(y_n) − a2 m(y_{n−1}), equilibrium at t_{n+1}.

The step matrix [[K, χRT B], [a c0 Bᵀ, a X + Δt Kc]] is made symmetric by scaling its
conservation rows by χRT/(a c0) (as ``skfem_peer``).  The eliminated blocks are made once:
the free-by-free and free-by-fixed blocks of the equilibrium rows, of the capacity rows
and of the diffusion rows, condensed by T, on one sparsity pattern, so that each step's
matrix is one weighted sum of three data arrays.  The grid has a new step size every step,
so every step factors a new matrix: with SuperLU configured as its guide recommends for a
symmetric pattern (``"superlu"``) or through hydrolab's own choice of sparse solver
(``"same"``, :class:`hydrolab.solve.linsolve.Factorized`), both from ``skfem_peer``.

Quadrature: 2 × 2 Gauss points per cell (what hydrolab uses for Q4, also on a body of
revolution, where the hoop terms are not polynomials), 2 points per facet.
The mesh is an input: the nodes (n_nodes, 2) and cells (n_el, 4) of hydrolab's own mesh
(counter-clockwise Q4 cells, the order scikit-fem's MeshQuad expects); the boundaries are
found by geometry.  Histories: the concentration at the node at the origin (the scenes'
"centre" probe) and Mandel's plate displacement, at every time of the grid, the first
being the undrained state at 0+.

NGSolve: the same forms on a netgen mesh made from the same arrays; Mandel's
plate as a Lagrange multiplier rather than a tie (see :class:`NgsolveScene`); PARDISO.
"""
from __future__ import annotations

import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import scipy.sparse as sp
from skfem import (Basis, BilinearForm, ElementQuad1, ElementVector, FacetBasis, LinearForm,
                   MeshQuad, asm)
from skfem.helpers import ddot, div, dot, grad, sym_grad, trace

sys.path.insert(0, str(Path(__file__).resolve().parent))
from skfem_peer import SOLVERS, _factor, forms                      # noqa: E402

CASES = ("mandel", "cryer")
INTORDER = 3            # 2 Gauss points a direction: hydrolab's Q4 rule (degree 2; 3 on a ring)


def chemical(material) -> float:
    """χ RT (J/mol): the factor of c in the stress σ = C:ε + χ RT c I."""
    return material.chi * material.RT


def hoop(u, w):
    """The hoop strain u_r / r at the quadrature points (x = r > 0 inside the cells), 1."""
    return u[0] / w.x[0]


def ring(w):
    """2πr (m): the circumference each point of the (r, z) plane stands for."""
    return 2.0 * np.pi * w.x[0]


def plane_forms(lam: float, mu: float, D: float):
    """The forms of K (Pa), Kc (m²/s), X (m²) and B (m) in plane strain, integrals over the
    section per metre of thickness; ``lam``, ``mu`` in Pa, ``D`` in m²/s: the rollers
    plate's (``skfem_peer.forms``)."""
    return forms(lam, mu, D)


def ring_forms(lam: float, mu: float, D: float):
    """The same forms on a body of revolution (x = r, y = z): dV = 2πr dr dz (so K in N/m,
    Kc in m³/s, X in m³, B in m²) and the hoop strain u_r/r in ε and in ∇·u (Zienkiewicz &
    Taylor, *The Finite Element Method*, vol. 1, §6.3)."""
    @BilinearForm
    def elastic(u, v, w):
        e_u, e_v = sym_grad(u), sym_grad(v)
        h_u, h_v = hoop(u, w), hoop(v, w)
        volume = (trace(e_u) + h_u) * (trace(e_v) + h_v)
        return ring(w) * (lam * volume + 2 * mu * (ddot(e_u, e_v) + h_u * h_v))

    @BilinearForm
    def diffusion(c, q, w):
        return ring(w) * D * dot(grad(c), grad(q))

    @BilinearForm
    def mass(c, q, w):
        return ring(w) * c * q

    @BilinearForm
    def coupling(c, v, w):
        return ring(w) * (div(v) + hoop(v, w)) * c
    return elastic, diffusion, mass, coupling


@LinearForm
def _pressure_unit(v, w):
    """−∫ n·v 2πr ds: the load of a unit pressure (Pa) on a body of revolution, m²."""
    return -ring(w) * dot(w.n, v)


@dataclass
class Blocks:
    """One row block of the step matrix on the condensed unknowns z: ``ff`` the data
    (nnz,) on the shared free-by-free pattern, ``fd_g`` its free-by-fixed block times the
    prescribed values, (n_z,)."""

    ff: np.ndarray
    fd_g: np.ndarray


class ScenePeer:
    """Mandel's problem (``case`` "mandel") or Cryer's sphere ("cryer") on the Q4 mesh
    ``nodes`` (n_nodes, 2) m, ``cells`` (n_el, 4); ``material`` a
    :class:`hydrolab.model.Material` (its constants only: E, ν, D, c0, RT, χ); ``load`` the
    plate's force (N/m, Mandel) or the pressure (Pa, Cryer) applied at t = 0+; ``solver``
    "superlu" | "same"."""

    def __init__(self, nodes, cells, case: str, material, load: float, solver: str = "superlu"):
        if case not in CASES:
            raise ValueError(f"case = {case!r} is out of range: allowed one of {CASES}")
        if solver not in SOLVERS:
            raise ValueError(f"solver = {solver!r} is out of range: allowed one of {SOLVERS}")
        self.case, self.m, self.load, self.solver = case, material, float(load), solver
        self.mesh = MeshQuad(np.asarray(nodes, float).T.copy(), np.asarray(cells).T.copy())
        self.bu = Basis(self.mesh, ElementVector(ElementQuad1()), intorder=INTORDER)
        self.bc = self.bu.with_element(ElementQuad1())
        self.n_u, self.n_c = self.bu.N, self.bc.N
        self.size = float(np.ptp(self.mesh.p, axis=1).max())
        self.n_factorizations = 0

    # -- the mesh's named places, found by geometry ---------------------------------------
    def _nodes(self, test) -> np.ndarray:
        """Node indices (n,) where ``test`` (points (2, n) in m -> bool) holds."""
        return self.mesh.nodes_satisfying(test)

    def _near(self, a, b) -> np.ndarray:
        return np.abs(a - b) <= 1e-9 * self.size

    def _fixed(self) -> np.ndarray:
        """The prescribed dofs (sorted) of y = [u (n_u,), c (n_c,)], all held at 0."""
        x_low = self._nodes(lambda p: self._near(p[0], 0.0))
        y_low = self._nodes(lambda p: self._near(p[1], 0.0))
        drained = self._drained_nodes()
        return np.unique(np.concatenate([self.bu.nodal_dofs[0, x_low], self.bu.nodal_dofs[1, y_low],
                                         self.n_u + self.bc.nodal_dofs[0, drained]]))

    def _drained_nodes(self) -> np.ndarray:
        if self.case == "mandel":
            right = self.mesh.p[0].max()
            return self._nodes(lambda p: self._near(p[0], right))
        return self._surface_nodes()

    def _surface_nodes(self) -> np.ndarray:
        radius = np.hypot(*self.mesh.p).max()
        return self._nodes(lambda p: self._near(np.hypot(p[0], p[1]), radius))

    def _tie(self) -> np.ndarray:
        """Mandel: the u_y dofs of the top's nodes (sorted), one unknown; Cryer: none."""
        if self.case != "mandel":
            return np.zeros(0, dtype=int)
        top = self.mesh.p[1].max()
        return np.sort(self.bu.nodal_dofs[1, self._nodes(lambda p: self._near(p[1], top))])

    # -- assembly ------------------------------------------------------------------------
    def assemble(self) -> "ScenePeer":
        """Assemble K, Kc, X, B, the load, and the condensed row blocks; returns self."""
        m = self.m
        make = ring_forms if self.case == "cryer" else plane_forms
        elastic, diffusion, mass, coupling = make(m.lam, m.mu, m.D)
        K, Kc = asm(elastic, self.bu), asm(diffusion, self.bc)
        X, B = asm(mass, self.bc), asm(coupling, self.bc, self.bu)
        self._condensation()
        crt = chemical(m)
        uu, cu = sp.csr_matrix((self.n_u, self.n_u)), sp.csr_matrix((self.n_c, self.n_u))
        self.content = sp.hstack([m.c0 * B.T, X]).tocsr()            # m(y) (n_c, n_u + n_c)
        rows = [sp.bmat([[K, crt * B], [cu, None]], format="csr"),   # equilibrium
                sp.bmat([[uu, None], [crt * B.T, (crt / m.c0) * X]], format="csr"),   # capacity
                sp.bmat([[uu, None], [cu, (crt / m.c0) * Kc]], format="csr")]         # diffusion
        self.equilibrium, self.capacity, self.diffusion = self._on_one_pattern(rows)
        self.unit_load = self._unit_load()
        return self

    def _condensation(self) -> None:
        """Free dofs, the tie map T (n_free × n_z) and the z index of the plate (if any)."""
        n = self.n_u + self.n_c
        self.fixed = self._fixed()
        self.free = np.setdiff1d(np.arange(n), self.fixed)
        z_of = np.arange(self.free.size)
        tie = np.searchsorted(self.free, self._tie())
        if tie.size:
            z_of[tie] = tie[0]
        kept, column = np.unique(z_of, return_inverse=True)
        self.T = sp.csr_matrix((np.ones(self.free.size), (np.arange(self.free.size), column)),
                               shape=(self.free.size, kept.size))
        self.Tt = self.T.T.tocsr()
        self.plate_z = int(column[tie[0]]) if tie.size else None
        self.plate_dof = int(self.free[tie[0]]) if tie.size else None
        self.values = np.zeros(self.fixed.size)                      # every prescribed value is 0

    def _on_one_pattern(self, rows) -> list[Blocks]:
        """The condensed blocks Tᵀ A_ff T and Tᵀ A_fd g of each row block A, their ff data
        gathered onto the union pattern of the three (so a step matrix is a sum of data)."""
        ff = [(self.Tt @ a[self.free][:, self.free] @ self.T).tocsr() for a in rows]
        fd_g = [self.Tt @ (a[self.free][:, self.fixed] @ self.values) for a in rows]
        keys = np.unique(np.concatenate([self._keys(a) for a in ff]))
        n_z = ff[0].shape[0]
        self.shape = (n_z, n_z)
        self.indices = (keys % n_z).astype(np.int32)
        self.indptr = np.searchsorted(keys // n_z, np.arange(n_z + 1)).astype(np.int32)
        return [Blocks(self._gather(a, keys), g) for a, g in zip(ff, fd_g)]

    @staticmethod
    def _keys(a: sp.csr_matrix) -> np.ndarray:
        """row · n_columns + column of every stored entry of ``a``, (nnz,) int64."""
        a = a.tocoo()
        return a.row.astype(np.int64) * a.shape[1] + a.col

    def _gather(self, a: sp.csr_matrix, keys: np.ndarray) -> np.ndarray:
        """The data of ``a`` on the pattern ``keys`` (sorted, a superset of its own), (nnz,)."""
        out = np.zeros(keys.size)
        np.add.at(out, np.searchsorted(keys, self._keys(a)), a.tocoo().data)
        return out

    def _unit_load(self) -> np.ndarray:
        """F_s of a unit load, (n_u,): Mandel's plate force sits on the tie (added on z), so
        zeros; Cryer's unit pressure on the surface's facets."""
        f = np.zeros(self.n_u)
        if self.case == "cryer":
            surface = self._surface_nodes()
            bf = self.mesh.boundary_facets()
            on = bf[np.all(np.isin(self.mesh.facets[:, bf], surface), axis=0)]
            fb = FacetBasis(self.mesh, ElementVector(ElementQuad1()), facets=on, intorder=INTORDER)
            f = asm(_pressure_unit, fb)
        return f

    # -- steps ---------------------------------------------------------------------------
    def factor(self, a: float, dt: float):
        """The factored step matrix of capacity coefficient ``a`` and step ``dt`` (s) on z:
        equilibrium + capacity + (dt/a) diffusion (conservation rows scaled by χRT/(a c0))."""
        w = dt / a
        data = self.equilibrium.ff + self.capacity.ff + w * self.diffusion.ff
        A = sp.csr_matrix((data, self.indices, self.indptr), shape=self.shape)
        self.n_factorizations += 1
        lift = self.equilibrium.fd_g + self.capacity.fd_g + w * self.diffusion.fd_g
        return _factor(A, self.solver), lift

    def solve(self, a: float, dt: float, t1: float, content_rhs: np.ndarray) -> np.ndarray:
        """y (n_u + n_c,) at t1 (s) from the step (a, dt) with the conservation rows' right
        side ``content_rhs`` (n_c,) (mol/m per m, or mol, a combination of m(y))."""
        lu, lift = self.factor(a, dt)
        crt = chemical(self.m)
        b = np.concatenate([self.loads(t1), (crt / (a * self.m.c0)) * content_rhs])
        rhs = self.Tt @ b[self.free] - lift
        if self.plate_z is not None:
            rhs[self.plate_z] += self.load if t1 > 0 else 0.0
        y = np.empty(self.n_u + self.n_c)
        y[self.fixed] = self.values
        y[self.free] = self.T @ lu.solve(rhs)
        return y

    def loads(self, t: float) -> np.ndarray:
        """F_s (n_u,) at t (s): the step load is on for t > 0 (the plate's force on z aside)."""
        return self.unit_load * (self.load if t > 0 else 0.0)

    def initial(self) -> np.ndarray:
        """The state at t = 0: at rest, c = 0 and u = 0 (no load yet), (n_u + n_c,)."""
        return np.zeros(self.n_u + self.n_c)

    def undrained(self, y0: np.ndarray) -> np.ndarray:
        """The state at 0+: equilibrium under the load, every node's ion content kept."""
        return self.solve(1.0, 0.0, np.nextafter(0.0, 1.0), self.content @ y0)

    def run(self, times) -> dict:
        """Histories over ``times`` (nt,) s: "t", "c:centre" (mol/m³, the node at the origin)
        and, for Mandel, "plate" (m, the plate's displacement); the state at times[0] is the
        undrained one, then one backward-Euler step and BDF2 (module docstring)."""
        t = np.asarray(times, dtype=float)
        centre = int(self._nodes(lambda p: self._near(np.hypot(p[0], p[1]), 0.0))[0])
        y_prev, y = None, self.undrained(self.initial())
        out = [self._record(y, centre)]
        for k in range(1, t.size):
            dt = t[k] - t[k - 1]
            if k == 1:
                y_new = self.solve(1.0, dt, t[k], self.content @ y)
            else:
                a0, a1, a2 = coefficients(dt / (t[k - 1] - t[k - 2]))
                y_new = self.solve(a0, dt, t[k], self.content @ (a1 * y - a2 * y_prev))
            y_prev, y = y, y_new
            out.append(self._record(y, centre))
        out = np.array(out)
        hist = {"t": t, "c:centre": out[:, 0], "y": y}
        if self.plate_z is not None:
            hist["plate"] = out[:, 1]
        return hist

    def _record(self, y: np.ndarray, centre: int) -> tuple[float, float]:
        plate = y[self.plate_dof] if self.plate_dof is not None else np.nan
        return y[self.n_u + self.bc.nodal_dofs[0, centre]], plate


def coefficients(w: float) -> tuple[float, float, float]:
    """(a0, a1, a2) of variable-step BDF2 for the step ratio ω = Δt_n/Δt_{n−1} (Hairer,
    Nørsett & Wanner, §III.5)."""
    return (1 + 2 * w) / (1 + w), 1 + w, w * w / (1 + w)


def scene_inputs(sc) -> dict:
    """What the peer takes from a hydrolab :class:`~hydrolab.io.Scene` of the gallery: the
    mesh arrays (nodes (n, 2) m, cells (n_el, 4)), the material, the case, the load (N/m or
    Pa) and the time grid (nt,) s; a scene stated otherwise than the peer writes it is
    refused (:func:`check_scene`)."""
    check_scene(sc.data)
    mesh = sc.problem.mesh
    if "plate" in sc.data:
        case, load = "mandel", sc.data["plate"][0]["force"]["value"]
    else:
        case, load = "cryer", sc.data["pressure"][0]["value"]["value"]
    return {"nodes": mesh.nodes, "cells": mesh.cells, "case": case, "material": sc.problem.material,
            "load": float(load), "times": sc.times()}


#: the Dirichlet conditions (field, boundary) the peer writes, all of value 0, per geometry
HELD = {"rectangle": {("ux", "left"), ("uy", "bottom"), ("c", "right")},
        "quarter_disc": {("ux", "axis"), ("uy", "equator"), ("c", "surface")}}


def _dirichlet(data: dict) -> set | None:
    """{(field, boundary)} of the scene's Dirichlet conditions, None if any value is not 0."""
    ds = data.get("dirichlet", [])
    if any(d.get("value") != 0.0 for d in ds):
        return None
    return {(d["field"], d["boundary"]) for d in ds}


def check_scene(data: dict) -> None:
    """Refuse (ValueError) a scene the peer does not solve: other than Q4, BDF2, the undrained
    start, a zero initial concentration and one step load at t = 0+ (a plate's force on
    "top" along uy in plane strain, or a pressure on "surface" in axisymmetry)."""
    t, g = data["time"], data["geometry"]
    pressure = data.get("pressure", [{}])[0].get("value")
    load = data["plate"][0]["force"] if "plate" in data else pressure
    plane = {"rectangle": "strain", "quarter_disc": "axisymmetric"}.get(g["kind"])
    problems = [f"{k} = {v!r}" for k, v, ok in (
        ("element", g.get("element"), g.get("element") == "q4"),
        ("scheme", t.get("scheme"), t.get("scheme") == "bdf2"),
        ("jump", t.get("jump", "undrained"), t.get("jump", "undrained") == "undrained"),
        ("initial", data.get("initial"), data.get("initial", {}).get("c", 0.0) == 0.0
         and set(data.get("initial", {})) <= {"c"}),
        ("plane", data["material"].get("plane"), plane is not None
         and data["material"].get("plane") == plane),
        ("load", load, isinstance(load, dict) and load.get("kind") == "step"
         and load.get("start", 0.0) == 0.0),
        ("plate", data.get("plate"), "plate" not in data or (
            len(data["plate"]) == 1 and data["plate"][0]["boundary"] == "top"
            and data["plate"][0]["field"] == "uy"
            and data["plate"][0].get("frictionless", True))),
        ("plate and pressure", None, not {"plate", "pressure"} <= set(data)),
        ("pressure", data.get("pressure"), "pressure" not in data or (
            len(data["pressure"]) == 1 and data["pressure"][0]["boundary"] == "surface")),
        ("traction, flux, membrane", None, not ({"traction", "flux", "membrane"} & set(data))),
        ("dirichlet", data.get("dirichlet"), _dirichlet(data) == HELD.get(g["kind"])),
    ) if not ok]
    if problems:
        raise ValueError(f"scene {data.get('name')!r}: {', '.join(problems)} out of range for "
                         "the peer: allowed the gallery's Mandel and Cryer as shipped (see the "
                         "module docstring)")


class NgsolveScene:
    """Mandel's problem or Cryer's sphere of :class:`ScenePeer` written in NGSolve
    (``netgen.meshing`` for the mesh from the arrays ``nodes`` (n_nodes, 2) m and ``cells``
    (n_el, 4), counter-clockwise), Q1 for u and c (VectorH1 and H1 of order 1), the same
    symmetric scaling.  Mandel's plate is a Lagrange multiplier: its displacement w
    (NumberSpace) and λ (Pa, H1 on the top) with ∫_top μ (u_y − w) ds = 0, so u_y = w at
    every top node (the facet mass matrix is invertible), the same discrete solution as the
    tie.  Cryer's body of revolution takes the forms of :func:`ring_forms` (2πr dr dz, the
    hoop strain u_r/r: :func:`hoop` and :func:`ring` themselves, on NGSolve's coordinate
    functions) and the pressure's load −∫ p n·v 2πr ds on the surface.  The step matrix
    [equilibrium; capacity] + (Δt/a) [diffusion] is one sum of the assembled matrices'
    values; each is factored by ``Inverse(freedofs, inverse="pardiso")`` (MKL PARDISO).
    ``case``, ``material`` and ``load`` as ScenePeer's (N/m or Pa, at t = 0+)."""

    def __init__(self, nodes, cells, case: str, material, load: float):
        import ngsolve
        if case not in CASES:
            raise ValueError(f"case = {case!r} is out of range: allowed one of {CASES}")
        self.ng, self.case, self.m, self.load = ngsolve, case, material, float(load)
        self.nodes = np.asarray(nodes, float)
        self.mesh = ngsolve.Mesh(_netgen_mesh(self.nodes, np.asarray(cells), case))
        self.n_factorizations = 0

    def _spaces(self):
        """The product space: u, c (and Mandel's λ on the top and w)."""
        ng = self.ng
        if self.case == "mandel":
            V = ng.VectorH1(self.mesh, order=1, dirichletx="left", dirichlety="bottom")
            Q = ng.H1(self.mesh, order=1, dirichlet="right")
            L = ng.H1(self.mesh, order=1, definedon=self.mesh.Boundaries("top"))
            return V * Q * L * ng.NumberSpace(self.mesh), Q
        V = ng.VectorH1(self.mesh, order=1, dirichletx="axis", dirichlety="equator")
        Q = ng.H1(self.mesh, order=1, dirichlet="surface")
        return V * Q, Q

    def assemble(self) -> "NgsolveScene":
        """Spaces, the two step-matrix parts, the content form m(y) and the load; returns self."""
        ng, m, crt = self.ng, self.m, chemical(self.m)
        self.X, Q = self._spaces()
        trial, test = self.X.TnT()
        (u, c), (v, q) = trial[:2], test[:2]
        eps = lambda z: ng.Sym(ng.grad(z))
        if self.case == "cryer":
            w = _Points((ng.x, ng.y))
            weight, h_u, h_v = ring(w), hoop(u, w), hoop(v, w)
        else:
            weight, h_u, h_v = 1.0, 0.0 * u[0], 0.0 * v[0]
        vol_u, vol_v = ng.div(u) + h_u, ng.div(v) + h_v
        rest = ng.BilinearForm(self.X, symmetric=True)
        rest += weight * (m.lam * vol_u * vol_v + 2 * m.mu * (ng.InnerProduct(eps(u), eps(v))
                                                              + h_u * h_v)
                          + crt * (c * vol_v + q * vol_u) + (crt / m.c0) * c * q) * ng.dx
        diffusion = ng.BilinearForm(self.X, symmetric=True)
        diffusion += weight * (crt / m.c0) * m.D * ng.grad(c) * ng.grad(q) * ng.dx
        if self.case == "mandel":
            (lam, wp), (mu, wt) = trial[2:], test[2:]
            tie = lam * (v[1] - wt) + mu * (u[1] - wp)
            rest += tie * ng.ds("top")
            diffusion += ng.Parameter(0.0) * tie * ng.ds("top")      # the pattern of ``rest``
        content = ng.BilinearForm(self.X)
        content += weight * (crt / m.c0) * (m.c0 * vol_u + c) * q * ng.dx
        for form in (rest, diffusion, content):
            form.Assemble()
        if not _same_pattern(rest.mat, diffusion.mat):
            raise RuntimeError("the two parts of the step matrix have different patterns")
        self.A, self.content = rest.mat, content.mat
        self.rest = rest.mat.AsVector().FV().NumPy().copy()
        self.diff = diffusion.mat.AsVector().FV().NumPy().copy()
        self._dofs(Q, v, weight)
        return self

    def _dofs(self, Q, v, weight) -> None:
        """Mandel's plate dof, the centre's c dof, and the load vector (F on the plate, or
        Cryer's pressure on the surface)."""
        ng = self.ng
        centre = int(np.argmin(np.hypot(*self.nodes.T)))
        self.c_dof = self.X.Range(1).start + Q.GetDofNrs(ng.NodeId(ng.VERTEX, centre))[0]
        self.free = self.X.FreeDofs()
        self.w_dof = self.X.Range(3).start if self.case == "mandel" else None
        if self.case == "mandel":
            self.f = np.zeros(self.X.ndof)
            self.f[self.w_dof] = self.load
            return
        pressure = ng.LinearForm(self.X)
        pressure += -self.load * weight * ng.InnerProduct(ng.specialcf.normal(2), v) \
            * ng.ds("surface")
        pressure.Assemble()
        self.f = pressure.vec.FV().NumPy().copy()

    def solve(self, a: float, dt: float, content_rhs) -> np.ndarray:
        """y (X.ndof,) from the step (a, dt); ``content_rhs`` (X.ndof,) a combination of
        states whose content m(·), over a, is the conservation rows' right side."""
        self.A.AsVector().FV().NumPy()[:] = self.rest + (dt / a) * self.diff
        inverse = self.A.Inverse(self.free, inverse="pardiso")
        self.n_factorizations += 1
        y_in, rhs = self.A.CreateColVector(), self.A.CreateColVector()
        y_in.FV().NumPy()[:] = content_rhs
        rhs.data = self.content * y_in
        rhs.FV().NumPy()[:] = rhs.FV().NumPy() / a + self.f
        out = self.A.CreateColVector()
        out.data = inverse * rhs
        return out.FV().NumPy().copy()

    def run(self, times) -> dict:
        """Histories over ``times`` (nt,) s as :meth:`ScenePeer.run` ("t", "c:centre", and
        Mandel's "plate")."""
        t = np.asarray(times, dtype=float)
        y_prev, y = None, self.solve(1.0, 0.0, np.zeros(self.X.ndof))     # undrained, from rest
        out = [self._record(y)]
        for k in range(1, t.size):
            dt = t[k] - t[k - 1]
            if k == 1:
                y_new = self.solve(1.0, dt, y)
            else:
                a0, a1, a2 = coefficients(dt / (t[k - 1] - t[k - 2]))
                y_new = self.solve(a0, dt, a1 * y - a2 * y_prev)
            y_prev, y = y, y_new
            out.append(self._record(y))
        out = np.array(out)
        hist = {"t": t, "c:centre": out[:, 0], "y": y}
        if self.w_dof is not None:
            hist["plate"] = out[:, 1]
        return hist

    def _record(self, y: np.ndarray) -> tuple[float, float]:
        return y[self.c_dof], (y[self.w_dof] if self.w_dof is not None else np.nan)


@dataclass(frozen=True)
class _Points:
    """The coordinates ``x`` (r, z) where a form is evaluated: NGSolve's coordinate functions,
    standing in for scikit-fem's quadrature points so that :func:`hoop` and :func:`ring`
    serve both peers."""

    x: tuple


def _same_pattern(a, b) -> bool:
    """Whether two NGSolve sparse matrices store the same entries (CSR columns and rows)."""
    (_, ja, ia), (_, jb, ib) = a.CSR(), b.CSR()
    return all(np.array_equal(np.asarray(x), np.asarray(y)) for x, y in ((ja, jb), (ia, ib)))


def _netgen_mesh(nodes: np.ndarray, cells: np.ndarray, case: str = "mandel"):
    """A netgen mesh of the Q4 cells (n_el, 4) on ``nodes`` (n, 2) m, its boundary edges
    (those of one cell, in the cell's counter-clockwise order) named by where their
    midpoints lie: left, right, bottom, top (Mandel's rectangle) or axis (x = 0), equator
    (y = 0) and the surface, every other boundary edge (Cryer's quarter disc)."""
    import netgen.meshing as meshing
    mesh = meshing.Mesh(dim=2)
    mesh.AddPoints(np.ascontiguousarray(nodes))
    mesh.AddElements(dim=2, index=mesh.AddRegion("gel", dim=2),
                     data=np.ascontiguousarray(cells, dtype=np.int32), base=0)
    edges = np.concatenate([cells[:, [k, (k + 1) % 4]] for k in range(4)])
    _, which, count = np.unique(np.sort(edges, axis=1), axis=0, return_inverse=True,
                                return_counts=True)
    edges = edges[count[which.ravel()] == 1]
    mid, top_right = nodes[edges].mean(axis=1), nodes.max(axis=0)
    tol = 1e-9 * top_right.max()
    left, bottom = np.abs(mid[:, 0]) <= tol, np.abs(mid[:, 1]) <= tol
    if case == "cryer":
        sides = {"axis": left, "equator": bottom, "surface": ~(left | bottom)}
    else:
        sides = {"left": left, "right": np.abs(mid[:, 0] - top_right[0]) <= tol,
                 "bottom": bottom, "top": np.abs(mid[:, 1] - top_right[1]) <= tol}
    for name, on in sides.items():
        mesh.AddElements(dim=1, index=mesh.AddRegion(name, dim=1),
                         data=np.ascontiguousarray(edges[on], dtype=np.int32), base=0)
    return mesh


def run_ngsolve(inputs: dict) -> dict:
    """Mesh, assembly, the undrained start and every step of the NGSolve peer."""
    peer = NgsolveScene(inputs["nodes"], inputs["cells"], inputs["case"], inputs["material"],
                        inputs["load"]).assemble()
    hist = peer.run(inputs["times"])
    hist["n_factorizations"] = peer.n_factorizations
    return hist


def run_peer(inputs: dict, solver: str = "superlu") -> dict:
    """Mesh, assembly, the undrained start and every step of the peer (see ScenePeer.run)."""
    peer = ScenePeer(inputs["nodes"], inputs["cells"], inputs["case"], inputs["material"],
                     inputs["load"], solver).assemble()
    hist = peer.run(inputs["times"])
    hist["n_factorizations"] = peer.n_factorizations
    return hist
