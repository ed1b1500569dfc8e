"""Biot's surface instability of a gel swelling on a rigid base, at rung 2, derived with sympy.

A layer on a rigid base in a bath c_b swells in its thickness only (plane strain, reference
coordinates X along the base, Y normal to it): F0 = diag(1, λ, 1) with λ the root of the 1D
free-swelling balance σ_YY = 0.  In the drained state the bath fixes the true concentration
(the chemical potential depends on c alone), so c = c_b everywhere and perturbations of the
displacement leave it: the gel is then a hyperelastic solid of energy

    W_eff(F) = W(F) + χ RT c_b J,     W the neo-Hookean energy of :mod:`.finite`,

whose first Piola stress is rung 2's P_el + χRTc_b cof F (∂J/∂F = cof F).  Incremental
equilibrium about F0, Div(A : Grad δu) = 0 with A = ∂²W_eff/∂F∂F (Biot, *Mechanics of
Incremental Deformations*, 1965, ch. 6; Ogden, *Non-Linear Elastic Deformations*, §6.2), admits
the surface mode δu_k = U_k e^{ikX} e^{kqY} in the half-space Y < 0 where

    M(q) U = 0,   M_ik = Σ_JL A_iJkL d_J d_L,   d = (i, q),

a biquadratic det M(q) = 0 in q (F0 diagonal: the odd terms cancel); the two roots with
Re q > 0 decay with depth.  The surface Y = 0 is free of incremental traction,
T_i = Σ_kL A_i2kL d_L U_k = 0, so the mode exists where det[T(U¹), T(U²)] = 0.  A half-space has no
length, so that condition fixes a critical stretch λ_c for every wavelength: beyond it the
swollen surface buckles (Biot's surface instability; for an incompressible neo-Hookean solid under
lateral compression it is the stretch ratio 0.544 of the compressed direction to the free one).
The linear theory has a constant A: no state makes it singular, which is why it cannot show this.
"""
from __future__ import annotations

import numpy as np
import sympy as sp

f11, f12, f21, f22 = sp.symbols("F11 F12 F21 F22", real=True)
lam_s, mu_s = sp.symbols("lam mu", positive=True)       # Lamé's constants (Pa)
p_s = sp.Symbol("p", real=True)                         # χ RT c_b (Pa)
stretch = sp.Symbol("lambda_s", positive=True)          # the swelling stretch λ
F = (f11, f12, f21, f22)


def energy() -> sp.Expr:
    """W_eff(F) in plane strain (F33 = 1), J/m³ of reference volume."""
    j = f11 * f22 - f12 * f21
    return (mu_s / 2 * (f11**2 + f12**2 + f21**2 + f22**2 + 1 - 3) - mu_s * sp.log(j)
            + lam_s / 2 * sp.log(j) ** 2 + p_s * j)


def swollen_state() -> dict:
    """F0 = diag(1, λ, 1) as a substitution."""
    return {f11: 1, f12: 0, f21: 0, f22: stretch}


def balance() -> sp.Expr:
    """P_YY(F0) = 0 solved for χRTc_b: the bath that swells the layer to λ (Pa)."""
    p_yy = sp.diff(energy(), f22).subs(swollen_state())
    return sp.solve(sp.Eq(p_yy, 0), p_s)[0]


def moduli() -> dict:
    """A_iJkL at F0 with χRTc_b from :func:`balance`, keys (i, J, k, L) in 0, 1, as functions of
    λ, Λ, μ."""
    w, state = energy(), swollen_state()
    pb = balance()
    out = {}
    for a, fa in enumerate(F):
        for b, fb in enumerate(F):
            out[divmod(a, 2) + divmod(b, 2)] = sp.simplify(sp.diff(w, fa, fb).subs(state).subs(p_s, pb))
    return out


def characteristic() -> tuple[sp.Matrix, sp.Expr]:
    """M(q) (2 × 2) and det M(q), a polynomial in q² of degree two."""
    a, q = moduli(), sp.Symbol("q")
    d = (sp.I, q)
    m = sp.Matrix(2, 2, lambda i, k: sum(a[i, J, k, L] * d[J] * d[L] for J in range(2) for L in range(2)))
    return m, sp.expand(m.det())


def surface_condition(values: dict):
    """The function λ -> det[T(U¹), T(U²)] / (its scale) for the constants ``values``
    ({lam: Λ, mu: μ}); real for real λ up to round-off (its imaginary part is returned for
    checking): zero at the critical stretch."""
    a = {k: sp.lambdify(stretch, v.subs(values)) for k, v in moduli().items()}

    def condition(s: float) -> complex:
        A = {k: complex(f(s)) for k, f in a.items()}
        m = lambda q: np.array([[sum(A[i, J, k, L] * (1j, q)[J] * (1j, q)[L] for J in range(2) for L in range(2))
                                 for k in range(2)] for i in range(2)])
        c4, c0 = A[0, 1, 0, 1] * A[1, 1, 1, 1], A[0, 0, 0, 0] * A[1, 0, 1, 0]
        c2 = -(A[0, 0, 0, 0] * A[1, 1, 1, 1] + A[0, 1, 0, 1] * A[1, 0, 1, 0]) + \
            (A[0, 0, 1, 1] + A[0, 1, 1, 0]) * (A[1, 1, 0, 0] + A[1, 0, 0, 1])
        roots = np.sqrt(np.roots([c4, c2, c0]).astype(complex))
        roots = np.where(roots.real < 0, -roots, roots)              # decaying as Y → −∞
        modes = []
        for q in roots:
            mq = m(q)
            u = np.array([-mq[0, 1], mq[0, 0]]) if abs(mq[0, 0]) + abs(mq[0, 1]) > abs(mq[1, 0]) + abs(mq[1, 1]) \
                else np.array([-mq[1, 1], mq[1, 0]])
            u = u / np.linalg.norm(u)
            modes.append([sum(A[i, 1, k, L] * (1j, q)[L] * u[k] for k in range(2) for L in range(2)) for i in range(2)])
        scale = max(abs(v) for v in A.values())
        return complex(np.linalg.det(np.array(modes).T)) / scale**2

    return condition
