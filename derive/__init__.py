"""derive: the equations of motion of the rocking models, from their Lagrangians (SymPy).

``derive.model.build()`` returns every derived piece; ``rocking derive`` writes
them into generated/ as CasADi functions. Nothing here integrates numerically.
"""
