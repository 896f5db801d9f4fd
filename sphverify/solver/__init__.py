"""The numba channel solver (x-periodic plane Couette and Poiseuille flows).

Modules: ``lattice`` (particles, cells), ``discrete`` (the discrete Laplacian, ``Channel``),
``state`` (the particle and row solvers' state), ``stability`` (the explicit-step bound),
``scattered`` (the Laplacian on scattered particles), ``takeda_rows`` (Takeda's kappa(d) at the
lattice rows), ``result``; ``_records`` holds the named records the compiled ``_*_jit`` code takes.
The time-stepping façade ``sphverify.simulate`` resolves scenes, so it lives one layer up,
in ``sphverify.scenes.simulate``. Nothing is imported here, so that
``sphverify.scenes`` can use ``solver.lattice`` without a cycle.
"""
