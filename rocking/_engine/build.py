"""Build, cache and call the compiled event-driven integrator.

The physics comes from generated/ (CasADi SX functions derived in derive/); CasADi
writes it as C (``rocking_kernels.c``), and ``engine.c`` integrates it with
events. Both are compiled once into a shared library, cached on disk under a key
of the C sources, the CasADi version and the compiler's name, and loaded with ctypes.
A cached library is only ever used for exactly the sources it was built from, and
only if its bytes match the digest written when it was built (else it is rebuilt).
"""

import atexit
import ctypes
import hashlib
import os
import re
import shlex
import shutil
import stat
import subprocess
import sys
import tempfile
import threading
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import casadi as ca
import numpy as np

import rocking.generated as generated
from rocking.generated import models as tables

from ..caches import ENGINE_BUILD_FILES, atomic_write, cache_root, read_regular, sweep_stale_temporaries
from . import layout as L


def model_kernel_names(spec):
    """The kernels of one model table, in order [str]."""
    names = (*spec["kernels"].values(), *spec["impact"].values(), spec["contact_map"])
    return list(dict.fromkeys(name for name in names if name))


def pulse_kernel_names(excitations=None):
    """The kernels of the pulses (each one's acceleration, support and, where it has angles, the
    angles' rates, their cosines and sines and the acceleration from those), in order [str]."""
    excitations = tables.EXCITATIONS if excitations is None else excitations
    roles = ("kernel", "support", "rates", "trig", "of_angles")  # "": a pulse without angles
    return list(dict.fromkeys(pulse[role] for pulse in excitations.values() for role in roles if pulse[role]))


def kernel_names(models, excitations=None):
    """Every generated function a set of model tables and the pulses name, in order [str]."""
    model_names = [name for spec in models.values() for name in model_kernel_names(spec)]
    return tuple(dict.fromkeys(model_names + pulse_kernel_names(excitations)))


#: The kernels the engine calls, by name: every function a model table or a pulse names.
KERNELS = kernel_names(tables.MODELS)

_LOCK = threading.Lock()
_LIB = None
_KEY = None
#: The engine built with the forward kernels (rocking._engine.layout.FORWARD_ROLES), on first use.
_SENS_LIB = None
#: Libraries of user-defined model sets loaded in this process, by build key.
_LIBRARIES: dict[str, "Library"] = {}


def _kernel_functions(names=KERNELS, builders=None):
    builders = generated.BUILDERS if builders is None else builders
    return [builders[name]() for name in names]


def hoist_parameters(functions, n_params, name):
    """The kernels of one model with their parameter-only subexpressions computed once.

    Every kernel of a model takes the model's parameters as its input ``params``; many of its
    operations depend on nothing else (sin(alpha), cos(alpha), tan(alpha), products of
    parameters), yet the engine would compute them at every call, a dozen times per step.
    CasADi's ``extract_parametric`` takes them out of all the kernels at once. Returns
    ``(prepare, kernels)``: ``prepare`` maps ``params`` to the kernels' parameter vector (the
    parameters, then the values of the extracted subexpressions), and ``kernels`` are the
    same functions (names, inputs and outputs) reading that vector as their ``params``. Only
    whole subexpressions are replaced, each by the value of the same operations, so that
    results are bitwise those of the original kernels. ``(None, functions)`` when there is
    nothing to hoist.
    """
    params = ca.SX.sym("params", n_params)
    calls = []
    for fn in functions:
        names = fn.name_in()
        args = [params if arg == "params" else ca.SX.sym(arg, fn.sparsity_in(i)) for i, arg in enumerate(names)]
        calls.append((fn, args, fn.call(args)))
    # one node for each repeated parameter-only subexpression (sin(alpha) appears in most kernels)
    nonzeros = ca.cse(ca.vertcat(*[out.nz[:] for _, _, outs in calls for out in outs]))
    expr, symbols, values = ca.extract_parametric(nonzeros, params)
    if not symbols:
        return None, list(functions)
    derived = ca.vertcat(*symbols)
    kernel_params = ca.SX.sym("params", n_params + derived.numel())
    expr = ca.substitute(expr, ca.vertcat(params, derived), kernel_params)
    kernels, offset = [], 0
    for fn, args, outs in calls:
        new_outs = []
        for i, out in enumerate(outs):
            nnz = out.nnz()
            new_outs.append(ca.SX(fn.sparsity_out(i), expr[offset : offset + nnz]))
            offset += nnz
        new_args = [kernel_params if a is params else a for a in args]
        kernels.append(ca.Function(fn.name(), new_args, new_outs, fn.name_in(), fn.name_out()))
    prepare = ca.Function(name, [params], [ca.vertcat(params, *values)], ["params"], ["kernel_params"])
    return prepare, kernels


def _with_dense_outputs(fn):
    """``fn`` with every output dense (its structural zeros written as 0), so that the engine
    can pass result arrays without clearing them first."""
    if all(fn.sparsity_out(i).is_dense() for i in range(fn.n_out())):
        return fn
    args = fn.sx_in()
    outs = [ca.densify(out) for out in fn.call(args)]
    return ca.Function(fn.name(), args, outs, fn.name_in(), fn.name_out())


#: The inputs a forward kernel differentiates along, by the names the generated functions give
#: them: the state, the parameters, the ground acceleration, the restitution, a pulse's time.
_DIFFERENTIABLE = ("x", "params", "a", "r", "tau")


def forward_kernel(fn, with_values=False):
    """The forward (tangent) kernel of ``fn``'s first output: the inputs of ``fn``, then a seed
    ``d_<name>`` of each of its inputs in ``_DIFFERENTIABLE``, to ``d_<output>``: the derivative
    of the output along the seeds, by CasADi's forward mode on the same expressions (exact, no
    finite differences), named ``<fn>_fwd``. With ``with_values``, ``fn``'s own outputs (dense)
    follow the derivative: the tangent computes most of their operations anyway, so one call
    gives both (the engine passes NULL for the ones it does not need)."""
    args = [ca.SX.sym(fn.name_in(i), fn.sparsity_in(i)) for i in range(fn.n_in())]
    wrt = [(name, arg) for name, arg in zip(fn.name_in(), args) if name in _DIFFERENTIABLE]
    seeds = [ca.SX.sym("d_" + name, arg.sparsity()) for name, arg in wrt]
    outs = fn.call(args)
    out = outs[0]
    tangent = ca.jtimes(out, ca.vertcat(*[arg for _, arg in wrt]), ca.vertcat(*seeds))
    values = [ca.densify(o) for o in outs] if with_values else []
    return ca.Function(
        fn.name() + "_fwd",
        [*args, *seeds],
        [ca.densify(ca.reshape(tangent, out.sparsity().size1(), out.sparsity().size2())), *values],
        [*fn.name_in(), *("d_" + name for name, _ in wrt)],
        ["d_" + fn.name_out(0), *(fn.name_out() if with_values else [])],
    )


def gradient_kernel(fn):
    """A pulse's acceleration (its first output) and its gradient with respect to its time and
    parameters, ``(tau, params) -> (a, da/dtau, da/dparams...)``, by CasADi's symbolic
    differentiation, named ``<fn>_grad``: one call gives the value and every direction's
    derivative (a dot product with its seed)."""
    tau, params = ca.SX.sym("tau"), ca.SX.sym("params", fn.sparsity_in(1))
    a = fn.call([tau, params])[0]
    grad = ca.densify(ca.vertcat(a, ca.jacobian(a, ca.vertcat(tau, params)).T))
    return ca.Function(fn.name() + "_grad", [tau, params], [grad], ["tau", "params"], ["gradient"])


#: The kernels of each role that have a forward kernel (FORWARD_ROLES), and the pulses'.
_FORWARD_OF = {role[: -len("_fwd")]: role for role in L.FORWARD_ROLES}


def _forward_names(spec):
    """The kernels of one model table that a run with sensitivities differentiates [str]."""
    roles = dict(spec["kernels"], contact_map=spec["contact_map"])
    names = [roles.get(role) for role in _FORWARD_OF] + list(spec["impact"].values())
    return list(dict.fromkeys(name for name in names if name))


def _model_kernels(models, builders, sensitivities=False):
    """The kernels of ``models`` (and the pulses'), each model's with its parameter-only work
    hoisted (:func:`hoist_parameters`), and for each model the name of its ``prepare`` kernel
    (or None) and the length of its kernels' parameter vector. With ``sensitivities``, also the
    forward kernels of each model's rates, guards and maps and of the pulses (on the parameters
    hoisted, with the forward kernel of ``prepare``)."""
    functions, prepared = [], {}
    for model, spec in models.items():
        prepare, kernels = hoist_parameters(
            _kernel_functions(model_kernel_names(spec), builders), len(spec["params"]), f"{model}_kernel_params"
        )
        functions += [_with_dense_outputs(fn) for fn in kernels]
        if prepare is not None:
            functions.append(prepare)
        if sensitivities:  # of the hoisted kernels: they read the parameter vector as the plain ones
            differentiated = set(_forward_names(spec))
            # the rates' forward kernels also give the rates: a step with sensitivities calls them alone
            rates = {spec["kernels"].get("rocking_rhs"), spec["kernels"].get("contact_rhs")}
            functions += [
                forward_kernel(fn, with_values=fn.name() in rates) for fn in kernels if fn.name() in differentiated
            ]
            if prepare is not None:
                functions.append(forward_kernel(prepare))
        size = prepare.size1_out(0) if prepare is not None else len(spec["params"])
        prepared[model] = (None if prepare is None else prepare.name(), size)
    functions += _kernel_functions(pulse_kernel_names(), builders)
    if sensitivities:
        accelerations = [pulse["kernel"] for pulse in tables.EXCITATIONS.values()]
        supports = [pulse["support"] for pulse in tables.EXCITATIONS.values()]
        functions += [gradient_kernel(fn) for fn in _kernel_functions(accelerations, builders)]
        functions += [forward_kernel(fn) for fn in _kernel_functions(supports, builders)]
    return functions, prepared


_INPUT_READ = re.compile(r"arg\[(\d+)\]\? arg\[\1\]\[(\d+)\] : 0")


def _without_input_checks(kernels_c):
    """CasADi's C reads each input as ``arg[i]? arg[i][j] : 0`` (an input may be left out);
    the engine passes every input of every kernel, so the reads become ``arg[i][j]``. Without
    the branches the compiler can pair sin and cos of one angle into one sincos call (it does
    not across them): the same values, fewer instructions."""
    return _INPUT_READ.sub(r"arg[\1][\2]", kernels_c)


def _kernel_sources(models=None, builders=None, sensitivities=False):
    """The kernels as C (source, header), written by CasADi's code generator, with the engine's
    interface (rocking_interface.h, from rocking._engine.layout) appended to the header and the model
    table (rocking_models.c) to the source. ``models`` and ``builders`` default to the shipped
    tables (rocking.generated); a user-defined model brings its own (rocking.usermodel). With
    ``sensitivities``, the forward kernels too (a separate build: the plain one stays as it is)."""
    models = tables.MODELS if models is None else models
    builders = generated.BUILDERS if builders is None else builders
    functions, prepared = _model_kernels(models, builders, sensitivities)
    with tempfile.TemporaryDirectory() as tmp:
        cg = ca.CodeGenerator("rocking_kernels.c", {"with_header": True, "casadi_real": "double"})
        for fn in functions:
            if fn.sz_w() > L.WORK or fn.sz_iw() > L.IWORK:
                raise RuntimeError(f"kernel {fn.name()} needs more work memory than engine.c provides")
            cg.add(fn)
        cg.generate(tmp + os.sep)
        kernels_c = _without_input_checks(Path(tmp, "rocking_kernels.c").read_text())
        kernels_h = Path(tmp, "rocking_kernels.h").read_text()
    max_kernel_params = max(size for _, size in prepared.values())
    return (
        kernels_c + model_table_source(models, builders, prepared, sensitivities),
        kernels_h + "\n" + L.c_header(len(models), max_kernel_params),
    )


def _depends_on_acceleration(name, builders=None):
    """Whether a guard kernel reads the ground acceleration (its input ``a``)."""
    fn = (generated.BUILDERS if builders is None else builders)[name]()
    args = [ca.SX.sym(fn.name_in(i), fn.size1_in(i)) for i in range(fn.n_in())]
    a = args[fn.name_in().index("a")]
    return bool(ca.depends_on(fn.call(args)[0], a))


def model_table_source(models=None, builders=None, prepared=None, sensitivities=False):
    """rocking_models.c: the model and pulse tables of rocking.generated.models (or of ``models``,
    whose kernels ``builders`` makes) as C data; ``prepared`` names each model's kernel of its
    parameter vector and that vector's length (:func:`_model_kernels`; default: none);
    ``sensitivities``: the forward kernels are in the build (else their slots are NULL)."""

    def forward(name):
        return f"{name}_fwd" if sensitivities and name else "NULL"

    models = tables.MODELS if models is None else models
    prepared = prepared or {}
    lines = ["", "/* The model tables, written by rocking/_engine/build.py from rocking.generated.models. */"]
    entries = []
    for name, spec in models.items():
        nx = len(spec["state"])
        if (
            nx > L.MAX_NX
            or len(spec["params"]) > L.MAX_PARAMS
            or len(spec["energy_terms"]) > L.MAX_ENERGY_TERMS
            or max(len(spec["rocking_guards"]), len(spec["contact_guards"])) > L.MAX_GUARDS
        ):
            raise RuntimeError(f"model {name!r} is larger than the engine's limits (rocking/_engine/layout.py)")
        roles = dict(spec["kernels"], contact_map=spec["contact_map"])
        fields = [
            f".nx = {nx}",
            f".nq = {nx // 2}",
            f".n_params = {len(spec['params'])}",
            f".theta_index = {-1 if spec['theta_index'] is None else spec['theta_index']}",
            f".n_energy_terms = {len(spec['energy_terms'])}",
        ]
        fields += [f".{role} = {roles.get(role) or 'NULL'}" for role in L.KERNEL_ROLES]
        fields += [f".{role} = {forward(roles.get(base))}" for base, role in _FORWARD_OF.items()]
        prepare, n_kernel_params = prepared.get(name, (None, len(spec["params"])))
        fields += [
            f".kernel_params = {prepare or 'NULL'}",
            f".kernel_params_fwd = {forward(prepare)}",
            f".n_kernel_params = {n_kernel_params}",
        ]
        for phase, role in (("rocking", "rocking_guards"), ("contact", "contact_guards")):
            guards = spec[role]
            fields.append(f".n_{phase}_guards = {len(guards)}")
            need_a = bool(guards) and _depends_on_acceleration(roles[role], builders)
            fields.append(f".{phase}_guards_need_a = {int(need_a)}")
            items = ", ".join(f"{{GUARD_{g['kind'].upper()}, {g['pivot']}, {g['state_index']}}}" for g in guards)
            fields.append(f".{phase}_guard = {{{items}}}")
        impacts = [spec["impact"].get(law) or "NULL" for law in L.LAWS]
        fields.append(f".impact = {{{', '.join(impacts)}}}")
        impacts_fwd = [forward(spec["impact"].get(law)) for law in L.LAWS]
        fields.append(f".impact_fwd = {{{', '.join(impacts_fwd)}}}")
        full = [str(int(law in spec["full_contact_laws"])) for law in L.LAWS]
        fields.append(f".full_contact_law = {{{', '.join(full)}}}")
        settle = [str(int(law in spec.get("settle_laws", ()))) for law in L.LAWS]
        fields.append(f".settle_law = {{{', '.join(settle)}}}")
        entries.append(f"    /* {name} */ {{" + ", ".join(fields) + "}")
    lines += ['#include "rocking_kernels.h"', "const model_t rk_models[N_MODELS] = {", ",\n".join(entries), "};"]
    if any(p["n_angles"] > L.MAX_PULSE_ANGLES for p in tables.EXCITATIONS.values()):
        raise RuntimeError("a pulse has more angles than the engine's MAX_PULSE_ANGLES (rocking/_engine/layout.py)")
    pulses = [
        f"    /* {name} */ {{{len(p['params'])}, {p['kernel']}, {p['support']}, "
        f"{p['kernel'] + '_grad' if sensitivities else 'NULL'}, {forward(p['support'])}, "
        f"{p['n_angles']}, {p['rates'] or 'NULL'}, {p['trig'] or 'NULL'}, {p['of_angles'] or 'NULL'}}}"
        for name, p in tables.EXCITATIONS.items()
    ]
    lines += ["const pulse_t rk_pulses[N_EXCITATIONS - EXC_FIRST_PULSE] = {", ",\n".join(pulses), "};", ""]
    return "\n".join(lines)


def _compiler():
    """The C compiler's command: $CC (it may hold arguments, e.g. "ccache gcc"), else ``cc`` [str]."""
    return os.environ.get("CC", "").strip() or "cc"


_NO_COMPILER_HELP = (
    "install a C compiler (Debian/Ubuntu: `apt install gcc`, Fedora: `dnf install gcc`, "
    "macOS: `xcode-select --install`, conda: `conda install c-compiler`) or set CC"
)


class EngineError(RuntimeError):
    """The compiled engine cannot be built or loaded (no C compiler, an unusable cache folder)."""


def _compiler_version(cc):
    """The first line of ``cc --version`` [str]; EngineError when there is no working compiler.
    Run only when building: a verified build records it (compiler.txt in its folder)."""
    try:
        out = subprocess.run(
            [*shlex.split(cc), "--version"], capture_output=True, text=True, check=True, timeout=60
        ).stdout
    except (OSError, ValueError, subprocess.SubprocessError) as exc:  # ValueError: CC that shlex cannot split
        raise EngineError(
            f"no working C compiler ({cc!r}) to build the engine on first use: {_NO_COMPILER_HELP}"
        ) from exc
    return (out.strip().splitlines() or [cc])[0]


# -O3 and direct calls of the kernels' helpers within the library (no PLT): 14 % fewer
# instructions per simulate() than -O2 (callgrind), results bitwise equal (no fast-math, no FMA)
_FLAGS = ["-O3", "-fPIC", "-shared", "-std=c99", "-fno-fast-math", "-fno-semantic-interposition"]
_LIBRARY = "engine.so"
_MANIFEST = "engine.sha256"


def library_key(engine_source, kernels_source):
    """Cache key of the compiled engine: the C sources, the CasADi version, the compiler's
    name ($CC), the flags and the platform [hex str]. It does not run the compiler, so that a
    machine without one can use a build that is already there; the compiler's version is
    recorded in the build folder (compiler.txt) and enters :func:`code_version`."""
    h = hashlib.sha256()
    for part in (engine_source, kernels_source, ca.__version__, _compiler(), " ".join(_FLAGS), sys.platform):
        h.update(part.encode())
        h.update(b"\0")
    return h.hexdigest()[:20]


def build_key(engine_source, kernels_c, kernels_h, digest=""):
    """The key of one build: :func:`library_key` of engine.c and of everything compiled with it,
    the kernels and tables (C) and the header with the interface generated from layout.py (a
    change of the layouts must not reuse a library built against the old ones), and a
    ``digest`` of the generated files of a user model [hex str]."""
    return library_key(engine_source, "\0".join((kernels_c, kernels_h, digest)))


def _file_digest(path):
    """SHA-256 of a regular file [hex str], or None if ``path`` is not one or cannot be read."""
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
    except OSError:
        return None
    try:
        if not stat.S_ISREG(os.fstat(fd).st_mode):
            return None
        h = hashlib.sha256()
        with os.fdopen(fd, "rb", closefd=False) as f:
            for block in iter(lambda: f.read(1 << 20), b""):
                h.update(block)
        return h.hexdigest()
    except OSError:
        return None
    finally:
        os.close(fd)


def _verified(directory):
    """The library in ``directory`` if its bytes match the digest written when it was built,
    else None (missing, cut short, overwritten: then it is rebuilt, never loaded)."""
    target = directory / _LIBRARY
    recorded = read_regular(directory / _MANIFEST, 4096).decode("ascii", errors="replace").split()
    if not recorded or _file_digest(target) != recorded[0]:
        return None
    return target


def _writable_dir(directory):
    """``directory``, created if needed, if a file can be made in it; else None."""
    try:
        directory.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=directory):
            pass
    except OSError:
        return None
    return directory


def _build(directory, engine_source, kernels_c, kernels_h):
    """Compile into ``directory``; returns the library path.

    Concurrent builders each compile in their own temporary folder and rename the library into
    place, then its digest (the commit point, checked by every load); sources and the
    compiler's version are kept beside it for reference.
    """
    found = _verified(directory)
    if found is not None:
        return found
    sweep_stale_temporaries(directory)  # what a killed build left behind
    cc = _compiler()
    version = _compiler_version(cc)
    print(
        f"rocking: compiling the engine with {cc} (first run, or the sources changed); "
        f"this takes a few seconds and is cached in {directory.parent}",
        file=sys.stderr,
    )
    with tempfile.TemporaryDirectory(dir=directory, prefix=".build-") as tmp:
        tmp = Path(tmp)
        sources = {"engine.c": engine_source, "rocking_kernels.c": kernels_c, "rocking_kernels.h": kernels_h}
        for name, text in sources.items():
            (tmp / name).write_text(text)
        out = tmp / _LIBRARY
        cmd = [*shlex.split(cc), *_FLAGS, "-o", str(out), str(tmp / "engine.c"), str(tmp / "rocking_kernels.c"), "-lm"]
        try:
            proc = subprocess.run(cmd, capture_output=True, text=True)
        except OSError as exc:
            raise EngineError(f"cannot run the C compiler {cc!r} ({exc}): {_NO_COMPILER_HELP}") from None
        if proc.returncode != 0:
            raise EngineError("compiling the engine failed:\n" + proc.stderr[-4000:])
        digest = _file_digest(out)
        for name, text in sources.items():
            atomic_write(directory / name, text.encode())
        atomic_write(directory / "compiler.txt", f"{cc}: {version}\n".encode())
        with open(out, "rb") as f:
            os.fsync(f.fileno())
        os.replace(out, directory / _LIBRARY)  # atomic: a reader sees the whole library or none
        atomic_write(directory / _MANIFEST, f"{digest}  {_LIBRARY}\n".encode())
    found = _verified(directory)
    if found is None:
        raise EngineError(
            f"the engine built in {directory} does not match its digest (another process "
            "is writing there, or the disk is failing); run again"
        )
    return found


def _in_the_way(directory):
    """The first of a build's own file names in ``directory`` taken by something that is not a
    regular file (a FIFO, a link, a folder), or None: rocking never replaces such an entry."""
    for name in ENGINE_BUILD_FILES:
        try:
            if not stat.S_ISREG(os.lstat(directory / name).st_mode):
                return directory / name
        except OSError:
            continue
    return None


def _library_dir(key):
    """The build folder of ``key`` under the cache root, or a private temporary one when the
    cache folder cannot be written (read-only, a file, ...) or holds an entry that is not a
    regular file at a build file's name: built there for this process only."""
    directory = cache_root() / "engine" / key
    blocked = _in_the_way(directory)
    if blocked is None and (_verified(directory) is not None or _writable_dir(directory) is not None):
        return directory
    fallback = Path(tempfile.mkdtemp(prefix="rocking-engine-")) / key
    fallback.mkdir()
    atexit.register(shutil.rmtree, fallback.parent, ignore_errors=True)  # a loaded library may go
    why = (
        f"{blocked} is not a regular file (rocking never replaces it; remove it to keep the build)"
        if blocked is not None
        else f"the cache folder {cache_root()} cannot be written (set ROCKING_CACHE to a writable folder to keep it)"
    )
    print(f"rocking: {why}; building the engine in {fallback.parent} for this run", file=sys.stderr)
    return fallback


def _open(directory, path):
    """The library at ``path`` (built in ``directory``) loaded with its argument types, and its
    code version: the build key and a digest of the compiler that made it."""
    try:
        lib = ctypes.CDLL(str(path))
    except OSError as exc:  # verified bytes that still do not load: another platform's build
        raise EngineError(
            f"cannot load the compiled engine {path} ({exc}); remove it with "
            "`rocking cache clear --engine --yes` and run again"
        ) from None
    # arrays go in as addresses (_address): the callers make them contiguous and of the C types
    # (float64, int64) first; numpy's ndpointer checked that again at about 2 us an argument
    vp, n = ctypes.c_void_p, ctypes.c_long
    lib.rk_simulate.restype = ctypes.c_int
    lib.rk_simulate.argtypes = [vp, vp, vp, vp, n, vp, n, vp, vp, vp, n, vp]
    lib.rk_output_values.restype = ctypes.c_int
    lib.rk_output_values.argtypes = [vp, vp, vp, vp, n, n, vp, vp, vp, vp, vp, vp, vp]
    lib.rk_simulate_batch.restype = ctypes.c_int
    lib.rk_simulate_batch.argtypes = [n, vp, vp, vp, n, vp, n, vp]
    lib.rk_simulate_sens.restype = ctypes.c_int
    lib.rk_simulate_sens.argtypes = [vp, vp, vp, vp, n, vp, n, vp, vp, vp, n, vp, n, vp, vp, vp, vp, vp, n]
    lib.rk_simulate_sens_batch.restype = ctypes.c_int
    lib.rk_simulate_sens_batch.argtypes = [n, vp, vp, vp, n, vp, n, vp, n, vp, vp]
    # the compiler that made this build (recorded, not run) is part of the code version
    compiler = read_regular(directory / "compiler.txt", 4096)
    return lib, directory.name + "-" + hashlib.sha256(compiler).hexdigest()[:8]


def load(sensitivities=False):
    """The compiled engine (built on first use, then reused from the cache); with
    ``sensitivities``, its build with the forward kernels (a library of its own, so that the
    plain engine's is unchanged and nobody compiles the forward kernels who does not use them)."""
    global _LIB, _KEY, _SENS_LIB
    with _LOCK:
        if (_SENS_LIB if sensitivities else _LIB) is not None:
            return _SENS_LIB if sensitivities else _LIB
        engine_source = resources.files("rocking._engine").joinpath("engine.c").read_text()
        kernels_c, kernels_h = _kernel_sources(sensitivities=sensitivities)
        key = ("sens-" if sensitivities else "") + build_key(engine_source, kernels_c, kernels_h)
        directory = _library_dir(key)
        path = _build(directory, engine_source, kernels_c, kernels_h)
        lib, version = _open(directory, path)
        if sensitivities:
            _SENS_LIB = lib
        else:
            _LIB, _KEY = lib, version
        return lib


@dataclass(frozen=True)
class Library:
    """A compiled engine for a set of model tables of its own (a user-defined model): the loaded
    library, its code version and the tables in the order of its ``rk_models[]``."""

    lib: object
    code_version: str
    models: dict
    path: str

    def state_size(self, index):
        """The number of entries of the state of model ``index`` of this library [-]."""
        return len(list(self.models.values())[index]["state"])


def load_models(models, builders, label, digest="", sensitivities=False):
    """The engine compiled with the model tables ``models`` (name -> table, as in
    rocking.generated.models) whose kernels ``builders`` (name -> a function returning the
    casadi.Function) make, beside the shipped pulses; built on first use and cached like the
    engine, under ``<cache>/engine/<label>-<key>``. The key hashes the engine's C source, the
    generated C of the kernels and tables, ``digest`` (of the generated files), CasADi, the
    compiler's name and the flags: any change of the model builds anew, never reuses. With
    ``sensitivities``, the build with the forward kernels (as :func:`load`)."""
    all_builders = {**generated.BUILDERS, **builders}
    with _LOCK:
        engine_source = resources.files("rocking._engine").joinpath("engine.c").read_text()
        kernels_c, kernels_h = _kernel_sources(models, all_builders, sensitivities)
        key = f"{label}-{'sens-' if sensitivities else ''}" + build_key(engine_source, kernels_c, kernels_h, digest)
        found = _LIBRARIES.get(key)
        if found is not None:
            return found
        directory = _library_dir(key)
        path = _build(directory, engine_source, kernels_c, kernels_h)
        lib, version = _open(directory, path)
        library = Library(lib, version, dict(models), str(path))
        _LIBRARIES[key] = library
        return library


def code_version():
    """The key of the compiled engine in use: it changes with any change of the physics or the
    integrator (their C sources), of CasADi, or of the compiler [str]."""
    load()
    return _KEY


@dataclass
class RawRun:
    """What one engine call returns (dimensionless; layouts in rocking._engine.layout)."""

    status: int
    summary: np.ndarray  # SUM layout
    y: np.ndarray  # (n_filled, nx): the model's state on the output grid
    aux: np.ndarray  # (n_filled, AUX.n)
    events: np.ndarray  # (n_events, EV.n)
    n_events_total: int


def state_size(model):
    """The number of entries of a model's state x (coordinates and rates) [-]."""
    return len(tables.MODELS[model]["state"])


# the state size of each model, by its number in the engine (rocking._engine.layout.MODELS)
_STATE_SIZES = tuple(state_size(model) for model in L.MODELS)


def _run_state_size(icfg, library):
    """The number of entries of the state of a run's model (its ICFG MODEL slot), in the shipped
    engine or in a user model's ``library`` [-]."""
    index = int(icfg[L.ICFG["MODEL"]])
    return _STATE_SIZES[index] if library is None else library.state_size(index)


def _address(array):
    """The address of a contiguous array's data, for the engine's entry points (the caller keeps
    the array alive during the call). ctypes' view of a writable buffer is the cheap way
    (0.4 us; ``array.ctypes.data`` takes 1 us); a read-only array takes the other."""
    try:
        return ctypes.addressof(ctypes.c_char.from_buffer(array))
    except (TypeError, ValueError):  # read-only, or empty
        return array.ctypes.data


def _run_inputs(cfg, icfg, exc_params, table, caller):
    """One run's arrays as the engine's entry points take them, and the length of its record
    table (0 unless the excitation is a record)."""
    cfg = np.ascontiguousarray(cfg, dtype=np.float64)
    icfg = np.ascontiguousarray(icfg, dtype=np.int64)
    if cfg.shape != (L.CFG.n,) or icfg.shape != (L.ICFG.n,):
        raise ValueError(f"{caller}: cfg and icfg must follow rocking._engine.layout.CFG and ICFG")
    exc_params = np.ascontiguousarray(exc_params if len(exc_params) else [0.0], dtype=np.float64)
    table = np.ascontiguousarray(table if len(table) else [0.0], dtype=np.float64)
    # (a vertical record's samples follow the horizontal record's, if any: the engine splits them)
    tables_in = L.EXCITATIONS["table"] in (icfg[L.ICFG["EXCITATION"]], icfg[L.ICFG["VERTICAL"]])
    n_table = len(table) if tables_in else 0
    return cfg, icfg, exc_params, table, n_table


def run(cfg, icfg, exc_params, table, out_tau, event_capacity=256, library=None):
    """One call of the compiled engine (or of a user model's ``library``, a :class:`Library`);
    grows the event log and calls again if it overflowed."""
    lib = load() if library is None else library.lib
    cfg, icfg, exc_params, table, n_table = _run_inputs(cfg, icfg, exc_params, table, "run")
    out_tau = np.ascontiguousarray(out_tau, dtype=np.float64)
    n_out = len(out_tau)
    nx = _run_state_size(icfg, library)
    while True:
        # the engine writes every row it reports (filled rows, logged events, the summary)
        out_y = np.empty((n_out, nx))
        out_aux = np.empty((n_out, L.AUX.n))
        ev = np.empty((event_capacity, L.EV.n))
        summary = np.empty(L.SUM.n)
        status = lib.rk_simulate(
            *map(_address, (cfg, icfg, exc_params, table)),
            n_table,
            _address(out_tau),
            n_out,
            *map(_address, (out_y, out_aux, ev)),
            event_capacity,
            _address(summary),
        )
        n_ev = int(summary[L.SUM["N_EVENTS"]])
        if n_ev <= event_capacity:
            break
        event_capacity = n_ev
    filled = int(summary[L.SUM["N_FILLED"]])
    return RawRun(status, summary, out_y[:filled], out_aux[:filled], ev[:n_ev], n_ev)


@dataclass
class SensitivityRun:
    """What one engine call with forward sensitivities returns: the run, and per direction its
    summary (k, SSUM.n), per logged event (n_events, k, ESV.n), on the output grid
    (n_filled, k, nx) and at the peaks of theta (n_peaks, PEAK.n + 2 k) [-]."""

    run: RawRun
    summary: np.ndarray
    events: np.ndarray
    outputs: np.ndarray
    peaks: np.ndarray


def run_sensitivities(cfg, icfg, exc_params, table, out_tau, seeds, event_capacity=256, library=None):
    """One call of the engine built with forward kernels along the ``seeds`` (k, SEED.n) (a
    user model's ``library`` must be its build with them: ``load_models(..., sensitivities=True)``);
    grows the event log and the peaks and calls again if either overflowed."""
    lib = load(sensitivities=True) if library is None else library.lib
    cfg, icfg, exc_params, table, n_table = _run_inputs(cfg, icfg, exc_params, table, "run_sensitivities")
    seeds = np.ascontiguousarray(seeds, dtype=np.float64)
    k = len(seeds)
    if seeds.shape != (k, L.SEED.n) or not 1 <= k <= L.MAX_SENS:
        raise ValueError(f"run_sensitivities: seeds must be 1 to {L.MAX_SENS} rows of rocking._engine.layout.SEED")
    out_tau = np.ascontiguousarray(out_tau, dtype=np.float64)
    n_out = len(out_tau)
    nx = _run_state_size(icfg, library)
    peak_capacity = 64
    while True:
        out_y = np.empty((n_out, nx))
        out_aux = np.empty((n_out, L.AUX.n))
        ev = np.empty((event_capacity, L.EV.n))
        summary = np.empty(L.SUM.n)
        ssum = np.empty((k, L.SSUM.n))
        ev_sens = np.empty((event_capacity, k, L.ESV.n))
        out_sens = np.empty((max(n_out, 1), k, nx))
        peaks = np.empty((peak_capacity, L.PEAK.n + 2 * k))
        status = lib.rk_simulate_sens(
            *map(_address, (cfg, icfg, exc_params, table)),
            n_table,
            _address(out_tau),
            n_out,
            *map(_address, (out_y, out_aux, ev)),
            event_capacity,
            _address(summary),
            k,
            *map(_address, (seeds, ssum, ev_sens, out_sens, peaks)),
            peak_capacity,
        )
        n_ev = int(summary[L.SUM["N_EVENTS"]])
        n_peaks = int(summary[L.SUM["N_PEAKS"]])
        if n_ev <= event_capacity and n_peaks <= peak_capacity:
            break
        event_capacity, peak_capacity = max(event_capacity, n_ev), max(peak_capacity, n_peaks)
    filled = int(summary[L.SUM["N_FILLED"]])
    raw = RawRun(status, summary, out_y[:filled], out_aux[:filled], ev[:n_ev], n_ev)
    return SensitivityRun(raw, ssum, ev_sens[:n_ev], out_sens[:filled], peaks[:n_peaks])


def output_values(cfg, icfg, exc_params, table, out_tau, out_phase, out_x, library=None, anchors=None):
    """The energy above rest [-], the ground acceleration over g [-] and the vertical ground
    acceleration over g [-] (upwards; zeros without a vertical component) at the rows of a run's
    output: its times tau [-], phases and dimensionless states (one row each), with the run's
    own arrays. The engine's kernels compute them (``rk_output_values``), so they are the values
    the run would have written; a Response computes them when they are first read.

    ``anchors`` [-] (one per row; tests): a pulse's angles rotated from these instants, as a
    step that starts there computes them, instead of taken at each row's time."""
    lib = load() if library is None else library.lib
    cfg, icfg, exc_params, table, n_table = _run_inputs(cfg, icfg, exc_params, table, "output_values")
    out_tau = np.ascontiguousarray(out_tau, dtype=np.float64)
    out_phase = np.ascontiguousarray(out_phase, dtype=np.float64)
    out_x = np.ascontiguousarray(out_x, dtype=np.float64)
    nx = _run_state_size(icfg, library)
    n = len(out_tau)
    if out_phase.shape != (n,) or out_x.shape != (n, nx):
        raise ValueError(f"output_values: {n} times need {n} phases and an ({n}, {nx}) array of states")
    if anchors is not None:
        anchors = np.ascontiguousarray(anchors, dtype=np.float64)
        if anchors.shape != (n,):
            raise ValueError(f"output_values: {n} times need {n} anchors")
    energy, ground_acceleration, vertical_acceleration = np.empty(n), np.empty(n), np.empty(n)
    status = lib.rk_output_values(
        *map(_address, (cfg, icfg, exc_params, table)),
        n_table,
        n,
        *map(_address, (out_tau, out_phase, out_x)),
        None if anchors is None else _address(anchors),
        *map(_address, (energy, ground_acceleration, vertical_acceleration)),
    )
    if status != L.STATUS_CODES["OK"]:
        raise ValueError(f"output_values: the engine refused the run's arrays ({L.STATUS.get(status, status)})")
    return energy, ground_acceleration, vertical_acceleration


def run_batch(cfgs, icfgs, exc_params, table=(), library=None, seeds=None):
    """Many simulations in one compiled call; returns the (n, SUM.n) summaries.

    ``cfgs`` (n, CFG.n), ``icfgs`` (n, ICFG.n) and ``exc_params`` (n, k) hold one case a
    row; every case shares the record ``table`` (for EXCITATIONS["table"] cases). The call
    releases the GIL, so threads run batches in parallel. ``library``: a user model's
    :class:`Library` (default: the shipped engine; with ``seeds``, its build with forward kernels).
    With ``seeds`` (n, k, SEED.n), the cases carry forward sensitivities along their k seeds:
    returns (summaries, (n, k, SSUM.n) sensitivities' summaries).
    """
    if seeds is not None:
        lib = load(sensitivities=True) if library is None else library.lib
    else:
        lib = load() if library is None else library.lib
    cfgs = np.ascontiguousarray(cfgs, dtype=np.float64)
    icfgs = np.ascontiguousarray(icfgs, dtype=np.int64)
    exc_params = np.ascontiguousarray(exc_params, dtype=np.float64)
    if exc_params.ndim != 2 or exc_params.shape[1] == 0:
        exc_params = np.zeros((len(cfgs), 1))
    table = np.ascontiguousarray(table if len(table) else [0.0], dtype=np.float64)
    kinds = icfgs[:, [L.ICFG["EXCITATION"], L.ICFG["VERTICAL"]]]
    n_table = len(table) if np.any(kinds == L.EXCITATIONS["table"]) else 0
    n = len(cfgs)
    if not (cfgs.shape == (n, L.CFG.n) and icfgs.shape == (n, L.ICFG.n) and len(exc_params) == n):
        raise ValueError("run_batch: cfgs, icfgs and exc_params must have one row per case")
    sums = np.zeros((n, L.SUM.n))
    if seeds is not None:
        seeds = np.ascontiguousarray(seeds, dtype=np.float64)
        k = seeds.shape[1] if seeds.ndim == 3 else 0
        if seeds.shape != (n, k, L.SEED.n) or not 1 <= k <= L.MAX_SENS:
            raise ValueError(f"run_batch: seeds must be (n, k, SEED.n) with 1 <= k <= {L.MAX_SENS}")
        ssums = np.zeros((n, k, L.SSUM.n))
        lib.rk_simulate_sens_batch(
            n,
            *map(_address, (cfgs, icfgs, exc_params)),
            exc_params.shape[1],
            _address(table),
            n_table,
            _address(sums),
            k,
            *map(_address, (seeds, ssums)),
        )
        return sums, ssums
    lib.rk_simulate_batch(
        n, *map(_address, (cfgs, icfgs, exc_params)), exc_params.shape[1], _address(table), n_table, _address(sums)
    )
    return sums
