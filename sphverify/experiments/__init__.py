"""Numerical experiments: measured time-step limits (``stability_map``), disordered lattices and few
neighbours (``disorder``), and the levels of ``sphverify stress`` (``stress_run``).

Import the functions from their modules, e.g.
``from sphverify.experiments.stability_map import stability_map``.
"""
