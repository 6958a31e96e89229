"""The main job on built-in defaults (``rocking demo``).

Checks that generated/ matches the derivation, then simulates the paper's
structure (Sect. 3.1.1: p = 1 rad/s, alpha = 0.15 rad, omega_n = 10 rad/s,
zeta = 0.05) under an M&P wavelet (omega/p = 4, A p/(g tan alpha) = 0.9,
gamma = 1, phi = 0), prints the summary and writes the Fig. 2 style history.
"""

import math
import time
from pathlib import Path

import rocking.generated as generated


def run(out_dir=Path("rocking-demo")):
    from rocking import FlexibleStructure, MPWavelet, simulate
    from rocking.derive import codegen

    gen_dir = Path(generated.__file__).parent
    stale = codegen.stale_files(gen_dir)
    if stale:
        print("generated/ is stale: " + ", ".join(stale) + " (run `rocking derive`)")
        return 1
    print(f"derivation check: generated/ matches derive/ ({len(generated.BUILDERS)} functions)")
    structure = FlexibleStructure.from_dimensionless(p=1.0, alpha=0.15, omega_n_over_p=10.0, zeta=0.05)
    amplitude = 0.9 * structure.g * math.tan(structure.alpha) / structure.p
    pulse = MPWavelet(A=amplitude, omega=4.0 * structure.p, gamma=1.0, phi=0.0)
    print(f"structure: H = {structure.H:.3f} m, B = {structure.B:.3f} m, omega_n = {structure.omega_n:g} rad/s, "
          f"zeta = {structure.zeta:g} (p = {structure.p:g} rad/s, alpha = {structure.alpha:g} rad)")
    print(f"excitation: M&P wavelet A = {pulse.A:.4f} m/s, omega = {pulse.omega:g} rad/s, gamma = 1, phi = 0")
    start = time.perf_counter()
    response = simulate(structure, pulse)
    elapsed = time.perf_counter() - start
    for key, value in response.summary().items():
        print(f"  {key}: {value:.6g}" if isinstance(value, float) else f"  {key}: {value}")
    print(f"  wall time: {elapsed * 1000:.1f} ms (including loading the compiled engine)")
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    figure = out_dir / "demo_history.png"
    response.plot(figure)
    print(f"figure: {figure}")
    return 0
