"""User-defined planar rocking models: define, derive, generate into a folder, compile, simulate.

A model is defined with SymPy (docs: tutorial *A model of your own*):

* its generalised coordinates (:class:`Coordinate`): the rocking angle theta of the base
  (kind "rocking") and the others, lengths or angles, each with its rate symbol;
* the bodies it carries (:class:`Body`): point masses, optionally with a moment of inertia,
  at positions written in the base's frame as functions of the coordinates other than theta
  (x from the base's centre towards the right corner, y up from its underside) -- the toolkit
  builds the kinetic and gravitational energy of each phase from them;
* the potential energy of its springs and a Rayleigh dissipation function, in the base's frame;
* the half-width B of the base (its corners are at x = +B and x = -B, y = 0);
* its parameters (:class:`Parameter`), each with its physical dimension, from which the
  dimensionless form follows (units: the total mass M, the half diagonal R of the bodies'
  centroid at rest, and 1/p with p the rocking frequency of the rigid body of the same bodies).

:func:`generate` derives the model with the same pieces as the shipped models (rocking on
either corner, full contact, corner reactions and uplift guards, energies and powers, angular
momenta, the four impact laws; ``rocking.derive.user``) and writes it into a folder of the
user's own as CasADi functions and a model table; :func:`load` reads that folder back, and the
engine is compiled with it on first use and cached like the shipped engine, under a key of the
generated code (a change of the model is never served from an old build). The structure made
by :meth:`UserModel.structure` runs through :func:`rocking.simulate` with every impact law and
excitation, and :func:`sweep_cases` lays many of them into a sweep for :func:`rocking.sweep.run_sweep`.
"""

from __future__ import annotations

import hashlib
import importlib.util
import math
import pprint
import threading
from collections.abc import Sequence
from dataclasses import asdict
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike

from .caches import atomic_write
from .constants import G
from .derive.user import DIMENSIONS, Body, Coordinate, Parameter, RockingModel, definition_digest, function_specs
from .derive.user import derive as _derive
from .impact import ImpactLaw
from .options import IntegratorOptions
from .structures import is_real

if TYPE_CHECKING:
    from ._engine.build import Library
    from ._engine.encoder import ModelTerms
    from .excitations import Excitation
    from .records import Record
    from .sweep import Cases

__all__ = [
    "RockingModel",
    "Coordinate",
    "Parameter",
    "Body",
    "DIMENSIONS",
    "derive",
    "generate",
    "load",
    "UserModel",
    "UserStructure",
    "sweep_cases",
]

#: The files a generated model folder holds.
KERNELS_FILE = "kernels.py"
TABLE_FILE = "table.py"

_LOCK = threading.Lock()
_LOADED: dict[str, GeneratedModel] = {}  # digest of the generated files -> the loaded model


def derive(model: RockingModel) -> Any:
    """The derived pieces of a :class:`RockingModel` (SymPy; see ``rocking.derive.user``), after
    checking the definition (ValueError listing every problem found)."""
    return _derive(model)


def _table_source(value):
    return pprint.pformat(value, width=100, sort_dicts=False)


def render_files(
    functions: Sequence[Any],
    spec: Any,
    name: str,
    title: str,
    provenance: str,
    extra: Sequence[tuple[str, str, Any]] = (),
    cse_prefix: str = "",
) -> dict[str, str]:
    """The files of a generated model folder (deterministic), for user models and the multi-mass
    models generated on demand (rocking.ondemand).

    Parameters
    ----------
    functions : sequence of derive.model.FunctionSpec
        Every function of the model, written into ``kernels.py`` with a ``BUILDERS`` registry.
    spec : derive.model.ModelSpec
        The model table, written into ``table.py`` as ``MODEL``.
    name, title : str
        ``NAME`` and ``TITLE`` of ``table.py``.
    provenance : str
        What generated the files (in both headers).
    extra : sequence of (str, str, object)
        Further entries of ``table.py``: (comment, name, value).
    cse_prefix : str
        The prefix of the common subexpressions (default the user models' own).

    Returns
    -------
    dict of str to str
        File name -> source text.
    """
    from .derive.codegen import _function_source, _versions
    from .derive.user import CSE_PREFIX

    header = '"""{what}\n\n' + provenance + "\n" + f"Versions: {_versions()}.\n" + '"""\n'
    names = "".join(f'    "{f.name}",\n' for f in functions)
    body = "\n\n".join(_function_source(f, cse_prefix or CSE_PREFIX) for f in functions)
    registry = "\n".join(f'    "{f.name}": {f.name},' for f in functions)
    kernels = (
        header.format(what=f"CasADi functions of {title} (dimensionless: tau = p t, lengths over R, masses over M).")
        + "\nimport casadi as ca\n\n"
        + f'__all__ = [\n{names}    "BUILDERS",\n]\n\n\n'
        + body
        + "\n\n#: name -> a function that builds the casadi.Function of that name\n"
        + "BUILDERS = {\n"
        + registry
        + "\n}\n"
    )
    entry = asdict(spec)
    for phase in ("contact_guards", "rocking_guards"):
        entry[phase] = tuple(entry[phase])
    test_only = tuple(f.name for f in functions if f.test_only)
    table = (
        header.format(
            what=f"The model table of {title}: what the engine reads, and what the structure object needs to scale it."
        )
        + f"\nNAME = {name!r}\n"
        + f"TITLE = {title!r}\n"
        + "\n#: the model table (see rocking.derive.model.ModelSpec)\n"
        + f"MODEL = {_table_source(entry)}\n"
        + "".join(f"\n#: {comment}\n{key} = {_table_source(value)}\n" for comment, key, value in extra)
        + "\n#: the functions that no engine table names\n"
        + f"TEST_ONLY = {_table_source(test_only)}\n"
    )
    return {KERNELS_FILE: kernels, TABLE_FILE: table}


def render(model: RockingModel) -> dict[str, str]:
    """{file name: source text} of the generated folder of ``model`` (deterministic)."""
    derived = _derive(model)
    functions, spec = function_specs(derived)
    digest = definition_digest(model)
    title = model.title or f"the user-defined model {model.name}"
    provenance = (
        "Generated by rocking.usermodel.generate from the model's definition -- do not edit by hand:\n"
        f"change the definition and generate again. Definition digest: {digest[:16]}."
    )
    parameters = tuple((str(p.symbol), tuple(p.exponents), p.doc) for p in model.parameters)
    coordinates = tuple((str(c.symbol), c.kind, c.doc) for c in derived.coordinates)
    extra = (
        (
            (
                "(name, dimension as exponents of (mass, length, time), doc) of each parameter, in order;\n"
                "#: gravity g is the model's last parameter, supplied by the toolkit"
            ),
            "PARAMETERS",
            parameters,
        ),
        ("(name, kind, doc) of each coordinate beside theta, in the state's order", "COORDINATES", coordinates),
        ("the digest of the model's definition", "DEFINITION_DIGEST", digest),
    )
    return render_files(functions, spec, model.name, title, provenance, extra)


def generate(model: RockingModel, folder: str | Path) -> Path:
    """Derive ``model`` (a :class:`RockingModel`) and write it into ``folder`` (created if
    needed; only the model's own files are written, atomically); returns the folder's path.
    Derivation takes seconds for a few coordinates; :func:`load` reads the folder back."""
    if not isinstance(model, RockingModel):
        raise ValueError(f"generate: model must be a RockingModel, got {type(model).__name__}")
    from .outputs import check_folder, check_target

    folder = check_folder(folder, what="the generated model")
    if folder.is_dir():
        for name in (KERNELS_FILE, TABLE_FILE):  # a file there that is not a generated one is the user's
            check_target(folder / name, what="the generated model")
    files = render(model)
    try:
        for name, text in files.items():
            atomic_write(folder / name, text.encode("utf-8"))
    except OSError as exc:
        raise ValueError(f"generate: cannot write the model into {str(folder)!r} ({exc.strerror or exc})") from None
    return folder


def _import(path, label):
    spec = importlib.util.spec_from_file_location(label, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def load(folder: str | Path) -> UserModel:
    """The generated model in ``folder`` (written by :func:`generate`), as a :class:`UserModel`.
    A folder whose files changed is read again (its digest is the key of the compiled engine).
    The folder's files are Python and are run: load only folders you generated or trust."""
    model = load_folder(folder, UserModel, "rocking.usermodel.generate(model, folder)")
    assert isinstance(model, UserModel)
    return model


def load_folder(folder: str | Path, kind: type[GeneratedModel], how: str) -> GeneratedModel:
    """The generated model in a folder, read once per content digest of its files.

    Parameters
    ----------
    folder : str or pathlib.Path
        Holds ``kernels.py`` and ``table.py`` (:func:`render_files`).
    kind : type
        The :class:`GeneratedModel` class to make.
    how : str
        How such a folder is written (for the message when it holds none).

    Returns
    -------
    GeneratedModel
        A ``kind``; its ``digest`` keys its engine build.
    """
    folder = Path(folder)
    paths = [folder / KERNELS_FILE, folder / TABLE_FILE]
    missing = [p.name for p in paths if not p.is_file()]
    if missing:
        raise ValueError(
            f"load: {folder} holds no generated model (missing {', '.join(missing)}); write one with {how}"
        )
    h = hashlib.sha256()
    for path in paths:
        h.update(path.read_bytes())
        h.update(b"\0")
    digest = h.hexdigest()
    with _LOCK:
        found = _LOADED.get(digest)
        if found is None or type(found) is not kind:
            label = f"rocking_user_model_{digest[:16]}"
            table = _import(paths[1], label + "_table")
            kernels = _import(paths[0], label + "_kernels")
            found = kind(table, kernels.BUILDERS, digest, folder)
            _LOADED[digest] = found
    return found


class GeneratedModel:
    """A model generated outside the package (a user-defined model, a multi-mass model generated
    on demand), loaded from its folder: ``name``, ``title``, ``table`` (the engine's model
    table), ``digest`` (of the generated files), ``folder``; its kernels (:meth:`function`) and
    its own engine build (:attr:`library`)."""

    def __init__(self, table_module: Any, builders: Any, digest: str, folder: Path) -> None:
        self.name = table_module.NAME
        self.title = table_module.TITLE
        self.table = table_module.MODEL
        self.digest = digest
        self.folder = Path(folder)
        self._builders = dict(builders)
        self._functions: dict[str, Any] = {}
        self._library: Library | None = None

    def __repr__(self):
        return f"{type(self).__name__}({self.name!r}, folder={str(self.folder)!r})"

    @property
    def builders(self) -> dict[str, Any]:
        """name -> a function that builds the casadi.Function of that name."""
        return dict(self._builders)

    def function(self, role: str) -> Any:
        """The casadi.Function ``<table name>_<role>`` (e.g. "rhs", "contact_rhs", "mass_matrix")."""
        name = f"{self.table['name']}_{role}"
        if name not in self._builders:
            raise ValueError(
                f"model {self.name!r} has no function {role!r}; it has "
                f"{sorted(n[len(self.table['name']) + 1 :] for n in self._builders)}"
            )
        if name not in self._functions:
            self._functions[name] = self._builders[name]()
        return self._functions[name]

    @property
    def library(self) -> Library:
        """The engine compiled with this model (built on first use, then cached on disk)."""
        if self._library is None:
            from ._engine import build

            self._library = build.load_models(
                {self.table["name"]: self.table}, self._builders, self.table["name"], self.digest
            )
        return self._library

    def compile(self) -> str:
        """Build (or find in the cache) the engine of this model now; returns its code version [str]."""
        return self.library.code_version


class UserModel(GeneratedModel):
    """A generated user-defined model, loaded from its folder (see :func:`load`).

    Attributes: ``name``, ``title``, ``table`` (the engine's model table), ``parameters``
    ((name, dimension exponents, doc) of each), ``coordinates`` ((name, kind, doc) of each
    coordinate beside theta, in the state's order), ``digest`` (of the generated files).
    """

    def __init__(self, table_module: Any, builders: Any, digest: str, folder: Path) -> None:
        super().__init__(table_module, builders, digest, folder)
        self.parameters = tuple(table_module.PARAMETERS)
        self.coordinates = tuple(table_module.COORDINATES)

    def __repr__(self):
        return f"UserModel({self.name!r}, coordinates={[c[0] for c in self.coordinates]}, folder={str(self.folder)!r})"

    @property
    def parameter_names(self) -> tuple[str, ...]:
        """The names of the parameters, in order (gravity g is not one: it is the structure's)."""
        return tuple(p[0] for p in self.parameters)

    def contact_jacobian(self) -> Any:
        """The casadi.Function (x, params, a) -> d(xdot)/dx of the full-contact equations (the
        generated ``contact_rhs``): their linearisation, dimensionless (tau = p t)."""
        if "contact_jacobian" not in self._functions:
            import casadi as ca

            rhs = self.function("contact_rhs")
            x = ca.SX.sym("x", rhs.size1_in(0))
            params = ca.SX.sym("params", rhs.size1_in(1))
            a = ca.SX.sym("a")
            xdot = rhs(x, params, a)[0]
            self._functions["contact_jacobian"] = ca.Function(
                "contact_jacobian", [x, params, a], [ca.jacobian(xdot, x)], ["x", "params", "a"], ["jacobian"]
            )
        return self._functions["contact_jacobian"]

    def structure(self, g: float = G, **values: float) -> UserStructure:
        """A structure of this model with the parameter ``values`` (by name, in SI units) under
        gravity ``g`` [m/s^2]; ValueError for a missing, unknown or invalid value."""
        return UserStructure(self, values, g)


def _finite(value):
    return is_real(value) and math.isfinite(value)


class UserStructure:
    """A structure of a user-defined model: the model and its parameter values [SI].

    Its scales are those of the rigid body of the same bodies at rest: ``total_mass`` M [kg],
    ``centroid_height`` h_c [m], ``R`` = sqrt(B^2 + h_c^2) [m], ``rotational_inertia`` I_O
    [kg m^2] about a corner, ``p`` = sqrt(g M R / I_O) [rad/s] and ``alpha`` = atan(B/h_c)
    [rad]; ``dimensionless_groups`` are the parameters over their scales (similitude: two
    structures with the same groups have the same dimensionless response).
    """

    def __init__(self, model: UserModel, values: dict[str, float], g: float = G) -> None:
        what = f"model {model.name!r}"
        names = model.parameter_names
        unknown = sorted(set(values) - set(names))
        missing = [n for n in names if n not in values]
        if unknown or missing:
            raise ValueError(
                f"{what}: "
                + "; ".join(
                    ([f"unknown parameters {unknown}"] if unknown else [])
                    + ([f"missing parameters {missing}"] if missing else [])
                )
                + f"; it takes {list(names)} (and g)"
            )
        bad = [n for n in names if not _finite(values[n])]
        if bad:
            raise ValueError(f"{what}: parameters {bad} must be finite real numbers, got {[values[n] for n in bad]}")
        if not (_finite(g) and g > 0):
            raise ValueError(f"{what}: g must be a finite number > 0 [m/s^2], got {g!r}")
        self.model = model
        self.values = {n: float(values[n]) for n in names}
        self.g = float(g)
        dimensional = [self.values[n] for n in names] + [self.g]
        with np.errstate(all="ignore"):
            scales = model.function("scales")(dimensional).full().ravel()
        M, h_c, R, I_O, p, alpha = scales.tolist()
        if not all(math.isfinite(v) for v in scales) or M <= 0 or I_O <= 0 or not 0 < alpha < math.pi / 2:
            raise ValueError(
                f"{what}: these values give no rocking body (total mass {M:.6g} kg, centroid height "
                f"{h_c:.6g} m, I_O {I_O:.6g} kg m^2, alpha {alpha:.6g} rad): the masses must be > 0 "
                "and the centroid above the base"
            )
        self.total_mass, self.centroid_height, self.R, self.rotational_inertia, self.p, self.alpha = scales.tolist()
        groups = {}
        for name, (a, b, c), _doc in model.parameters:
            groups[name] = self.values[name] / (M**a * R**b * p ** (-c))
        self.dimensionless_groups = groups
        self._params = (*groups.values(), self.g / (R * p * p))
        self._check_mass_matrices(what)

    def _check_mass_matrices(self, what):
        """ValueError unless the mass matrices at rest (full contact, and rocking on either
        corner at theta = 0) are positive definite."""
        nx = len(self.model.table["state"])
        x = np.zeros(nx)
        checks = [("full contact", self.model.function("contact_mass_matrix")(x, self._params))]
        for s in (1.0, -1.0):
            checks.append(
                (
                    f"rocking on the {'right' if s > 0 else 'left'} corner",
                    self.model.function("mass_matrix")(x, s, self._params),
                )
            )
        for phase, flat in checks:
            flat = flat.full().ravel()
            n = math.isqrt(len(flat))
            matrix = flat.reshape(n, n)
            eig = np.linalg.eigvalsh((matrix + matrix.T) / 2) if np.all(np.isfinite(matrix)) else [math.nan]
            if not np.all(np.isfinite(eig)) or min(eig) <= 1e-12 * max(abs(e) for e in eig):
                raise ValueError(
                    f"{what}: the mass matrix in {phase} at rest is not positive definite "
                    f"(eigenvalues over M and R: {np.round(eig, 12).tolist()}); every coordinate "
                    "must move a mass (or turn an inertia) and the masses and inertias must be > 0"
                )

    def _contact_linearisation(self):
        """The Jacobian of the full-contact equations at rest (a = 0) restricted to the coordinates
        beside theta and their rates, and n: the rows and columns (q, q') [-], tau = p t."""
        n = len(self.model.coordinates)
        jac = np.asarray(self.model.contact_jacobian()(np.zeros(2 * n + 2), self._params, 0.0))
        keep = [*range(n), *range(n + 1, 2 * n + 1)]  # theta and its rate stay 0 in full contact
        return jac[np.ix_(keep, keep)], n

    def natural_frequencies(self) -> np.ndarray:
        """The undamped natural frequencies in full contact, ascending [rad/s]: the square roots of
        the eigenvalues of K M^-1 of the linearised full-contact equations at rest (springs and
        gravity both give stiffness), computed from the generated ``contact_rhs``.

        Raises
        ------
        ValueError
            When full contact at rest is not a stable equilibrium (a negative stiffness).
        """
        jac, n = self._contact_linearisation()
        w2 = np.linalg.eigvals(-jac[n:, :n])  # -d(q'')/dq = M^-1 K over p^2
        scale = max(1.0, float(np.max(np.abs(w2))))
        if np.any(np.abs(w2.imag) > 1e-9 * scale) or np.any(w2.real < -1e-12 * scale):
            raise ValueError(
                f"model {self.model.name!r}: full contact at rest is not a stable equilibrium of {self} "
                f"(eigenvalues of K M^-1 over p^2: {np.round(w2, 9).tolist()}); it has no natural frequencies"
            )
        return np.sqrt(np.sort(np.maximum(w2.real, 0.0))) * self.p

    def first_mode_damping_ratio(self) -> float:
        """The damping ratio of the first mode in full contact [-]: -Re(lambda)/|lambda| of the
        eigenvalue of the linearised equations (coordinates and rates) nearest the first natural
        frequency; 1 for a first mode that does not oscillate (critically or over-damped)."""
        jac, _ = self._contact_linearisation()
        first = self.natural_frequencies()[0] / self.p
        lam = np.linalg.eigvals(jac)
        oscillating = lam[lam.imag > 1e-12 * max(first, 1e-300)]
        if first <= 0 or not len(oscillating):
            return 1.0
        nearest = oscillating[np.argmin(np.abs(np.abs(oscillating) - first))]
        return float(-nearest.real / abs(nearest))

    def _names_of(self, given, dimensions, what, option):
        """The parameter names ``given`` (a name or names), checked, or by default those of the
        declared ``dimensions``."""
        exponents = {name: tuple(e) for name, e, _doc in self.model.parameters}
        if given is None:
            return tuple(name for name, e in exponents.items() if e in dimensions)
        names = (given,) if isinstance(given, str) else tuple(given)
        unknown = [name for name in names if name not in exponents]
        if unknown or not all(isinstance(name, str) for name in names):
            raise ValueError(
                f"{option}: {unknown or names} are not parameters of the model {self.model.name!r} "
                f"({list(exponents)}); name the {what} parameters to scale"
            )
        return names

    def with_first_frequency(
        self,
        omega_n: float,
        *,
        stiffness: str | Sequence[str] | None = None,
        damping: str | Sequence[str] | None = None,
    ) -> UserStructure:
        """This structure with its stiffness scaled by one factor f so that its first natural
        frequency in full contact (:meth:`natural_frequencies`) is ``omega_n`` [rad/s].

        Parameters
        ----------
        omega_n : float
            The first natural frequency to reach [rad/s].
        stiffness : str or sequence of str, optional
            The parameters multiplied by f; default every parameter declared with the dimension
            "stiffness" [N/m] or "rotational_stiffness" [N m/rad].
        damping : str or sequence of str, optional
            The parameters multiplied by sqrt(f), which keeps the damping ratios where the springs
            alone give the stiffness; default every parameter declared "damping" [N s/m] or
            "rotational_damping" [N m s/rad]; ``()`` keeps the dashpots as they are. A damping
            ratio declared as a dimensionless parameter is kept as it is.

        Returns
        -------
        UserStructure
            The geometry, masses and every other parameter (so p [rad/s] and alpha [rad]) kept.

        Notes
        -----
        Where only springs give stiffness, f = (omega_n / omega_1)^2; where gravity adds some (a
        pendulum), f is found by root finding on the first frequency.
        """
        what = f"with_first_frequency of {self!r}"
        if not (_finite(omega_n) and omega_n > 0):
            raise ValueError(f"{what}: omega_n must be a finite number > 0 [rad/s], got {omega_n!r}")
        springs = self._names_of(stiffness, ((1, 0, -2), (1, 2, -2)), "stiffness", what)
        dashpots = self._names_of(damping, ((1, 0, -1), (1, 2, -1)), "damping", what)
        if not springs:
            raise ValueError(
                f"{what}: the model declares no parameter of dimension 'stiffness' or 'rotational_stiffness'; "
                "name the parameters that set its stiffness with stiffness=..."
            )
        if set(springs) & set(dashpots):
            raise ValueError(f"{what}: {sorted(set(springs) & set(dashpots))} cannot be both stiffness and damping")

        def scaled(f):
            values = dict(self.values)
            for name in springs:
                values[name] *= f
            for name in dashpots:
                values[name] *= math.sqrt(f)
            return UserStructure(self.model, values, self.g)

        def first(f):
            return float(scaled(f).natural_frequencies()[0])

        now = first(1.0)
        if not now > 0:
            raise ValueError(
                f"{what}: its first natural frequency in full contact is 0 (a coordinate without stiffness)"
            )
        f = (omega_n / now) ** 2  # exact where the springs alone give stiffness
        if math.isclose(first(f), omega_n, rel_tol=1e-12):
            return scaled(f)
        from scipy.optimize import brentq

        def gap(log_f):
            return math.log(first(math.exp(log_f)) / omega_n)

        lo, hi = math.log(f) - 1.0, math.log(f) + 1.0
        for _ in range(60):  # widen the bracket until the first frequency crosses omega_n
            if gap(lo) < 0 < gap(hi):
                break
            lo, hi = lo - 2.0, hi + 2.0
        else:
            raise ValueError(
                f"{what}: scaling {list(springs)} does not bring the first natural frequency to {omega_n:g} rad/s "
                "(it does not depend on them enough); name the parameters that set it with stiffness=..."
            )
        return scaled(math.exp(brentq(gap, lo, hi, xtol=1e-14, rtol=1e-14)))

    def __repr__(self):
        values = ", ".join(f"{k}={v:g}" for k, v in self.values.items())
        return f"UserStructure({self.model.name}: {values}, g={self.g:g})"

    def model_params(self) -> tuple[float, ...]:
        """The model table's parameters: each over its scale, then g / (R p^2) [-]."""
        return self._params

    @property
    def coordinate_scales(self) -> tuple[float, ...]:
        """The scale of each coordinate beside theta: R [m] for a length, 1 for an angle."""
        return tuple(self.R if kind == "length" else 1.0 for _name, kind, _doc in self.model.coordinates)

    def model_terms(self) -> ModelTerms:
        """The structure as the engine sees it (rocking._engine.encoder.ModelTerms)."""
        from ._engine.encoder import ModelTerms

        return ModelTerms(
            self.model.table["name"],
            self._params,
            self.p,
            self.R,
            self.R**2 * self.p**2,
            table=self.model.table,
            library=self.model.library,
            rocking_alpha=self.alpha,
            coordinate_scales=self.coordinate_scales,
            label=self.model.name,
        )


def sweep_cases(
    structures: Sequence[UserStructure],
    excitation: Excitation | Record,
    *,
    impact: ImpactLaw | str = "rigid",
    t_end: float | None = None,
    options: IntegratorOptions | None = None,
    dim: str = "case",
    coords: ArrayLike | None = None,
) -> Cases:
    """Cases for :func:`rocking.sweep.run_sweep`: structures of one user-defined model under one
    excitation (a rocking.excitations object or a record), one case each, in compiled batches
    and cached like every sweep (keyed by the cases and this model's engine build).

    structures : UserStructure objects of one model; excitation : the ground motion;
    t_end : end time [s] (default the end of the excitation plus 20/p of each structure);
    dim, coords : the grid's dimension name and its coordinate values (default 0, 1, ...);
    impact and options are as in :func:`rocking.simulate`. Sweeps of user models run in this
    process or on threads (``Execution(workers=<int>)``): their engine is a library of this process.
    """
    from .sweep import family_cases

    structures = list(structures)
    if not structures or not all(isinstance(s, UserStructure) for s in structures):
        raise ValueError("sweep_cases: structures must be a non-empty sequence of UserStructure objects")
    if len({s.model.digest for s in structures}) != 1:
        raise ValueError("sweep_cases: every structure must be of one generated model (one engine build)")
    return family_cases(
        structures,  # type: ignore[arg-type]  # user structures are structures of their own model
        excitation,
        impact=impact,
        t_end=t_end,
        options=options,
        dim=dim,
        coords=coords,
        one_p=False,
        what="sweep_cases",
    )
