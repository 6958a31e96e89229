"""The compiled backend (private): what the science modules call, never users.

- :mod:`~rocking._engine.layout`: the one definition of the engine's array layouts and codes,
  from which the C interface is generated;
- :mod:`~rocking._engine.encoder`: structures, excitations and options into those arrays;
- :mod:`~rocking._engine.build`: the model tables written as C, compiled with ``engine.c`` (the
  integrator only) into a cached shared library, and called through ctypes.
"""
