"""Other SPH codes behind the operator protocol (``operator(case) -> L``), beside the verification layer.

- :mod:`sphverify.adapters.pysph`: PySPH 1.0b2 equation groups evaluated by PySPH's own
  ``SPHEvaluator`` (optional extra: ``pip install -e ".[pysph]"``; imported lazily).
"""
