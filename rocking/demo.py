"""The main job on built-in defaults (``rocking demo``).

Checks that generated/ matches the derivation, then evaluates the generated
equations for the paper's structure (p = 1 rad/s, alpha = 0.15, omega_n = 10
rad/s, zeta = 0.05).
"""

import math
from pathlib import Path

import numpy as np

import rocking.generated as generated


def run(out_dir=Path("rocking-demo")):
    from rocking.derive import codegen

    gen_dir = Path(generated.__file__).parent
    stale = codegen.stale_files(gen_dir)
    if stale:
        print("generated/ is stale: " + ", ".join(stale) + " (run `rocking derive`)")
        return 1
    print(f"derivation check: generated/ matches derive/ ({len(generated.BUILDERS)} functions)")
    alpha, omega_over_p, zeta = 0.15, 10.0, 0.05
    params = [alpha, omega_over_p, zeta]
    guards = generated.BUILDERS["flexible_uplift_guards"]()
    threshold = 1 / (1 + (1 / omega_over_p) ** 2 / math.cos(alpha))
    print(f"paper structure: alpha = {alpha} rad, omega_n/p = {omega_over_p}, zeta = {zeta}")
    print(f"  uplift under a slow ground acceleration at |ug''|/(g tan alpha) = {threshold:.4f}")
    print(f"  reactions/g at rest: {np.asarray(guards([0, 0], params)).ravel().round(4)}")
    rhs = generated.BUILDERS["flexible_rhs"]()
    xdot = np.asarray(rhs([0.0, 0.05, 0.0, 0.0], 1.0, params, 0.0)).ravel()
    print(f"  rocking on the right corner at theta = 0.05 rad from rest: d2theta/dtau2 = {xdot[3]:.4f}")
    rigid = generated.BUILDERS["flexible_impact_rigid"]()
    xp = np.asarray(rigid([0.0, 0.0, 0.0, -0.5], 1.0, params, 0.0)).ravel()
    print(f"  rigid impact from rest in u: theta'+/theta'- = {xp[3] / -0.5:.6f} "
          f"(cos 2 alpha = {math.cos(2 * alpha):.6f})")
    return 0
