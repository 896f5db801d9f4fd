"""Stress tests of numerical stability: measured time-step limits (``stability_map``), disordered lattices (``disorder``).

Import the functions from their modules, e.g.
``from sphverify.stress.stability_map import stability_map``.
"""
