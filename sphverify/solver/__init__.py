"""The numba channel solver (x-periodic plane Couette and Poiseuille flows).

Modules: ``simulate`` (the time-stepping façade ``sphverify.simulate``: checks, plan, run,
result), ``lattice`` (particles, cells), ``discrete`` (the discrete Laplacian), ``state``
(the particle and row states), ``stability`` (the explicit-step bound), ``result``. The
solver sits above ``scenes``: it resolves a scene and reads its exact solutions. Nothing is
imported here, so that importing one module does not compile the others.
"""
