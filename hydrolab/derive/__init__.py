"""Symbolic derivations (sympy only; never imported at run time).

``python -m hydrolab.derive`` (``make derive``) writes the generated modules: the shape
functions of every element (``hydrolab/fem/elements/generated_line.py`` and
``generated_plane.py``, from :mod:`.line` and :mod:`.plane`) and the manufactured solutions
(``hydrolab/verify/generated_mms.py`` and ``generated_mms_line.py``) and rung 1's ion content
(``hydrolab/model/generated_content.py``, from :mod:`.ladder`); each element's
reference nodes and edges are read from its own file.  ``tests/test_generated.py``
regenerates them in memory and compares (the drift test).
"""
