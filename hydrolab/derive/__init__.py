"""Symbolic derivations (sympy only; never imported at run time).

``python -m hydrolab.derive`` (``make derive``) writes the generated modules: the shape
functions of every element (``hydrolab/fem/elements/generated_line.py`` and
``generated_plane.py``, from :mod:`.line` and :mod:`.plane`), the manufactured solutions
(``hydrolab/verify/generated_mms.py``, ``generated_mms_line.py``, ``generated_mms_axi.py`` and
rung 2's ``generated_mms_finite.py``, from :mod:`.manufactured_finite`), rung 1's ion content
and rung 2's 1D laws (``hydrolab/model/generated_content.py``, from :mod:`.ladder`) and rung
2's laws in 2D (``hydrolab/model/generated_finite.py``, from :mod:`.finite`).
:mod:`.surface` (Biot's surface instability) is read by the tests and notebooks only.  Each element's
reference nodes and edges are read from its own file.  ``tests/test_generated.py``
regenerates them in memory and compares (the drift test).
"""
