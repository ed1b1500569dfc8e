"""Symbolic derivations (sympy only; never imported at run time).

``python -m hydrolab.derive`` writes ``hydrolab/elements/_generated.py`` from
:mod:`hydrolab.derive.line`; ``tests/test_generated.py`` regenerates it in memory and
compares (the drift test).
"""
