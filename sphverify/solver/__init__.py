"""The numba channel solver (x-periodic plane Couette and Poiseuille flows).

Modules: ``simulate`` (the time-stepping façade ``sphverify.simulate``: checks, plan, run,
result), ``lattice`` (particles, cells), ``discrete`` (the discrete Laplacian, ``Channel``),
``state`` (the particle and row solvers' state), ``stability`` (the explicit-step bound),
``scattered`` (the Laplacian on scattered particles), ``takeda_rows`` (Takeda's kappa(d) at the
lattice rows), ``result``; ``_records`` holds the named records the compiled ``_*_jit`` code
takes. The solver sits above ``scenes``: it resolves a scene and reads its exact solutions.
Nothing is imported here, so that importing one module does not compile the others.
"""
