"""The compiled engine: its cache, and canaries for the CasADi behaviour it relies on."""

import math
import os
import subprocess
import sys

import casadi as ca
import pytest

import rocking as R
import rocking.generated as generated
from rocking import engine


def test_cache_key_changes_with_the_sources_and_the_casadi_version(monkeypatch):
    base = engine.library_key("engine", "kernels")
    assert engine.library_key("engine", "kernels") == base
    assert engine.library_key("engine ", "kernels") != base
    assert engine.library_key("engine", "kernels ") != base
    monkeypatch.setattr(ca, "__version__", "0.0.0")
    assert engine.library_key("engine", "kernels") != base


def test_a_fresh_cache_builds_and_gives_the_same_numbers(tmp_path):
    """A new cache directory compiles from scratch in another process; results are identical."""
    code = ("import rocking as R, json;"
            "s = R.FlexibleStructure.from_dimensionless(1, 0.15, 10, 0.05);"
            "r = R.simulate(s, R.MPWavelet(0.2, 4, 1, 0));"
            "print(json.dumps([r.theta_max, r.n_impacts]))")
    env = dict(os.environ, ROCKING_CACHE=str(tmp_path))
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    assert list((tmp_path / "engine").glob("*/engine.so"))
    s = R.FlexibleStructure.from_dimensionless(1, 0.15, 10, 0.05)
    r = R.simulate(s, R.MPWavelet(0.2, 4, 1, 0))
    assert out.stdout.strip() == f"[{r.theta_max!r}, {r.n_impacts}]"


def test_engine_layout_matches_engine_c():
    """The array layouts in engine.py mirror the enums of engine.c."""
    src = (engine.resources.files("rocking") / "engine.c").read_text()
    assert f"#define WORK {engine._WORK}" in src
    for name, index in engine.CFG.items():
        if name != "Y0" and name != "ZENO_DTAU":
            assert f"CFG_{name}" in src
    assert "CFG_ZENO_DTAU = CFG_Y0 + NQ" in src and engine.CFG["ZENO_DTAU"] == engine.CFG["Y0"] + engine.NQ
    for group, prefix in ((engine.SUM, "SUM_"), (engine.AUX, "AUX_"), (engine.ICFG, "ICFG_")):
        names = [f"{prefix}{k}" for k in sorted(group, key=group.get)]
        positions = [src.index(n + ",") if n + "," in src else src.index(n + " ") for n in names]
        assert positions == sorted(positions), prefix


# --- Canaries: if CasADi changes what these rely on, they fail first ------------

def test_canary_codegen_signature_of_sx_functions():
    """engine.c calls every kernel as f(arg, res, iw, w, mem) with at most WORK doubles of w."""
    cg = ca.CodeGenerator("k.c", {"with_header": True, "casadi_real": "double"})
    fn = generated.BUILDERS["flexible_rhs"]()
    cg.add(fn)
    code = cg.dump()
    assert "int flexible_rhs(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, " \
           "int mem)" in code
    for name in engine.KERNELS:
        f = generated.BUILDERS[name]()
        assert f.sz_w() <= engine._WORK and f.sz_iw() <= 64, name


def test_canary_if_else_does_not_leak_the_unused_branch():
    """Piecewise pulses print as if_else; a nan or inf in the branch not taken must not leak."""
    x = ca.SX.sym("x")
    f = ca.Function("f", [x], [ca.if_else(x > 0, 1 / x, 0), ca.if_else(x > 0, ca.log(x), 2.0)])
    a, b = f(0.0)
    assert float(a) == 0.0 and float(b) == 2.0


def test_canary_math_sin_on_a_casadi_symbol():
    """model.md section 9: math.sin on an SX symbol does not build sin(x); our printer emits ca.sin."""
    x = ca.SX.sym("x")
    try:
        value = math.sin(x)
    except TypeError:
        return  # refused outright: also safe
    assert not isinstance(value, ca.SX) or not math.isfinite(float(value))


def test_canary_generated_c_agrees_with_the_virtual_machine():
    """The compiled kernels and CasADi's VM give the same right-hand side (through a free rocking run)."""
    fn = generated.BUILDERS["housner_point_mass_rhs"]()
    alpha, th0 = 0.2, 0.1
    # the first step of a free rocking run from rest: theta'' = -sin(alpha - theta0) from the VM
    vm = float(fn([th0, 0.0], 1.0, [alpha], 0.0)[1])
    assert vm == pytest.approx(-math.sin(alpha - th0), rel=1e-15)
    block = R.RigidBlock.from_dimensionless(1.0, alpha)
    dt = 1e-4
    r = R.simulate(block, None, t_end=dt, t_eval=[0.0, dt], initial=(0, th0, 0, 0), rtol=1e-12)
    assert r.theta_dot[1] / dt == pytest.approx(vm, rel=1e-4)
