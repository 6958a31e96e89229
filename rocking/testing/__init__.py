"""What the tests and benchmarks check the engine against (not used by the engine itself).

:mod:`~rocking.testing.reference` is the independent, slow oracle: each model's equations of
motion written out by hand and integrated with SciPy's ``solve_ivp`` and events.
"""
