"""The one definition of the engine's interface: array layouts, codes and the model table type.

Python reads and writes the engine's arrays through the names here, and the C
declarations the engine compiles against (appended to ``rocking_kernels.h``) are
generated from the same
definitions by :func:`c_header`, so the two sides cannot drift. The model table
itself (which generated kernel plays which part for each model) comes from
``rocking.generated.models``, written by derive/.
"""

from dataclasses import dataclass

from ..generated import models as _tables

#: Largest state (coordinates and rates) of any model the engine runs [-].
MAX_NX = 16
#: Largest number of parameters of a model [-]: the tower of MAX_NX / 2 - 1 = 7 masses, generated on
#: demand (rocking.ondemand), takes 1 + 3 n + n (n + 1) / 2 = 50 (alpha, the mass, height and
#: stiffness ratios and the upper triangle of its damping matrix).
MAX_PARAMS = 50
#: Largest number of guards of one phase, and of energy terms [-].
MAX_GUARDS = 8
MAX_ENERGY_TERMS = 8
#: Most parameters of a pulse [-] (a vertical pulse's are in the double configuration).
MAX_PULSE_PARAMS = 8
#: Most angles of a pulse (derive.tables.ExcitationSpec.n_angles) [-].
MAX_PULSE_ANGLES = 4
#: Most directions of one run's forward sensitivities [-].
MAX_SENS = 16
#: Work memory of the kernels (doubles and integers); engine.py checks every kernel fits.
WORK = 2048
IWORK = 64


@dataclass(frozen=True)
class Layout:
    """Named slots of one flat array: ``index[name]`` is the first slot of a field of
    ``size[name]`` slots; ``n`` is the length of the array."""

    prefix: str
    index: dict
    size: dict
    n: int

    def __getitem__(self, name):
        return self.index[name]

    def slice(self, name):
        """The slots of a field of several entries."""
        return slice(self.index[name], self.index[name] + self.size[name])


def _layout(prefix, *fields):
    index, size, at = {}, {}, 0
    for field in fields:
        name, count = (field, 1) if isinstance(field, str) else field
        index[name], size[name] = at, count
        at += count
    return Layout(prefix, index, size, at)


#: The double configuration of one simulation.
CFG = _layout(
    "CFG",
    "RESTITUTION",  # r of the `restitution` law [-]
    "OVERTURN_ANGLE",  # |theta| at which the run ends, overturned [rad]
    "RETURN_RATIO",  # back to full contact when the reachable amplitude is below this x alpha [-]
    "CLEARANCE_RATIO",  # the model ends when the mass comes this close (x B) to the pivot's vertical [-]
    "RTOL",
    "ATOL",
    "H_MAX",  # the longest step while the excitation acts [-]
    "H_MAX_FREE",  # the longest step once a pulse has ended [-]
    "TAU_END",
    "TABLE_TAU0",
    "TABLE_DTAU",  # the first sample of a record and its interval [-]
    "TABLE_GAIN",  # the factor on a record's samples (a scaled record shares the unscaled table) [-]
    "ZENO_DTAU",  # impacts closer than this in tau end the rocking [-]
    "SETTLE_MARGIN",  # the settled-demand certificate's relative margin (energy gap, uplift reach) [-]
    "SETTLE_RESIDUAL",  # ... and its margin in multiples of the energy-balance residual so far [-]
    ("PARAMS", MAX_PARAMS),
    ("X0", MAX_NX),
    "V_TABLE_TAU0",
    "V_TABLE_DTAU",  # a vertical record's first sample and its interval [-]
    ("V_EXC", MAX_PULSE_PARAMS),  # a vertical pulse's parameters
)
#: The integer configuration. VERTICAL: the vertical excitation's kind (as EXCITATION; 0 none),
#: V_TABLE_START: where a vertical record's samples start in the run's table (the horizontal
#: record's, if any, before them).
ICFG = _layout(
    "ICFG",
    "MODEL",
    "LAW",
    "EXCITATION",
    "PHASE0",
    "MAX_STEPS",
    "STOP_WHEN_SETTLED",
    "VERTICAL",
    "V_TABLE_START",
    "LANDING",
)
#: How an impact that ends in full contact lands (ICFG_LANDING; rocking.impact.LANDINGS): with the
#: model's contact map (the sticking velocities), or at rest relative to the ground.
LANDINGS = {"contact": 0, "rest": 1}
#: Per output point, beside the state.
AUX = _layout("AUX", "PHASE", "GROUND_WORK", "DAMPING_WORK", "IMPACT_LOSS")
#: One event row.
EV = _layout(
    "EV",
    "KIND",
    "TAU",
    "PHASE_BEFORE",
    "PHASE_AFTER",
    ("X_BEFORE", MAX_NX),
    ("X_AFTER", MAX_NX),
    "ENERGY_BEFORE",
    "ENERGY_AFTER",
    "ANG_MOM_BEFORE",
    "ANG_MOM_AFTER",
    "FLAGS",
)
#: The summary of one simulation.
SUM = _layout(
    "SUM",
    "STATUS",
    "TAU_FINAL",
    "THETA_MAX",
    "TAU_THETA_MAX",
    "OVERTURNED",
    "TAU_OVERTURN",
    "N_IMPACTS",
    "N_UPLIFTS",
    "N_RETURNS",
    "N_STEPS",
    "N_REJECTED",
    "N_ENERGY_GAIN",
    "ENERGY_INITIAL",
    "ENERGY_REST",
    "ENERGY_MAX",
    "GROUND_WORK",
    "DAMPING_WORK",
    "IMPACT_LOSS",
    "RESIDUAL_MAX",
    "N_EVENTS",
    "N_FILLED",
    "PHASE_FINAL",
    "SETTLED",  # 1: the run ended early, its theta_max and overturning certified final
    "TAU_SETTLED",  # when it did [-]
    "TAU_FREE_CONTACT",  # from when on the run was the closed-form free vibration in contact (else -1) [-]
    ("COORD_ABS_MAX", MAX_NX // 2),
    ("TAU_COORD_ABS_MAX", MAX_NX // 2),
    ("X_FINAL", MAX_NX),
    "N_PEAKS",  # with sensitivities: the local extrema of theta the run passed (PEAK rows)
)

#: One direction of a run's forward sensitivities: d(input)/dz of each of the run's inputs.
SEED = _layout(
    "SEED",
    ("PARAMS", MAX_PARAMS),  # the model's parameters (CFG PARAMS) [-]
    "RESTITUTION",  # the impact law's coefficient (CFG RESTITUTION) [-]
    ("EXC", MAX_PULSE_PARAMS),  # a pulse's parameters [-]
    "TABLE_GAIN",
    "TABLE_TAU0",
    "TABLE_DTAU",  # a record's factor, first sample and interval [-]
    ("X0", MAX_NX),  # the initial state [-]
    "LOG_P",  # d ln(p)/dz: tau = p t moves with p, so the output at fixed t has f tau dln(p) added [-]
)
#: The sensitivities' summary of one run, per direction: each coordinate at its largest |value|
#: (signed as |x_i|): where that instant moves (an extremum, an event), d|x_i| there as it moves
#: and d tau of the instant; at a fixed instant (the start, the end), d|x_i| at fixed tau and the
#: rate there (the value at fixed t adds rate tau dln p); then the overturning time and the final
#: state.
SSUM = _layout(
    "SSUM",
    ("COORD", MAX_NX // 2),
    ("COORD_RATE", MAX_NX // 2),
    ("COORD_DTAU", MAX_NX // 2),
    ("COORD_MOVING", MAX_NX // 2),
    "TAU_OVERTURN",  # d tau_overturn (NaN: it did not overturn) [-]
    ("X_FINAL", MAX_NX),  # dx at the end of the run, at fixed tau [-]
    "GROWTH",  # the largest |dx| over the run [-]
    "FLAGS",  # SFLAGS of the run
    "TAU_BREAK",  # the first event after which no derivative exists (grazing, non-smooth), else inf [-]
)
#: One event's sensitivities, per direction: d tau of the event and d of the state after it (as
#: the event moves).
ESV = _layout("ESV", "TAU", ("X_AFTER", MAX_NX), "FLAGS")
#: One peak of theta (then, per direction, d theta and d theta' there) [-].
PEAK = _layout("PEAK", "TAU", "THETA", "THETA_ACC")
#: Bits of the sensitivities' flags: an event whose time is stationary (a grazing impact or
#: uplift), and a transition with no smooth instant (rocking that never developed, a Zeno end).
SFLAGS = {"GRAZING": 1, "NONSMOOTH": 2}

#: Event kinds (an impact that lands in full contact is an impact; its flags say why).
EVENT_KINDS = {"uplift": 1, "impact": 2, "overturn": 4, "aborted_uplift": 5}
#: Bits of an event's flags.
FLAGS = {"INADMISSIBLE": 1, "RETURN": 2, "ZENO": 4, "ENERGY_GAIN": 8}
#: Guard kinds of the model tables (derive.tables.GUARD_KINDS says what each does).
GUARD_KINDS = {"uplift": 1, "impact": 2, "overturn": 3, "peak": 4, "clearance": 5}
#: Status of a run: 0 is success.
STATUS = {
    0: "ok",
    -1: "maximum number of steps reached",
    -2: "step size underflow",
    -3: "non-finite state",
    -4: "the mass reached the vertical through the pivot (|u| -> B)",
    -5: "transitions did not settle at one instant",
    -6: "bad input",
}
STATUS_CODES = {
    "OK": 0,
    "MAX_STEPS": -1,
    "STEP_UNDERFLOW": -2,
    "NONFINITE": -3,
    "SINGULAR": -4,
    "CHAIN": -5,
    "BAD_INPUT": -6,
}

#: The models, laws and excitations, each numbered in the order of its table.
MODELS = {name: i for i, name in enumerate(_tables.MODELS)}
LAWS = {name: i for i, name in enumerate(_tables.LAWS)}
EXCITATIONS = {"none": 0, "table": 1, **{name: 2 + i for i, name in enumerate(_tables.EXCITATIONS)}}

#: The roles of a model's kernels, in the order of the C struct's members.
KERNEL_ROLES = (
    "rocking_rhs",
    "contact_rhs",
    "rocking_energy",
    "contact_energy",
    "rest_energy",
    "rocking_guards",
    "contact_guards",
    "admissibility",
    "return_estimate",
    "angular_momentum",
    "contact_map",
    "settle_potential",
    "uplift_margin",
    "contact_matrix",
    "coordinate_reach",
    # under vertical ground motion: the same rates, powers and uplift guards with gravity g (1 + a_v)
    "rocking_rhs_vertical",
    "contact_rhs_vertical",
    "contact_guards_vertical",
)
#: The forward kernels of a run with sensitivities (build.py generates them from the kernels
#: of the same role without ``_fwd``; NULL in an engine built without them), then per law
#: ``impact_fwd``.
FORWARD_ROLES = (
    "rocking_rhs_fwd",
    "contact_rhs_fwd",
    "rocking_guards_fwd",
    "contact_guards_fwd",
    "contact_map_fwd",
    "contact_matrix_fwd",
)


def _enum(layout):
    items = [f"{layout.prefix}_{name} = {i}" for name, i in layout.index.items()]
    return "enum { " + ", ".join([*items, f"{layout.prefix}_N = {layout.n}"]) + " };"


def _codes(prefix, codes):
    return "enum { " + ", ".join(f"{prefix}_{k.upper()} = {v}" for k, v in codes.items()) + " };"


def c_header(n_models=None, max_kernel_params=MAX_PARAMS):
    """rocking_interface.h: the layouts, codes and table types above, as C; ``n_models`` is the
    length of the model table compiled with it (default: the shipped tables; a user-defined model
    is compiled with a table of its own), ``max_kernel_params`` the longest parameter vector of
    its kernels (the parameters and their hoisted subexpressions) [-]."""
    n_models = len(MODELS) if n_models is None else n_models
    kernels = "\n".join(f"    kernel_fn {role};" for role in (*KERNEL_ROLES, *FORWARD_ROLES))
    return f"""/* The engine's interface, generated from rocking/_engine/layout.py: do not edit. It follows
 * the kernels' declarations in rocking_kernels.h, whose types (casadi_real, casadi_int) it uses. */
#ifndef ROCKING_INTERFACE_H
#define ROCKING_INTERFACE_H
#include <stddef.h>

#define MAX_NX {MAX_NX}
#define MAX_NY (MAX_NX + 2)
#define MAX_PARAMS {MAX_PARAMS}
#define MAX_KERNEL_PARAMS {max_kernel_params}
#define MAX_GUARDS {MAX_GUARDS}
#define MAX_SENS {MAX_SENS}
#define MAX_PULSE_ANGLES {MAX_PULSE_ANGLES}
#define MAX_EXPM (2 * MAX_NX)  /* expm's largest matrix: the sensitivities' [[A, 0], [dA, A]] */
#define MAX_PULSE_PARAMS {MAX_PULSE_PARAMS}
#define MAX_ENERGY_TERMS {MAX_ENERGY_TERMS}
#define WORK {WORK}
#define IWORK {IWORK}
#define N_MODELS {n_models}
#define N_LAWS {len(LAWS)}
#define N_EXCITATIONS {len(EXCITATIONS)}

{_enum(CFG)}
{_enum(ICFG)}
{_enum(AUX)}
{_enum(EV)}
{_enum(SUM)}
{_enum(SEED)}
{_enum(SSUM)}
{_enum(ESV)}
{_enum(PEAK)}
{_codes("EVENT", EVENT_KINDS)}
{_codes("FLAG", FLAGS)}
{_codes("SFLAG", SFLAGS)}
{_codes("GUARD", GUARD_KINDS)}
{_codes("ST", STATUS_CODES)}
enum {{ EXC_NONE = 0, EXC_TABLE = 1, EXC_FIRST_PULSE = 2 }};

typedef int (*kernel_fn)(const casadi_real **, casadi_real **, casadi_int *, casadi_real *, int);

/* One guard of a phase: what happens when it falls through 0. */
typedef struct {{ int kind, pivot, state_index; }} guard_t;

/* One model, as derive/ describes it (rocking.generated.models). */
typedef struct {{
    int nx, nq, n_params, theta_index, n_energy_terms;
{kernels}
    /* params -> the kernels' parameter vector: params, then their parameter-only
     * subexpressions (build.py hoists them out of the kernels); NULL: params itself */
    kernel_fn kernel_params, kernel_params_fwd;  /* and its forward kernel (a build with sensitivities) */
    int n_kernel_params;
    int n_rocking_guards, n_contact_guards, rocking_guards_need_a, contact_guards_need_a;
    guard_t rocking_guard[MAX_GUARDS], contact_guard[MAX_GUARDS];
    kernel_fn impact[N_LAWS], impact_fwd[N_LAWS];
    int full_contact_law[N_LAWS];
    int settle_law[N_LAWS];  /* the laws under which the settled-demand certificate holds */
}} model_t;

/* One pulse with a closed form: acceleration (and velocity) at tau, and its support; the
 * gradient of its acceleration (tau, params) -> (da/dtau, da/dparams) and the forward kernel of
 * its support (params, d params) -> d support, or NULL (an engine built without them); the
 * rates of its n_angles angles (params -> rates), their cosines and sines (tau, params -> trig)
 * and its acceleration from those (tau, trig, params -> a), or NULL (a pulse without angles). */
typedef struct {{
    int n_params; kernel_fn acceleration, support, acceleration_grad, support_fwd;
    int n_angles; kernel_fn rates, trig, of_angles;
}} pulse_t;

extern const model_t rk_models[N_MODELS];
extern const pulse_t rk_pulses[N_EXCITATIONS - EXC_FIRST_PULSE];
#endif
"""
