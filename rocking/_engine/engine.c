/* The event-driven integrator of the rocking models, compiled once per code version.
 *
 * This file holds no physics and knows no model by name. Every piece of physics (the
 * right-hand sides of each phase, the guards, the impact maps and their energy changes,
 * energies, powers, the return-to-contact estimate, the pulses and their supports) is a
 * CasADi function generated from derive/, code-generated to C in rocking_kernels.c, and
 * reached through the model table rk_models[] (rocking_models.c), which engine.py writes
 * from rocking.generated.models. The layouts of the arrays shared with Python are
 * generated from rocking/_engine/layout.py and appended to rocking_kernels.h.
 *
 * What is here: Dormand-Prince 8(5,3) with its continuous extension, event location on the
 * dense output (with a search for excursions that start and end inside one step), and one
 * phase machine: full contact (phase 0) and rocking on corner s (phase s = +1 or -1).
 * The state is y = (x, W, D): the model's state, the work of the ground motion and the
 * energy dissipated by damping. Everything is dimensionless (tau = p t).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "rocking_kernels.h"  /* the kernels, then the interface (rocking/_engine/layout.py) */

#define MAX_CHAIN 8

typedef struct ctx ctx_t;
/* the rates and powers of a phase at (tau, y): rhs_horizontal(), or rhs_vertical() */
typedef void (*rhs_fn)(ctx_t *c, int phase, double tau, const double *y, double *dy);

struct ctx {
    rhs_fn rhs;
    const double *cfg; const long *icfg;
    const double *exc; const double *table; long n_table;
    const model_t *m; const pulse_t *pulse;
    const double *params; double limits[2], restitution;
    int law, exc_kind, nx, nq, ny;
    /* the last ground acceleration evaluated: the last two stages of a step, the guards at its
     * end and the next step's first stage all read it at the same instant */
    double acc_tau, acc_value; int acc_valid;
    double support[2], support_margin;  /* where a pulse acts, in tau */
    const double *raw_params;  /* the model's parameters as given (before the kernels' own vector) */
    double grad_tau, grad[2 + MAX_PULSE_PARAMS]; int grad_valid;  /* pulse_gradient() at grad_tau */
    /* the vertical excitation (v_kind as exc_kind, EXC_NONE: none): gravity acts as g (1 + a_v) */
    int v_kind; const double *v_exc, *v_table; long v_n_table; const pulse_t *v_pulse;
    double v_support[2], v_support_margin, v_acc_tau, v_acc_value; int v_acc_valid;
    /* a pulse with angles (pulse_by_angles): their rates, and their cosines and sines at the
     * anchor ang_tau (the current step's start) once computed */
    double ang_rate[MAX_PULSE_ANGLES], ang_rate_max, ang_tau, ang_cs[2 * MAX_PULSE_ANGLES];
    int n_angles, ang_valid;
    double kernel_params[MAX_KERNEL_PARAMS];  /* the model's kernel_params, when it has that kernel */
    double w[WORK]; casadi_int iw[IWORK];
};

static void call(ctx_t *c, kernel_fn f, const double **arg, double **res) {
    f(arg, res, c->iw, c->w, 0);
}

/* a record's samples (n from tau = t0 every dt) linearly interpolated at tau; 0 outside them */
static inline double table_value(const double *table, long n, double t0, double dt, double tau) {
    double x = (tau - t0) / dt;
    if (x < 0.0 || x > (double)(n - 1)) return 0.0;
    long k = (long)floor(x);
    if (k >= n - 1) return table[n - 1];
    double f = x - (double)k;
    return (1.0 - f) * table[k] + f * table[k + 1];
}

/* a pulse of parameters exc at tau; outside its support (with a margin for the rounding of its
 * ends) it is zero by its definition: no call of its kernel, which would compute both branches
 * of its if_else */
static inline int outside_support(const double *support, double margin, double tau) {
    return tau < support[0] - margin || tau > support[1] + margin;
}

static inline double pulse_value(ctx_t *c, const pulse_t *pulse, const double *exc, const double *support,
                                 double margin, double tau) {
    if (outside_support(support, margin, tau)) return 0.0;
    double a = 0.0, v = 0.0;
    const double *arg[2] = {&tau, exc};
    double *res[2] = {&a, &v};
    call(c, pulse->acceleration, arg, res);
    return a;
}

/* The largest |rate_k (tau - anchor)| [rad] that pulse_by_angles() rotates through; beyond it
 * the angles are taken directly. small_sincos()'s series is exact to rounding below it. */
static const double ROTATION_LIMIT = 0.5;

/* cos d and sin d for |d| <= ROTATION_LIMIT: their Taylor series to d^14 and d^13 (the first
 * terms left out are below 3e-17 there) */
static inline void small_sincos(double d, double *cs, double *sn) {
    double d2 = d * d;
    *sn = d + d * d2 * (-1.0 / 6 + d2 * (1.0 / 120 + d2 * (-1.0 / 5040 + d2 * (1.0 / 362880
          + d2 * (-1.0 / 39916800 + d2 * (1.0 / 6227020800.0))))));
    *cs = 1.0 + d2 * (-0.5 + d2 * (1.0 / 24 + d2 * (-1.0 / 720 + d2 * (1.0 / 40320 + d2 * (-1.0 / 3628800
          + d2 * (1.0 / 479001600 + d2 * (-1.0 / 87178291200.0)))))));
}

/* Inside the support of a pulse with angles: its acceleration from the cosines and sines of
 * its angles at tau, each rotated from the anchor (angle addition: no sin or cos of the stage
 * times, which cost a third of a sweep's instructions), or taken directly where tau is too far
 * from the anchor. The anchor is the step's start, so a value depends on tau and the step only,
 * not on which other instants were evaluated before it. */
static double pulse_by_angles(ctx_t *c, double tau) {
    double cs[2 * MAX_PULSE_ANGLES], d = tau - c->ang_tau;
    if (c->ang_rate_max * fabs(d) <= ROTATION_LIMIT) {
        if (!c->ang_valid) {
            const double *arg[2] = {&c->ang_tau, c->exc};
            double *res[1] = {c->ang_cs};
            call(c, c->pulse->trig, arg, res);
            c->ang_valid = 1;
        }
        for (int k = 0; k < c->n_angles; k++) {
            double cd, sd, ca = c->ang_cs[2 * k], sa = c->ang_cs[2 * k + 1];
            small_sincos(c->ang_rate[k] * d, &cd, &sd);
            cs[2 * k] = ca * cd - sa * sd; cs[2 * k + 1] = sa * cd + ca * sd;
        }
    } else {
        const double *arg[2] = {&tau, c->exc};
        double *res[1] = {cs};
        call(c, c->pulse->trig, arg, res);
    }
    double a = 0.0;
    const double *arg[3] = {&tau, cs, c->exc};
    double *res[1] = {&a};
    call(c, c->pulse->of_angles, arg, res);
    return a;
}

/* the anchor of pulse_by_angles(): a step's start */
static inline void anchor_angles(ctx_t *c, double tau) {
    if (c->ang_tau != tau) { c->ang_tau = tau; c->ang_valid = 0; }
}

/* ground acceleration over g at tau: a record's samples linearly interpolated, or a pulse
 * (inlined into accel(), as it was before the vertical channel shared its pieces) */
static inline __attribute__((always_inline)) double accel_uncached(ctx_t *c, double tau) {
    if (c->exc_kind == EXC_TABLE)
        return c->cfg[CFG_TABLE_GAIN] * table_value(c->table, c->n_table, c->cfg[CFG_TABLE_TAU0], c->cfg[CFG_TABLE_DTAU], tau);
    if (c->pulse == NULL) return 0.0;
    if (c->n_angles > 0) return outside_support(c->support, c->support_margin, tau) ? 0.0 : pulse_by_angles(c, tau);
    return pulse_value(c, c->pulse, c->exc, c->support, c->support_margin, tau);
}

/* the vertical ground acceleration over g at tau (upwards), as accel() the horizontal one */
static double accel_vertical(ctx_t *c, double tau) {
    if (!(c->v_acc_valid && tau == c->v_acc_tau)) {
        double av = 0.0;
        if (c->v_kind == EXC_TABLE)
            av = table_value(c->v_table, c->v_n_table, c->cfg[CFG_V_TABLE_TAU0], c->cfg[CFG_V_TABLE_DTAU], tau);
        else if (c->v_pulse != NULL)
            av = pulse_value(c, c->v_pulse, c->v_exc, c->v_support, c->v_support_margin, tau);
        c->v_acc_value = av; c->v_acc_tau = tau; c->v_acc_valid = 1;
    }
    return c->v_acc_value;
}

static double accel(ctx_t *c, double tau) {
    if (!(c->acc_valid && tau == c->acc_tau)) {
        c->acc_value = accel_uncached(c, tau); c->acc_tau = tau; c->acc_valid = 1;
    }
    return c->acc_value;
}

static int rocking(int phase) { return phase != 0; }

/* the rates and powers under vertical ground motion: the kernels of gravity g (1 + a_v) */
static void rhs_vertical(ctx_t *c, int phase, double tau, const double *y, double *dy) {
    double a = accel(c, tau), av = accel_vertical(c, tau), s = (double)phase;
    double *res[2] = {dy, dy + c->nx};
    if (rocking(phase)) {
        const double *arg[5] = {y, &s, c->params, &a, &av};
        call(c, c->m->rocking_rhs_vertical, arg, res);
    } else {
        const double *arg[4] = {y, c->params, &a, &av};
        call(c, c->m->contact_rhs_vertical, arg, res);
    }
}

/* the rates and powers under horizontal ground motion only */
/* The rates and powers of `phase` at y under the ground acceleration a: the rates, then the two
 * powers (ground, damping) in place (every kernel writes all of its outputs: build.py makes
 * them dense; copying the powers over stalled on store forwarding) */
static inline __attribute__((always_inline)) void rhs_with(ctx_t *c, int phase, const double *y, double a,
                                                           double *dy) {
    double s = (double)phase, *res[2] = {dy, dy + c->nx};
    if (rocking(phase)) {
        const double *arg[4] = {y, &s, c->params, &a};
        call(c, c->m->rocking_rhs, arg, res);
    } else {
        const double *arg[3] = {y, c->params, &a};
        call(c, c->m->contact_rhs, arg, res);
    }
}

static void rhs_horizontal(ctx_t *c, int phase, double tau, const double *y, double *dy) {
    rhs_with(c, phase, y, accel(c, tau), dy);
}

static double energy(ctx_t *c, int phase, const double *y) {
    double e[MAX_ENERGY_TERMS] = {0}, s = (double)phase, total = 0.0;
    double *res[1] = {e};
    if (rocking(phase)) {
        const double *arg[3] = {y, &s, c->params};
        call(c, c->m->rocking_energy, arg, res);
    } else {
        const double *arg[2] = {y, c->params};
        call(c, c->m->contact_energy, arg, res);
    }
    for (int i = 0; i < c->m->n_energy_terms; i++) total += e[i];
    return total;
}

/* angular momentum about corner k (+1 right, -1 left); 0 for a model without that kernel */
static double ang_mom(ctx_t *c, int phase, const double *y, int k) {
    if (c->m->angular_momentum == NULL) return 0.0;
    double L[2], s = (double)(rocking(phase) ? phase : -k), x[MAX_NX];
    memcpy(x, y, sizeof(double) * c->nx);
    if (!rocking(phase)) { x[c->m->theta_index] = 0.0; x[c->m->theta_index + c->nq] = 0.0; }
    const double *arg[3] = {x, &s, c->params};
    double *res[1] = {L};
    call(c, c->m->angular_momentum, arg, res);
    return k > 0 ? L[0] : L[1];
}

static const guard_t *guard_info(ctx_t *c, int phase, int k) {
    return rocking(phase) ? &c->m->rocking_guard[k] : &c->m->contact_guard[k];
}

/* the guards of a phase; each acts when it falls from > 0 to <= 0. Returns how many. */
static int indicators(ctx_t *c, int phase, double tau, const double *y, double *g) {
    double *res[1] = {g};
    if (rocking(phase)) {
        double s = (double)phase, a = c->m->rocking_guards_need_a ? accel(c, tau) : 0.0;
        const double *arg[5] = {y, &s, c->params, &a, c->limits};
        call(c, c->m->rocking_guards, arg, res);
        return c->m->n_rocking_guards;
    }
    if (c->m->n_contact_guards == 0) return 0;
    if (c->v_kind != EXC_NONE) {  /* the uplift guards under gravity g (1 + a_v) */
        double a = accel(c, tau), av = accel_vertical(c, tau);
        const double *arg[4] = {y, c->params, &a, &av};
        call(c, c->m->contact_guards_vertical, arg, res);
        return c->m->n_contact_guards;
    }
    double a = c->m->contact_guards_need_a ? accel(c, tau) : 0.0;
    const double *arg[3] = {y, c->params, &a};
    call(c, c->m->contact_guards, arg, res);
    return c->m->n_contact_guards;
}

/* --- Dormand-Prince 8(5,3) (Hairer's DOP853) -------------------------------------
 * Twelve stages of order 8 with the combined 5th/3rd-order error estimate, and the
 * continuous extension of order 7 from three more stages, computed only where the dense
 * output is read inside the step (events, extrema, output points). The coefficients are
 * Hairer's, as SciPy's solve_ivp (DOP853) prints them. */
static const double RK8_C[16] = {0.0, 0.05260015195876773, 0.0789002279381516, 0.1183503419072274, 0.2816496580927726, 0.3333333333333333, 0.25, 0.3076923076923077, 0.6512820512820513, 0.6, 0.8571428571428571, 1.0, 1.0, 0.1, 0.2, 0.7777777777777778};
static const double RK8_A[16][16] = {
    {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {0.05260015195876773, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {0.0197250569845379, 0.0591751709536137, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {0.02958758547680685, 0.0, 0.08876275643042054, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {0.2413651341592667, 0.0, -0.8845494793282861, 0.924834003261792, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {0.037037037037037035, 0.0, 0.0, 0.17082860872947386, 0.12546768756682242, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {0.037109375, 0.0, 0.0, 0.17025221101954405, 0.06021653898045596, -0.017578125, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {0.03709200011850479, 0.0, 0.0, 0.17038392571223998, 0.10726203044637328, -0.015319437748624402, 0.008273789163814023, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {0.6241109587160757, 0.0, 0.0, -3.3608926294469414, -0.868219346841726, 27.59209969944671, 20.154067550477894, -43.48988418106996, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {0.47766253643826434, 0.0, 0.0, -2.4881146199716677, -0.590290826836843, 21.230051448181193, 15.279233632882423, -33.28821096898486, -0.020331201708508627, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {-0.9371424300859873, 0.0, 0.0, 5.186372428844064, 1.0914373489967295, -8.149787010746927, -18.52006565999696, 22.739487099350505, 2.4936055526796523, -3.0467644718982196, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {2.273310147516538, 0.0, 0.0, -10.53449546673725, -2.0008720582248625, -17.9589318631188, 27.94888452941996, -2.8589982771350235, -8.87285693353063, 12.360567175794303, 0.6433927460157636, 0.0, 0.0, 0.0, 0.0, 0.0},
    {0.054293734116568765, 0.0, 0.0, 0.0, 0.0, 4.450312892752409, 1.8915178993145003, -5.801203960010585, 0.3111643669578199, -0.1521609496625161, 0.20136540080403034, 0.04471061572777259, 0.0, 0.0, 0.0, 0.0},
    {0.056167502283047954, 0.0, 0.0, 0.0, 0.0, 0.0, 0.25350021021662483, -0.2462390374708025, -0.12419142326381637, 0.15329179827876568, 0.00820105229563469, 0.007567897660545699, -0.008298, 0.0, 0.0, 0.0},
    {0.03183464816350214, 0.0, 0.0, 0.0, 0.0, 0.028300909672366776, 0.053541988307438566, -0.05492374857139099, 0.0, 0.0, -0.00010834732869724932, 0.0003825710908356584, -0.00034046500868740456, 0.1413124436746325, 0.0, 0.0},
    {-0.42889630158379194, 0.0, 0.0, 0.0, 0.0, -4.697621415361164, 7.683421196062599, 4.06898981839711, 0.3567271874552811, 0.0, 0.0, 0.0, -0.0013990241651590145, 2.9475147891527724, -9.15095847217987, 0.0}};
static const double RK8_B[12] = {0.054293734116568765, 0.0, 0.0, 0.0, 0.0, 4.450312892752409, 1.8915178993145003, -5.801203960010585, 0.3111643669578199, -0.1521609496625161, 0.20136540080403034, 0.04471061572777259};
static const double RK8_E3[13] = {-0.18980075407240762, 0.0, 0.0, 0.0, 0.0, 4.450312892752409, 1.8915178993145003, -5.801203960010585, -0.4226823213237919, -0.1521609496625161, 0.20136540080403034, 0.02265179219836082, 0.0};
static const double RK8_E5[13] = {0.01312004499419488, 0.0, 0.0, 0.0, 0.0, -1.2251564463762044, -0.4957589496572502, 1.6643771824549864, -0.35032884874997366, 0.3341791187130175, 0.08192320648511571, -0.022355307863886294, 0.0};
static const double RK8_D[4][16] = {
    {-8.428938276109013, 0.0, 0.0, 0.0, 0.0, 0.5667149535193777, -3.0689499459498917, 2.38466765651207, 2.117034582445028, -0.871391583777973, 2.2404374302607883, 0.6315787787694688, -0.08899033645133331, 18.148505520854727, -9.194632392478356, -4.436036387594894},
    {10.427508642579134, 0.0, 0.0, 0.0, 0.0, 242.28349177525817, 165.20045171727028, -374.5467547226902, -22.113666853125306, 7.733432668472264, -30.674084731089398, -9.332130526430229, 15.697238121770845, -31.139403219565178, -9.35292435884448, 35.81684148639408},
    {19.985053242002433, 0.0, 0.0, 0.0, 0.0, -387.0373087493518, -189.17813819516758, 527.8081592054236, -11.57390253995963, 6.8812326946963, -1.0006050966910838, 0.7777137798053443, -2.778205752353508, -60.19669523126412, 84.32040550667716, 11.99229113618279},
    {-25.69393346270375, 0.0, 0.0, 0.0, 0.0, -154.18974869023643, -231.5293791760455, 357.6391179106141, 93.40532418362432, -37.45832313645163, 104.0996495089623, 29.8402934266605, -43.53345659001114, 96.32455395918828, -39.17726167561544, -149.72683625798564}};

/* the fraction of the error that the last accepted step predicts for the next, below which a
 * step's own estimate is not trusted to grow the next step (h_next in rk_simulate) */
static const double ERR_FLOOR = 0.5;

static const int RK8_STAGES = 12;  /* the stages of a step; 13 with f at its end, 16 with the dense output's */

typedef struct {
    ctx_t *c; int phase, ny, full;
    double tau0, h, y0[MAX_NY], k[16][MAX_NY], r[7][MAX_NY];  /* k: the 16 stages */
    struct sens *sn;  /* a run with sensitivities: S's dense output is completed with x's (else NULL) */
} dense_t;

/* out[i] = the sum over the stages j[0..n) of w[j] k[j][i], added in the order of the stages,
 * one register per entry. Inlined at each call with its row's stages spelled out (ROW below),
 * so that the weights and stages are constants of the code: no index tables, no zero terms. */
static inline __attribute__((always_inline)) void row_sums(const double *w, const int *j, int n,
                                                           double (*k)[MAX_NY], int ny, double *out) {
    for (int i = 0; i < ny; i++) {
        double sum = 0.0;
        for (int m = 0; m < n; m++) sum += w[j[m]] * k[j[m]][i];
        out[i] = sum;
    }
}

/* row_sums of the weights w over the stages listed (those where w is not 0) */
#define STAGES(...) (const int[]){__VA_ARGS__}, (int)(sizeof((const int[]){__VA_ARGS__}) / sizeof(int))
#define ROW(w, out, ...) row_sums(w, STAGES(__VA_ARGS__), k, ny, out)

/* stage s of a step: its argument y0 + h sum_j a[s][j] k[j], then k[s] = f there */
#define STAGE(s, ...)                                                      \
    do {                                                                   \
        ROW(RK8_A[s], yt, __VA_ARGS__);                                    \
        for (int i_ = 0; i_ < ny; i_++) yt[i_] = y0[i_] + h * yt[i_];      \
        c->rhs(c, phase, tau0 + RK8_C[s] * h, yt, k[s]);                   \
    } while (0)

static void sens_dense_complete(dense_t *d);

/* the three extra stages and the coefficients of the 7th-order interpolant */
static void dense_complete(dense_t *d) {
    if (d->full) return;
    if (d->sn != NULL) { sens_dense_complete(d); return; }
    ctx_t *c = d->c;
    int ny = d->ny, phase = d->phase;
    double yt[MAX_NY], acc[MAX_NY], (*k)[MAX_NY] = d->k, *y0 = d->y0, h = d->h, tau0 = d->tau0;
    STAGE(13, 0, 6, 7, 8, 9, 10, 11, 12);
    STAGE(14, 0, 5, 6, 7, 10, 11, 12, 13);
    STAGE(15, 0, 5, 6, 7, 8, 12, 13, 14);
    for (int m = 0; m < 4; m++) {
        ROW(RK8_D[m], acc, 0, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
        for (int i = 0; i < ny; i++) d->r[3 + m][i] = h * acc[i];
    }
    d->full = 1;
}

static double dense_component(dense_t *d, double tau, int i) {
    dense_complete(d);
    double x = (tau - d->tau0) / d->h, x1 = 1.0 - x, (*r)[MAX_NY] = d->r;
    return d->y0[i] + x * (r[0][i] + x1 * (r[1][i] + x * (r[2][i] + x1 * (r[3][i] + x * (r[4][i]
        + x1 * (r[5][i] + x * r[6][i]))))));
}

/* the first n entries of the state at tau (the guards need the model's state only, not W, D) */
static void dense_eval_n(dense_t *d, double tau, double *y, int n) {
    dense_complete(d);
    double x = (tau - d->tau0) / d->h, x1 = 1.0 - x, (*r)[MAX_NY] = d->r;
    for (int i = 0; i < n; i++)
        y[i] = d->y0[i] + x * (r[0][i] + x1 * (r[1][i] + x * (r[2][i] + x1 * (r[3][i] + x * (r[4][i]
            + x1 * (r[5][i] + x * r[6][i]))))));
}

/* the cubic Hermite interpolant of the step's ends (values and rates): no extra stage; used
 * just inside the ends, where it agrees with the solution to within rounding */
static void hermite_eval_n(dense_t *d, double tau, double *y, int n) {
    double x = (tau - d->tau0) / d->h, x1 = 1.0 - x;
    for (int i = 0; i < n; i++)
        y[i] = d->y0[i] + x * (d->r[0][i] + x1 * (d->r[1][i] + x * d->r[2][i]));
}

static void dense_eval(dense_t *d, double tau, double *y) { dense_eval_n(d, tau, y, d->ny); }

/* The rate d(y)/d(tau) of the first n entries of the dense output at tau: its polynomial's
 * derivative (forward mode through the nested form), no kernel call */
static void dense_rate_n(dense_t *d, double tau, double *dy, int n) {
    dense_complete(d);
    double x = (tau - d->tau0) / d->h, x1 = 1.0 - x, (*r)[MAX_NY] = d->r;
    for (int i = 0; i < n; i++) {
        double v = r[5][i] + x * r[6][i], dv = r[6][i];
        double w = r[4][i] + x1 * v, dw = -v + x1 * dv;
        v = r[3][i] + x * w; dv = w + x * dw;
        w = r[2][i] + x1 * v; dw = -v + x1 * dv;
        v = r[1][i] + x * w; dv = w + x * dw;
        w = r[0][i] + x1 * v; dw = -v + x1 * dv;
        dy[i] = (w + x * dw) / d->h;
    }
}

/* The start of an attempted step from (tau, y) with k1 = f(tau, y), the plain one or the fused
 * one with sensitivities: the dense output's record of it, and the anchor of a pulse's angles */
static inline __attribute__((always_inline)) void begin_step(ctx_t *c, dense_t *d, int phase, double tau, double h,
                                                             const double *y, const double *k1, int ny) {
    d->c = c; d->phase = phase; d->ny = ny; d->full = 0; d->tau0 = tau; d->h = h;
    anchor_angles(c, tau);
    memcpy(d->y0, y, sizeof(double) * ny);
    memcpy(d->k[0], k1, sizeof(double) * ny);
}

/* One attempted step from (tau, y) with k1 = f(tau, y): y1 and the error norm; if the step is
 * accepted (norm <= 1), also k13 = f(tau+h, y1), which the error does not need, so a rejected
 * step spares that stage. d keeps the stages for the dense output. Inlined with ny a constant
 * of the call (rk_step below), so that every loop over the state has a known length. */
static inline __attribute__((always_inline)) double rk_step_n(ctx_t *c, int phase, double tau, double h,
                                                             const double *y, const double *k1, double *y1,
                                                             double *k13, dense_t *d, const int ny) {
    int i;
    double yt[MAX_NY], (*k)[MAX_NY] = d->k, *y0 = d->y0, tau0 = tau;
    begin_step(c, d, phase, tau, h, y, k1, ny);
    STAGE(1, 0);
    STAGE(2, 0, 1);
    STAGE(3, 0, 2);
    STAGE(4, 0, 2, 3);
    STAGE(5, 0, 3, 4);
    STAGE(6, 0, 3, 4, 5);
    STAGE(7, 0, 3, 4, 5, 6);
    STAGE(8, 0, 3, 4, 5, 6, 7);
    STAGE(9, 0, 3, 4, 5, 6, 7, 8);
    STAGE(10, 0, 3, 4, 5, 6, 7, 8, 9);
    STAGE(11, 0, 3, 4, 5, 6, 7, 8, 9, 10);
    double acc[MAX_NY], a5[MAX_NY], a3[MAX_NY];
    ROW(RK8_B, acc, 0, 5, 6, 7, 8, 9, 10, 11);
    for (i = 0; i < ny; i++) y1[i] = y[i] + h * acc[i];
    ROW(RK8_E5, a5, 0, 5, 6, 7, 8, 9, 10, 11);
    ROW(RK8_E3, a3, 0, 5, 6, 7, 8, 9, 10, 11);
    double rtol = c->cfg[CFG_RTOL], atol = c->cfg[CFG_ATOL], e5 = 0.0, e3 = 0.0, err = 0.0;
    for (i = 0; i < ny; i++) {
        double sc = atol + rtol * fmax(fabs(y[i]), fabs(y1[i]));
        e5 += (a5[i] / sc) * (a5[i] / sc); e3 += (a3[i] / sc) * (a3[i] / sc);
    }
    if (!(e5 == 0.0 && e3 == 0.0)) err = fabs(h) * e5 / sqrt((e5 + 0.01 * e3) * ny);
    if (!(err <= 1.0)) return err;  /* rejected (or not finite) */
    c->rhs(c, phase, tau + h, y1, k[RK8_STAGES]);
    memcpy(k13, k[RK8_STAGES], sizeof(double) * ny);
    for (i = 0; i < ny; i++) {
        double dy = y1[i] - y[i];
        d->r[0][i] = dy; d->r[1][i] = h * k1[i] - dy; d->r[2][i] = 2.0 * dy - h * (k1[i] + k13[i]);
    }
    return err;
}

/* rk_step_n for the state sizes of the shipped models (the flexible structure's 6, the rigid
 * models' 4), and any other size */
static double rk_step(ctx_t *c, int phase, double tau, double h, const double *y, const double *k1,
                      double *y1, double *k13, dense_t *d) {
    switch (c->ny) {
    case 6: return rk_step_n(c, phase, tau, h, y, k1, y1, k13, d, 6);
    case 4: return rk_step_n(c, phase, tau, h, y, k1, y1, k13, d, 4);
    case 8: return rk_step_n(c, phase, tau, h, y, k1, y1, k13, d, 8);
    case 10: return rk_step_n(c, phase, tau, h, y, k1, y1, k13, d, 10);
    default: return rk_step_n(c, phase, tau, h, y, k1, y1, k13, d, c->ny);
    }
}

/* Illinois regula falsi, shared by the searches below: a bracket [a, b] with its values (or
 * slopes) fa, fb of opposite signs, and the side that moved last. */
typedef struct { double a, fa, b, fb; int side; } bracket_t;

/* The secant's zero in the bracket, or its middle where rounding puts it outside. */
static double secant_point(const bracket_t *br) {
    double m = (br->a * br->fb - br->b * br->fa) / (br->fb - br->fa);
    return m > br->a && m < br->b ? m : 0.5 * (br->a + br->b);
}

/* The bracket with the value fm at m: m replaces a (to_a: fm has fa's sign) or b; the end that
 * stays has its value halved when the same end moved twice (Illinois). */
static void narrow(bracket_t *br, double m, double fm, int to_a) {
    if (to_a) {
        br->a = m; br->fa = fm;
        if (br->side == 1) br->fb *= 0.5;
        br->side = 1;
    } else {
        br->b = m; br->fb = fm;
        if (br->side == -1) br->fa *= 0.5;
        br->side = -1;
    }
}

/* Root of indicator `which` on the dense output between ta (value ga > 0) and tb (gb <= 0). */
static double locate(ctx_t *c, int phase, dense_t *d, int which, double ta, double ga, double tb,
                     double gb) {
    double y[MAX_NY], g[MAX_GUARDS];
    bracket_t br = {ta, ga, tb, gb, 0};
    for (int it = 0; it < 100 && br.b - br.a > 1e-14 * fmax(1.0, fabs(br.b)); it++) {
        double tm = secant_point(&br);
        dense_eval_n(d, tm, y, c->nx);
        indicators(c, phase, tm, y, g);
        narrow(&br, tm, g[which], g[which] > 0.0);
    }
    return br.b; /* the first point known to be at or past the crossing */
}

static double indicator_at(ctx_t *c, int phase, dense_t *d, int k, double t) {
    const guard_t *info = guard_info(c, phase, k);
    if (info->state_index >= 0)  /* s x_i: read straight off the dense output */
        return phase * dense_component(d, t, info->state_index);
    double y[MAX_NY], g[MAX_GUARDS];
    dense_eval_n(d, t, y, c->nx);
    indicators(c, phase, t, y, g);
    return g[k];
}

/* The guards just inside both ends of a step (t0 + delta, t1 - delta), for the slope tests of
 * hidden_dip(): evaluated once per step for all the guards that need their kernel. */
typedef struct { double delta, g[2][MAX_GUARDS]; int have, interior; } near_ends_t;

/* the model's state at t for the near-end tests: the Hermite of the step's ends next to them,
 * the full dense output for a sub-interval inside the step */
static void near_state(dense_t *d, double t, double *y, int n, const near_ends_t *near) {
    if (near->interior) dense_eval_n(d, t, y, n); else hermite_eval_n(d, t, y, n);
}

static double near_end(ctx_t *c, int phase, dense_t *d, int k, double t0, double t1, int end,
                       near_ends_t *near) {
    double t = end ? t1 - near->delta : t0 + near->delta;
    int index = guard_info(c, phase, k)->state_index;
    if (index >= 0) { double y[MAX_NY]; near_state(d, t, y, index + 1, near); return phase * y[index]; }
    if (!near->have) {
        double y[MAX_NY];
        for (int e = 0; e < 2; e++) {
            double te = e ? t1 - near->delta : t0 + near->delta;
            near_state(d, te, y, c->nx, near);
            indicators(c, phase, te, y, near->g[e]);
        }
        near->have = 1;
    }
    return near->g[end][k];
}

/* A lower bound of a convex function on [a, b] from its values ga, gb and slopes sa < 0 < sb
 * (differences over delta) at the ends: the value where the two tangents meet; -inf where they
 * do not meet inside the interval (the function is not convex there). */
static double tangent_floor(double a, double ga, double sa, double b, double gb, double sb, double delta) {
    double w = b - a, u = (delta * (gb - ga) - sb * w) / (sa - sb);  /* the meeting point - a */
    return u >= 0.0 && u <= w ? ga + sa * u / delta : -INFINITY;
}

/* An excursion of indicator k below zero that starts and ends inside one step (both ends
 * positive): found through the minimum between the ends, where the slope changes sign.
 * Returns 1 with a point *tb whose value *gb <= 0 if there is one. */
static int hidden_dip(ctx_t *c, int phase, dense_t *d, int k, double t0, double g0, double t1,
                      double g1, double *tb, double *gb, near_ends_t *near) {
    double h = t1 - t0, delta = near->delta;
    double s0 = near_end(c, phase, d, k, t0, t1, 0, near) - g0;
    double s1 = g1 - near_end(c, phase, d, k, t0, t1, 1, near);
    if (!(s0 < 0.0 && s1 > 0.0)) return 0;  /* no interior minimum */
    /* the minimum, where the slope (a difference over delta: < 0 at a, > 0 at b) changes sign,
     * by Illinois regula falsi on the slope: a handful of guard evaluations where bisection
     * took forty; a point of the search with the guard <= 0 is a dip */
    bracket_t br = {t0, s0, t1, s1, 0};
    double ga = g0, sa = s0, gb_ = g1, sb = s1;  /* the guard and its slope at the bracket's ends */
    for (int it = 0; it < 40 && br.b - br.a > 1e-6 * h; it++) {
        double m = secant_point(&br), gm = indicator_at(c, phase, d, k, m);
        if (gm <= 0.0) { *tb = m; *gb = gm; return 1; }
        double sm = indicator_at(c, phase, d, k, m + delta) - gm;
        narrow(&br, m, sm, sm < 0.0);
        if (sm < 0.0) { ga = gm; sa = sm; } else { gb_ = gm; sb = sm; }
        /* no dip once the guard is bounded above 0 on the bracket: after two narrowings the
         * bracket holds only the minimum's neighbourhood, where the guard is convex, and its
         * tangents at the ends bound it from below */
        if (it >= 1 && tangent_floor(br.a, ga, sa, br.b, gb_, sb, delta) > 0.0) return 0;
    }
    return 0;
}

/* Guard k at the probes tau + h j / PROBES (j = 1 .. PROBES - 1; entry 0 unused) of a step that
 * starts on the guard's boundary. */
static const int PROBES = 8;  /* the arrays of probes below hold PROBES + 1 */
static void probe(ctx_t *c, int phase, dense_t *d, int k, double tau, double h, double *gt) {
    double y[MAX_NY], g[MAX_GUARDS];
    gt[0] = 0.0;
    for (int j = 1; j < PROBES; j++) {
        double tj = tau + h * j / PROBES;
        dense_eval_n(d, tj, y, c->nx);
        indicators(c, phase, tj, y, g);
        gt[j] = g[k];
    }
}

/* A step that starts on guard k's boundary and ends with it positive: whether the guard, once
 * positive at a probe, comes back to <= 0 before the end (at a probe, or in a dip between two).
 * Returns 1 with the bracket (ta, ga > 0), (tb, gb <= 0) for locate(). */
static int excursion_end(ctx_t *c, int phase, dense_t *d, int k, double tau, double h, double g_end,
                         double *ta, double *ga, double *tb, double *gb, double delta) {
    double gt[9];
    probe(c, phase, d, k, tau, h, gt);
    gt[PROBES] = g_end;
    int j0 = 1;
    while (j0 < PROBES && !(gt[j0] > 0.0)) j0++;
    if (j0 == PROBES) return 0;  /* positive only at the end: it became positive, no crossing */
    for (int j = j0 + 1; j <= PROBES; j++) {
        double tl = tau + h * (j - 1) / PROBES, tr = j == PROBES ? tau + h : tau + h * j / PROBES;
        if (gt[j] <= 0.0) { *ta = tl; *ga = gt[j - 1]; *tb = tr; *gb = gt[j]; return 1; }
        near_ends_t inner = {delta, {{0}}, 0, 1};
        if (hidden_dip(c, phase, d, k, tl, gt[j - 1], tr, gt[j], tb, gb, &inner)) {
            *ta = tl; *ga = gt[j - 1]; return 1;
        }
    }
    return 0;
}

typedef struct sens sens_t;

typedef struct {
    const double *out_tau; long n_out; double *out_y; double *out_aux;
    double *ev; long ev_cap; double *sum;
    long filled;
    double E0, E_rest, L_total;
    sens_t *sn;  /* the forward sensitivities, or NULL (a plain run) */
} out_t;

/* --- Forward sensitivities ---------------------------------------------------------------
 * S = dx/dz along each of k directions: a seed of the run's inputs z (the model's parameters,
 * the restitution, a pulse's parameters, a record's gain and time axis, the initial state; the
 * SEED layout). S follows the variational equations S' = f_x S + f_z through the forward kernels
 * build.py generates from the model's own, integrated on the steps and stages of x (outside the
 * error control: the run itself is the plain run), and jumps at every event, whose time moves by
 * dtau = -(g_x S + g_z) / (g_x f + g_tau): S+ = R_x (S- + f- dtau) + R_z - f+ dtau for the map R
 * applied there (the identity at an uplift). */
struct sens {
    int k;                                /* directions */
    const double *seed;                   /* k rows of SEED_N */
    double S[MAX_SENS][MAX_NX];           /* at the current (tau, y) */
    double S0[MAX_SENS][MAX_NX], S1[MAX_SENS][MAX_NX];  /* at the start and the end of the step */
    double K[16][MAX_SENS][MAX_NX], r[7][MAX_SENS][MAX_NX];  /* the step's stages, its dense output */
    int full;                             /* the dense output's three extra stages are there */
    double tau_sel;                       /* the middle of the last step: a record's interval there */
    double *ssum;                         /* k rows of SSUM_N */
    double *ev; long ev_cap;              /* per event row, k rows of ESV_N */
    double *out;                          /* per output row, k rows of nx */
    double *peaks; long peak_cap, n_peaks;  /* rows of PEAK_N + 2 k */
    double ev_dtau[MAX_SENS], ev_after[MAX_SENS][MAX_NX];  /* of the event about to be logged */
    int kink_passed[4];                   /* sens_kinks: the kinks the run has passed */
    /* d(kernels' parameter vector)/dz of each direction: the forward kernels read the hoisted
     * vector as the plain ones do (sin(alpha) and the like once per run, not per call) */
    double dkp[MAX_SENS][MAX_KERNEL_PARAMS];
    int ev_flags, flags;
    double tau_break;                     /* the first event after which no derivative exists (else inf) */
    double growth[MAX_SENS];              /* the largest |S| so far */
    /* the free vibration in full contact: dA/dz of each direction, and the blocks of
     * exp([[A, 0], [dA, A]] dt) for the last dt: S <- F x + E S */
    double dA[MAX_SENS][MAX_NX * MAX_NX], F[MAX_SENS][MAX_NX * MAX_NX], E[MAX_NX * MAX_NX];
};

/* an event whose time is this close to stationary (|g'| below this times its scale) grazes */
static const double GRAZING = 1e-6;

static const double ZEROS[MAX_KERNEL_PARAMS + MAX_PARAMS + MAX_NX] = {0};

/* the interval k of a record's samples that holds tau_sel (the step's middle), or -1 where the
 * step is before its first sample or after its last (the steps end at both) */
static long table_interval(ctx_t *c, double tau_sel) {
    double x = (tau_sel - c->cfg[CFG_TABLE_TAU0]) / c->cfg[CFG_TABLE_DTAU];
    if (c->n_table < 2 || x < 0.0 || x > (double)(c->n_table - 1)) return -1;
    long k = (long)floor(x);
    return k > c->n_table - 2 ? c->n_table - 2 : k;
}

/* Whether the pulse acts on the step whose middle is tau_sel: the steps end at the ends of its
 * support, so each lies inside or outside it, and a derivative at a step's end is the one on its
 * side (at the end of the support, the one inside would act on the whole next step's first stage) */
static int pulse_acts(const ctx_t *c, double tau_sel) {
    return c->pulse != NULL && tau_sel >= c->support[0] && tau_sel <= c->support[1];
}

/* (a, da/dtau, da/dparams) of the pulse at tau: one kernel call for the value and every
 * direction's derivative (kept for tau) */
static const double *pulse_gradient(ctx_t *c, double tau) {
    if (!(c->grad_valid && tau == c->grad_tau)) {
        const double *arg[2] = {&tau, c->exc};
        double *res[1] = {c->grad};
        call(c, c->pulse->acceleration_grad, arg, res);
        c->grad_tau = tau; c->grad_valid = 1;
    }
    return c->grad;
}

/* d(a)/dz along `seed` at tau [-], on the step whose middle is tau_sel */
static double accel_seed(ctx_t *c, const double *seed, double tau, double tau_sel) {
    if (c->exc_kind == EXC_TABLE) {
        double t0 = c->cfg[CFG_TABLE_TAU0], dt = c->cfg[CFG_TABLE_DTAU], x = (tau - t0) / dt;
        long k = table_interval(c, tau_sel);
        if (k < 0) return 0.0;
        double f = x - (double)k, value = (1.0 - f) * c->table[k] + f * c->table[k + 1];
        double dx = -seed[SEED_TABLE_TAU0] / dt - (tau - t0) / (dt * dt) * seed[SEED_TABLE_DTAU];
        return seed[SEED_TABLE_GAIN] * value + c->cfg[CFG_TABLE_GAIN] * (c->table[k + 1] - c->table[k]) * dx;
    }
    if (!pulse_acts(c, tau_sel)) return 0.0;
    const double *grad = pulse_gradient(c, tau), *dexc = seed + SEED_EXC;
    double da = 0.0;
    for (int i = 0; i < c->pulse->n_params; i++) da += grad[2 + i] * dexc[i];
    return da;
}

/* d(a)/dtau at tau [-], on the step whose middle is tau_sel */
static double accel_rate(ctx_t *c, double tau, double tau_sel) {
    if (c->exc_kind == EXC_TABLE) {
        long k = table_interval(c, tau_sel);
        if (k < 0) return 0.0;
        return c->cfg[CFG_TABLE_GAIN] * (c->table[k + 1] - c->table[k]) / c->cfg[CFG_TABLE_DTAU];
    }
    if (!pulse_acts(c, tau_sel)) return 0.0;
    return pulse_gradient(c, tau)[1];
}

/* dS/dtau of every direction at (tau, x) in `phase`, for S; with f, also the rates and powers
 * there (the first direction's kernel call gives them) */
static void sens_rates_f(ctx_t *c, sens_t *sn, int phase, double tau, double tau_sel, const double *x,
                         double (*S)[MAX_NX], double (*dS)[MAX_NX], double *f) {
    /* a pulse's value comes with its gradient, which the directions need anyway */
    double a = pulse_acts(c, tau_sel) ? pulse_gradient(c, tau)[0] : accel(c, tau), s = (double)phase;
    for (int j = 0; j < sn->k; j++) {
        const double *seed = sn->seed + j * SEED_N;
        double da = accel_seed(c, seed, tau, tau_sel);
        double *res[3] = {dS[j], j == 0 ? f : NULL, j == 0 && f != NULL ? f + c->nx : NULL};
        if (rocking(phase)) {
            const double *arg[7] = {x, &s, c->params, &a, S[j], sn->dkp[j], &da};
            call(c, c->m->rocking_rhs_fwd, arg, res);
        } else {
            const double *arg[6] = {x, c->params, &a, S[j], sn->dkp[j], &da};
            call(c, c->m->contact_rhs_fwd, arg, res);
        }
    }
}

static double sens_error(ctx_t *c, sens_t *sn, double h);

/* row_sums of a direction m of S's stages K */
static inline __attribute__((always_inline)) void row_sums_s(const double *w, const int *j, int n,
                                                             double (*K)[MAX_SENS][MAX_NX], int m, int nx,
                                                             double *out) {
    for (int i = 0; i < nx; i++) {
        double sum = 0.0;
        for (int q = 0; q < n; q++) sum += w[j[q]] * K[j[q]][m][i];
        out[i] = sum;
    }
}

/* x = y0 + h sum w k and each direction's St = S0 + h sum w K over the stages listed */
#define SENS_SUMS(w, ...)                                                                  \
    do {                                                                                   \
        ROW(w, x, __VA_ARGS__);                                                            \
        for (int i_ = 0; i_ < ny; i_++) x[i_] = y0[i_] + h * x[i_];                        \
        for (int m_ = 0; m_ < nd; m_++) {                                                  \
            row_sums_s(w, STAGES(__VA_ARGS__), sn->K, m_, nx, St[m_]);                     \
            for (int i_ = 0; i_ < nx; i_++) St[m_][i_] = sn->S0[m_][i_] + h * St[m_][i_];  \
        }                                                                                  \
    } while (0)

/* stage s of x and S: its sums, then one kernel call per direction for S's rates, x's with the first */
#define SENS_STAGE(s, ...)                                                                          \
    do {                                                                                            \
        SENS_SUMS(RK8_A[s], __VA_ARGS__);                                                           \
        sens_rates_f(c, sn, phase, tau + RK8_C[s] * h, sn->tau_sel, x, St, sn->K[s], k[s]);         \
    } while (0)

/* rk_step_n with the variational equations beside x: each stage's x and S, then one kernel
 * call per direction gives S's rates and, with the first, x's (the forward kernel of the rates
 * computes them anyway, so a run with one sensitivity calls one kernel per stage, not two).
 * The same stages, weights and dense output as rk_step_n and sens_step; the error norm is the
 * larger of x's and S's. */
static inline __attribute__((always_inline)) double sens_rk_step_n(ctx_t *c, sens_t *sn, int phase, double tau,
                                                                  double h, const double *y, const double *k1,
                                                                  double *y1, double *k13, dense_t *d,
                                                                  const int ny) {
    const int nx = ny - 2, nd = sn->k;  /* the state, then the two work integrals */
    double (*k)[MAX_NY] = d->k, *y0 = d->y0, x[MAX_NY], St[MAX_SENS][MAX_NX];
    begin_step(c, d, phase, tau, h, y, k1, ny);
    sn->tau_sel = tau + 0.5 * h;
    memcpy(sn->S0, sn->S, sizeof(double) * MAX_NX * nd);
    sens_rates_f(c, sn, phase, tau, sn->tau_sel, y, sn->S0, sn->K[0], NULL);  /* x's rates k1 are given */
    SENS_STAGE(1, 0);
    SENS_STAGE(2, 0, 1);
    SENS_STAGE(3, 0, 2);
    SENS_STAGE(4, 0, 2, 3);
    SENS_STAGE(5, 0, 3, 4);
    SENS_STAGE(6, 0, 3, 4, 5);
    SENS_STAGE(7, 0, 3, 4, 5, 6);
    SENS_STAGE(8, 0, 3, 4, 5, 6, 7);
    SENS_STAGE(9, 0, 3, 4, 5, 6, 7, 8);
    SENS_STAGE(10, 0, 3, 4, 5, 6, 7, 8, 9);
    SENS_STAGE(11, 0, 3, 4, 5, 6, 7, 8, 9, 10);
    /* x and S at the step's end (its weights), then the errors */
    SENS_SUMS(RK8_B, 0, 5, 6, 7, 8, 9, 10, 11);
    memcpy(y1, x, sizeof(double) * ny);
    memcpy(sn->S1, St, sizeof(double) * MAX_NX * nd);
    double a5[MAX_NY], a3[MAX_NY];
    ROW(RK8_E5, a5, 0, 5, 6, 7, 8, 9, 10, 11);
    ROW(RK8_E3, a3, 0, 5, 6, 7, 8, 9, 10, 11);
    double rtol = c->cfg[CFG_RTOL], atol = c->cfg[CFG_ATOL], e5 = 0.0, e3 = 0.0, err = 0.0;
    for (int i = 0; i < ny; i++) {
        double sc = atol + rtol * fmax(fabs(y[i]), fabs(y1[i]));
        e5 += (a5[i] / sc) * (a5[i] / sc); e3 += (a3[i] / sc) * (a3[i] / sc);
    }
    if (!(e5 == 0.0 && e3 == 0.0)) err = fabs(h) * e5 / sqrt((e5 + 0.01 * e3) * ny);
    if (!(err <= 1.0)) return err;  /* rejected (or not finite): S's error is not needed */
    double err_s = sens_error(c, sn, h);
    err = isfinite(err_s) ? fmax(err, err_s) : 1e10;
    if (!(err <= 1.0)) return err;
    sens_rates_f(c, sn, phase, tau + h, sn->tau_sel, y1, sn->S1, sn->K[RK8_STAGES], k[RK8_STAGES]);
    memcpy(k13, k[RK8_STAGES], sizeof(double) * ny);
    for (int i = 0; i < ny; i++) {
        double dy = y1[i] - y[i];
        d->r[0][i] = dy; d->r[1][i] = h * k1[i] - dy; d->r[2][i] = 2.0 * dy - h * (k1[i] + k13[i]);
    }
    for (int m = 0; m < nd; m++)
        for (int i = 0; i < nx; i++) {
            double dS = sn->S1[m][i] - sn->S0[m][i];
            sn->r[0][m][i] = dS; sn->r[1][m][i] = h * sn->K[0][m][i] - dS;
            sn->r[2][m][i] = 2.0 * dS - h * (sn->K[0][m][i] + sn->K[RK8_STAGES][m][i]);
        }
    sn->full = 0;
    return err;
}

static double sens_rk_step(ctx_t *c, sens_t *sn, int phase, double tau, double h, const double *y,
                           const double *k1, double *y1, double *k13, dense_t *d) {
    switch (c->ny) {
    case 6: return sens_rk_step_n(c, sn, phase, tau, h, y, k1, y1, k13, d, 6);
    case 4: return sens_rk_step_n(c, sn, phase, tau, h, y, k1, y1, k13, d, 4);
    default: return sens_rk_step_n(c, sn, phase, tau, h, y, k1, y1, k13, d, c->ny);
    }
}

/* The error norm of S over the step just made (sens_step), as rk_step_n's of x: the step is
 * accepted only where both are <= 1, so S is as accurate as x (a pulse that ends in a kink of
 * its parameter derivative, a fast flexible mode, would otherwise leave S behind) */
static double sens_error(ctx_t *c, sens_t *sn, double h) {
    double rtol = c->cfg[CFG_RTOL], atol = c->cfg[CFG_ATOL], e5 = 0.0, e3 = 0.0;
    int n = sn->k * c->nx;
    for (int m = 0; m < sn->k; m++) {
        double size = 0.0;  /* the direction's size: its small entries need not be absolute to atol */
        for (int i = 0; i < c->nx; i++) size = fmax(size, fmax(fabs(sn->S0[m][i]), fabs(sn->S1[m][i])));
        for (int i = 0; i < c->nx; i++) {
            double a5 = 0.0, a3 = 0.0;
            for (int j = 0; j < RK8_STAGES; j++) { a5 += RK8_E5[j] * sn->K[j][m][i]; a3 += RK8_E3[j] * sn->K[j][m][i]; }
            double sc = atol + rtol * fmax(fmax(fabs(sn->S0[m][i]), fabs(sn->S1[m][i])), size);
            e5 += (a5 / sc) * (a5 / sc); e3 += (a3 / sc) * (a3 / sc);
        }
    }
    if (e5 == 0.0 && e3 == 0.0) return 0.0;
    return fabs(h) * e5 / sqrt((e5 + 0.01 * e3) * n);
}

/* the coefficients of S's 7th-order interpolant from its 16 stages */
static void sens_dense_coefficients(ctx_t *c, sens_t *sn, dense_t *d) {
    for (int q = 0; q < 4; q++)
        for (int m = 0; m < sn->k; m++)
            for (int i = 0; i < c->nx; i++) {
                double sum = 0.0;
                for (int j = 0; j < 16; j++) sum += RK8_D[q][j] * sn->K[j][m][i];
                sn->r[3 + q][m][i] = d->h * sum;
            }
    sn->full = 1;
}

/* dense_complete of a step with sensitivities: the three extra stages of x and S together (one
 * kernel call per direction and stage, as sens_rk_step_n), then both interpolants */
static void sens_dense_complete(dense_t *d) {
    ctx_t *c = d->c;
    sens_t *sn = d->sn;
    const int ny = d->ny, nx = ny - 2, nd = sn->k, phase = d->phase;
    double (*k)[MAX_NY] = d->k, *y0 = d->y0, h = d->h, tau = d->tau0, x[MAX_NY], St[MAX_SENS][MAX_NX];
    double acc[MAX_NY];
    SENS_STAGE(13, 0, 6, 7, 8, 9, 10, 11, 12);
    SENS_STAGE(14, 0, 5, 6, 7, 10, 11, 12, 13);
    SENS_STAGE(15, 0, 5, 6, 7, 8, 12, 13, 14);
    for (int m = 0; m < 4; m++) {
        ROW(RK8_D[m], acc, 0, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
        for (int i = 0; i < ny; i++) d->r[3 + m][i] = h * acc[i];
    }
    d->full = 1;
    sens_dense_coefficients(c, sn, d);
}

static void sens_dense(ctx_t *c, sens_t *sn, dense_t *d, double tau, double (*S)[MAX_NX]) {
    if (!sn->full) {  /* x's and S's together (sens_dense_complete); x's again if made alone */
        d->full = 0;
        dense_complete(d);
    }
    double x = (tau - d->tau0) / d->h, x1 = 1.0 - x, (*r)[MAX_SENS][MAX_NX] = sn->r;
    for (int m = 0; m < sn->k; m++)
        for (int i = 0; i < c->nx; i++)
            S[m][i] = sn->S0[m][i] + x * (r[0][m][i] + x1 * (r[1][m][i] + x * (r[2][m][i] + x1 * (r[3][m][i]
                + x * (r[4][m][i] + x1 * (r[5][m][i] + x * r[6][m][i]))))));
}

/* the directional derivative of the guards of `phase` at (x, a) along (dx, dparams, da) */
static void guards_fwd(ctx_t *c, int phase, const double *x, double a, const double *dx, const double *dparams,
                       double da, double *dg) {
    double *res[1] = {dg};
    if (rocking(phase)) {
        double s = (double)phase;
        const double *arg[8] = {x, &s, c->params, &a, c->limits, dx, dparams, &da};
        call(c, c->m->rocking_guards_fwd, arg, res);
    } else {
        const double *arg[6] = {x, c->params, &a, dx, dparams, &da};
        call(c, c->m->contact_guards_fwd, arg, res);
    }
}

/* d(tau)/dz of the event where guard `which` of `phase` reaches 0 at (tau, x), f = dx/dtau
 * there before it; *graze set where the guard's rate is too small for the time to move smoothly */
static void sens_event_time(ctx_t *c, sens_t *sn, int phase, int which, double tau, const double *x,
                            const double *f, double *dtau, int *graze) {
    const guard_t *info = guard_info(c, phase, which);
    double rate, scale = 0.0;
    if (info->state_index >= 0) {  /* s x_i */
        int i = info->state_index;
        double s = rocking(phase) ? (double)phase : 1.0;
        rate = s * f[i];
        for (int q = 0; q < c->nx; q++) scale = fmax(scale, fabs(f[q]));
        for (int j = 0; j < sn->k; j++) dtau[j] = -(s * sn->S[j][i]) / rate;
    } else {
        double g[MAX_GUARDS], a = accel(c, tau), adot = accel_rate(c, tau, sn->tau_sel), e[MAX_NX] = {0};
        guards_fwd(c, phase, x, a, f, ZEROS, adot, g);
        rate = g[which];
        double gx2 = 0.0, f2 = 0.0;
        for (int i = 0; i < c->nx; i++) {
            e[i] = 1.0;
            guards_fwd(c, phase, x, a, e, ZEROS, 0.0, g);
            gx2 += g[which] * g[which]; f2 += f[i] * f[i];
            e[i] = 0.0;
        }
        guards_fwd(c, phase, x, a, ZEROS, ZEROS, 1.0, g);
        /* the rate of a's term against a's own size (tau is of order 1 per radian of the
         * structure's motion): a guard reached at a peak of the excitation grazes too */
        scale = sqrt(gx2 * f2) + fabs(g[which]) * (fabs(adot) + fabs(a));
        for (int j = 0; j < sn->k; j++) {
            const double *seed = sn->seed + j * SEED_N;
            guards_fwd(c, phase, x, a, sn->S[j], sn->dkp[j], accel_seed(c, seed, tau, sn->tau_sel), g);
            dtau[j] = -g[which] / rate;
        }
    }
    *graze = !(fabs(rate) > GRAZING * scale);
    if (*graze) sn->flags |= SFLAG_GRAZING;
}

/* the derivative of the state after the map `map` (its forward kernel), applied at x in
 * `phase`, along S + f dtau: the state after an event, as the event moves */
static void sens_map(ctx_t *c, sens_t *sn, kernel_fn map_fwd, int phase, const double *x, const double *f,
                     const double *dtau, double (*after)[MAX_NX]) {
    double s = (double)phase, v[MAX_NX];
    for (int j = 0; j < sn->k; j++) {
        const double *seed = sn->seed + j * SEED_N;
        for (int i = 0; i < c->nx; i++) v[i] = sn->S[j][i] + f[i] * dtau[j];
        if (map_fwd == NULL) {  /* landing at rest: the positions kept, every rate 0 */
            for (int i = 0; i < c->nx; i++) after[j][i] = i < c->nq ? v[i] : 0.0;
            continue;
        }
        const double *arg[7] = {x, &s, c->params, &c->restitution, v, sn->dkp[j], seed + SEED_RESTITUTION};
        double *res[1] = {after[j]};
        call(c, map_fwd, arg, res);
    }
}

/* S just after an event at tau from `after` (the state after it, as the event moves):
 * S = after - f dtau, with f the rates there; `after` and dtau kept for the event's row */
static void sens_land(ctx_t *c, sens_t *sn, int phase, double tau, const double *y, double (*after)[MAX_NX],
                      const double *dtau, int flags) {
    double f[MAX_NY];
    c->rhs(c, phase, tau, y, f);
    for (int j = 0; j < sn->k; j++) {
        for (int i = 0; i < c->nx; i++) {
            sn->ev_after[j][i] = after[j][i];
            sn->S[j][i] = after[j][i] - f[i] * dtau[j];
        }
        sn->ev_dtau[j] = dtau[j];
    }
    sn->ev_flags = flags;
    if (flags && tau < sn->tau_break) sn->tau_break = tau;
}

/* an event that changes only the rates' law (an uplift), at the time of guard `which` or, with
 * dtau given, moving with an event before it at the same instant */
static void sens_switch(ctx_t *c, sens_t *sn, int phase_before, int phase_after, int which, double tau,
                        const double *y, const double *dtau_given) {
    double fb[MAX_NY], dtau[MAX_SENS], after[MAX_SENS][MAX_NX];
    int graze = 0;
    c->rhs(c, phase_before, tau, y, fb);
    if (dtau_given != NULL) memcpy(dtau, dtau_given, sizeof(double) * sn->k);
    else sens_event_time(c, sn, phase_before, which, tau, y, fb, dtau, &graze);
    for (int j = 0; j < sn->k; j++)
        for (int i = 0; i < c->nx; i++) after[j][i] = sn->S[j][i] + fb[i] * dtau[j];
    sens_land(c, sn, phase_after, tau, y, after, dtau, graze ? SFLAG_GRAZING : 0);
}

/* the row of an event that moves nothing (at the start of the run) */
static void sens_still(sens_t *sn, int nx) {
    for (int j = 0; j < sn->k; j++) {
        sn->ev_dtau[j] = 0.0;
        memcpy(sn->ev_after[j], sn->S[j], sizeof(double) * nx);
    }
    sn->ev_flags = 0;
}

/* coordinate i has a new largest |value| at (tau, x), S there (signed as |x_i|): at an extremum
 * inside a step the instant moves by -S' / x'' (and the value by S alone, x' being 0); at a
 * fixed instant (the run's start or end) the value at fixed t moves by S + x' tau dln(p) */
static void sens_note(ctx_t *c, sens_t *sn, int phase, int i, double tau, const double *x, double (*S)[MAX_NX],
                      int extremum) {
    double f[MAX_NY], sg = x[i] < 0.0 ? -1.0 : 1.0;
    if (extremum) c->rhs(c, phase, tau, x, f);
    for (int j = 0; j < sn->k; j++) {
        double *row = sn->ssum + j * SSUM_N;
        row[SSUM_COORD + i] = sg * S[j][i];
        row[SSUM_COORD_RATE + i] = extremum ? 0.0 : sg * x[c->nq + i];
        row[SSUM_COORD_DTAU + i] = extremum ? -S[j][c->nq + i] / f[c->nq + i] : 0.0;
        row[SSUM_COORD_MOVING + i] = extremum;
    }
}

/* an event at tau where a coordinate's largest |value| was noted (its rate jumps there: a
 * corner of |x_i|): the value and the instant move with the event */
static void sens_event_max(ctx_t *c, out_t *o, double tau, const double *x) {
    sens_t *sn = o->sn;
    for (int i = 0; i < c->nq; i++) {
        if (o->sum[SUM_TAU_COORD_ABS_MAX + i] != tau || o->sum[SUM_COORD_ABS_MAX + i] == 0.0) continue;
        double sg = x[i] < 0.0 ? -1.0 : 1.0;
        for (int j = 0; j < sn->k; j++) {
            double *row = sn->ssum + j * SSUM_N;
            row[SSUM_COORD + i] = sg * sn->ev_after[j][i];
            row[SSUM_COORD_RATE + i] = 0.0;
            row[SSUM_COORD_DTAU + i] = sn->ev_dtau[j];
            row[SSUM_COORD_MOVING + i] = 1.0;
        }
    }
}

/* a local extremum of theta at (tau, x), S there: a row of the peaks */
static void sens_peak(ctx_t *c, sens_t *sn, int phase, double tau, const double *x, double (*S)[MAX_NX]) {
    if (sn->n_peaks >= sn->peak_cap) { sn->n_peaks++; return; }
    double f[MAX_NY], *row = sn->peaks + sn->n_peaks * (PEAK_N + 2 * sn->k);
    int ti = c->m->theta_index;
    c->rhs(c, phase, tau, x, f);
    row[PEAK_TAU] = tau; row[PEAK_THETA] = x[ti]; row[PEAK_THETA_ACC] = f[c->nq + ti];
    for (int j = 0; j < sn->k; j++) { row[PEAK_N + 2 * j] = S[j][ti]; row[PEAK_N + 2 * j + 1] = S[j][c->nq + ti]; }
    sn->n_peaks++;
}

/* S where the run goes on: at the end of the step (d NULL) or at tau inside it (tau NAN: its end) */
static void sens_advance(sens_t *sn, int nx, ctx_t *c, dense_t *d, double tau) {
    if (d == NULL || isnan(tau)) memcpy(sn->S, sn->S1, sizeof(double) * MAX_NX * sn->k);
    else sens_dense(c, sn, d, tau, sn->S);
    for (int j = 0; j < sn->k; j++)
        for (int i = 0; i < nx; i++) sn->growth[j] = fmax(sn->growth[j], fabs(sn->S[j][i]));
}

/* Whether the run at tau has reached kink q where the ground acceleration may jump: a record's
 * first (0) and last (1) sample, a pulse's start (2) and end (3), each as the step limits treat
 * them (a sample within 1e-9 of its interval counts as reached, a break within rounding) */
static int kink_reached(const ctx_t *c, int q, double tau) {
    if (q < 2) {
        if (c->exc_kind != EXC_TABLE || c->n_table < 1) return 0;
        double x = (tau - c->cfg[CFG_TABLE_TAU0]) / c->cfg[CFG_TABLE_DTAU] + 1e-9;
        return x >= (q == 0 ? 0.0 : (double)(c->n_table - 1));
    }
    if (c->pulse == NULL) return 0;
    return c->support[q - 2] <= tau * (1 + 1e-15) + 1e-15;
}

/* Where the run has passed a kink since the last call (at tau, where the step or event left
 * it): S jumps by (f(a before) - f(a after)) dtau_kink, the kink's instant moving with z. */
static void sens_kinks(ctx_t *c, sens_t *sn, int phase, double tau, const double *y) {
    for (int q = 0; q < 4; q++) {
        if (sn->kink_passed[q] || !kink_reached(c, q, tau)) continue;
        sn->kink_passed[q] = 1;
        double before = 0.0, after = 0.0, dkink[MAX_SENS];
        if (q < 2) {
            double gain = c->cfg[CFG_TABLE_GAIN];
            if (q == 0) after = gain * c->table[0]; else before = gain * c->table[c->n_table - 1];
            for (int j = 0; j < sn->k; j++) {
                const double *seed = sn->seed + j * SEED_N;
                dkink[j] = seed[SEED_TABLE_TAU0] + (q == 0 ? 0.0 : (double)(c->n_table - 1) * seed[SEED_TABLE_DTAU]);
            }
        } else {
            int end = q == 3;
            double at = c->support[end], v = 0.0, d_support[2];
            double inside = nextafter(at, end ? -INFINITY : INFINITY), outside = nextafter(at, end ? INFINITY : -INFINITY);
            const double *arg[2] = {&inside, c->exc};
            double *res[2] = {end ? &before : &after, &v};
            call(c, c->pulse->acceleration, arg, res);
            arg[0] = &outside; res[0] = end ? &after : &before;
            call(c, c->pulse->acceleration, arg, res);
            for (int j = 0; j < sn->k; j++) {
                const double *sarg[2] = {c->exc, sn->seed + j * SEED_N + SEED_EXC};
                double *sres[1] = {d_support};
                call(c, c->pulse->support_fwd, sarg, sres);
                dkink[j] = d_support[end];
            }
        }
        if (before == after) continue;
        double fb[MAX_NY], fa[MAX_NY];
        rhs_with(c, phase, y, before, fb);
        rhs_with(c, phase, y, after, fa);
        for (int j = 0; j < sn->k; j++)
            for (int i = 0; i < c->nx; i++) sn->S[j][i] += (fb[i] - fa[i]) * dkink[j];
    }
}

/* the output row `filled` of the sensitivities at a fixed time t = tau / p (tau moves with p,
 * as the seed's LOG_P says): S + f tau dln(p)/dz */
static void sens_output(ctx_t *c, out_t *o, int phase, dense_t *d, double tau, const double *y, int use_dense) {
    sens_t *sn = o->sn;
    double f[MAX_NY], St[MAX_SENS][MAX_NX], (*S)[MAX_NX] = sn->S;
    if (sn->out == NULL) return;
    if (use_dense) {
        sens_dense(c, sn, d, tau, St); S = St;
        dense_rate_n(d, tau, f, c->nx);  /* the rates of the dense output: no kernel call per point */
    } else {
        c->rhs(c, phase, tau, y, f);
    }
    for (int j = 0; j < sn->k; j++) {
        double *row = sn->out + (o->filled * sn->k + j) * c->nx, lp = sn->seed[j * SEED_N + SEED_LOG_P];
        for (int i = 0; i < c->nx; i++) row[i] = S[j][i] + f[i] * tau * lp;
    }
}

static void log_event(ctx_t *c, out_t *o, int kind, double tau, int pb, int pa, const double *xb,
                      const double *xa, double Eb, double Ea, double Lb, double La, int flags) {
    long n = (long)o->sum[SUM_N_EVENTS];
    o->sum[SUM_N_EVENTS] = (double)(n + 1);
    sens_t *sn = o->sn;
    if (sn != NULL) sens_event_max(c, o, tau, xb);  /* also when the events are not logged (a sweep) */
    if (n >= o->ev_cap) return;
    double *row = o->ev + n * EV_N;
    memset(row, 0, sizeof(double) * EV_N);
    row[EV_KIND] = kind; row[EV_TAU] = tau; row[EV_PHASE_BEFORE] = pb; row[EV_PHASE_AFTER] = pa;
    for (int i = 0; i < c->nx; i++) { row[EV_X_BEFORE + i] = xb[i]; row[EV_X_AFTER + i] = xa[i]; }
    row[EV_ENERGY_BEFORE] = Eb; row[EV_ENERGY_AFTER] = Ea; row[EV_ANG_MOM_BEFORE] = Lb;
    row[EV_ANG_MOM_AFTER] = La; row[EV_FLAGS] = flags;
    if (sn == NULL || n >= sn->ev_cap) return;
    for (int j = 0; j < sn->k; j++) {
        double *srow = sn->ev + (n * sn->k + j) * ESV_N;
        srow[ESV_TAU] = sn->ev_dtau[j]; srow[ESV_FLAGS] = sn->ev_flags;
        for (int i = 0; i < c->nx; i++) srow[ESV_X_AFTER + i] = sn->ev_after[j][i];
    }
}

static void note_coordinate(out_t *o, int i, double value, double tau) {
    if (fabs(value) > o->sum[SUM_COORD_ABS_MAX + i]) {
        o->sum[SUM_COORD_ABS_MAX + i] = fabs(value); o->sum[SUM_TAU_COORD_ABS_MAX + i] = tau;
    }
}

static void note_theta(out_t *o, double theta, double tau) {
    if (fabs(theta) > o->sum[SUM_THETA_MAX]) { o->sum[SUM_THETA_MAX] = fabs(theta); o->sum[SUM_TAU_THETA_MAX] = tau; }
}

static double track(ctx_t *c, out_t *o, int phase, double tau, const double *y) {
    if (c->m->theta_index >= 0) note_theta(o, y[c->m->theta_index], tau);
    if (o->sn != NULL)  /* before the notes: where a coordinate sets a new largest |value| */
        for (int i = 0; i < c->nq; i++)
            if (fabs(y[i]) > o->sum[SUM_COORD_ABS_MAX + i]) sens_note(c, o->sn, phase, i, tau, y, o->sn->S, 0);
    for (int i = 0; i < c->nq; i++) note_coordinate(o, i, y[i], tau);
    double E = energy(c, phase, y);
    if (E - o->E_rest > o->sum[SUM_ENERGY_MAX]) o->sum[SUM_ENERGY_MAX] = E - o->E_rest;
    double res = fabs((E - o->E0) - (y[c->nx] - y[c->nx + 1] - o->L_total));
    if (res > o->sum[SUM_RESIDUAL_MAX]) o->sum[SUM_RESIDUAL_MAX] = res;
    return E;
}

/* The settled-demand certificate (derive/settle.py; docs: Phases and transitions). Once the
 * ground is at rest for good (tau > quiet), under a law whose maps never add energy and with
 * damping that only dissipates (the encoder's checks), the energy E never grows. Then
 * - E below the least potential over the flexible coordinates at |theta| = theta_m on either
 *   corner (the model's settle_potential kernel) means |theta| never again reaches theta_m:
 *   theta_max is final and the structure cannot overturn;
 * - in full contact, every uplift guard's margin (the uplift_margin kernel: 1 - the reach of the
 *   guard over the ellipsoid of the contact energy, over its value at rest) above the margin
 *   means the structure never lifts again: theta stays 0.
 * Both must clear a margin for the rounding and the integration error: relative to the energy
 * gap above rest, and a multiple of the energy-balance residual so far. */
typedef struct { int enabled; double quiet, theta_m, potential; } settle_t;

static int settled(ctx_t *c, out_t *o, settle_t *st, int phase, double tau, const double *y, double E) {
    if (!(tau > st->quiet)) return 0;
    double theta_m = o->sum[SUM_THETA_MAX], margin = c->cfg[CFG_SETTLE_MARGIN];
    if (theta_m > 0.0) {
        if (theta_m != st->theta_m) {  /* the kernel only when theta_m has grown */
            double v[2];
            const double *arg[2] = {&theta_m, c->params};
            double *res[1] = {v};
            call(c, c->m->settle_potential, arg, res);
            st->potential = fmin(v[0], v[1]); st->theta_m = theta_m;
        }
        double need = margin * fabs(st->potential - o->E_rest) + c->cfg[CFG_SETTLE_RESIDUAL] * o->sum[SUM_RESIDUAL_MAX];
        if (st->potential - E > need) return 1;
    }
    if (rocking(phase)) return 0;
    double g[MAX_GUARDS];
    const double *arg[2] = {y, c->params};
    double *res[1] = {g};
    call(c, c->m->uplift_margin, arg, res);
    for (int k = 0; k < c->m->n_contact_guards; k++)
        if (!(g[k] > margin)) return 0;
    return 1;
}

/* The next output row: the state x, and the phase, W and D of y = (x, W, D) (the energy and the
 * ground acceleration: rk_output_values()). */
static void put_output(ctx_t *c, out_t *o, int phase, const double *y) {
    double *row = o->out_y + o->filled * c->nx, *aux = o->out_aux + o->filled * AUX_N;
    for (int i = 0; i < c->nx; i++) row[i] = y[i];
    aux[AUX_PHASE] = phase;
    aux[AUX_GROUND_WORK] = y[c->nx]; aux[AUX_DAMPING_WORK] = y[c->nx + 1]; aux[AUX_IMPACT_LOSS] = o->L_total;
    o->filled++;
}

/* --- The free vibration in full contact ----------------------------------------
 * Once the ground is at rest for good, a model whose full contact derive/ proved to be a linear
 * free vibration, d(x)/dtau = A x (the contact_matrix kernel), follows it in closed form: once
 * the uplift guards' margins show that it never lifts again (as for the settled-demand
 * certificate) and no coordinate can again exceed its largest |value| so far (the
 * coordinate_reach kernel: its reach over the ellipsoid of the energy, which does not grow),
 * the rest of the run is x(tau + dt) = exp(A dt) x(tau), at the output points and the end. The
 * ground's work stays, and the damping's follows from the energy balance. */
typedef struct {
    int enabled; double A[MAX_NX * MAX_NX];
    /* the components that A moves (a nonzero in their row or column), and A over them alone: the
     * others (in the shipped models theta and its rate, 0 in contact) have zero rows and columns,
     * so exp(A dt) leaves them as they are */
    int active[MAX_NX], n_active; double A_active[MAX_NX * MAX_NX];
} free_contact_t;

/* E = exp(M) of an n x n matrix (row by row): its Taylor series at M / 2^s, |M / 2^s| <= 1/2,
 * to the last term that still counts, squared s times */
static inline __attribute__((always_inline)) void expm(const double *M, int n, double *E) {
    double norm = 0.0, X[MAX_EXPM * MAX_EXPM], T[MAX_EXPM * MAX_EXPM], U[MAX_EXPM * MAX_EXPM];
    for (int i = 0; i < n; i++) {
        double row = 0.0;
        for (int j = 0; j < n; j++) row += fabs(M[i * n + j]);
        norm = fmax(norm, row);
    }
    int s = 0;
    while (norm > 0.5 && s < 1000) { norm *= 0.5; s++; }
    double scale = ldexp(1.0, -s);
    for (int i = 0; i < n * n; i++) { X[i] = M[i] * scale; T[i] = E[i] = 0.0; }
    for (int i = 0; i < n; i++) T[i * n + i] = E[i * n + i] = 1.0;
    for (int k = 1; k <= 30; k++) {  /* T = X^k / k! */
        double size = 0.0;
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++) {
                double sum = 0.0;
                for (int m = 0; m < n; m++) sum += T[i * n + m] * X[m * n + j];
                U[i * n + j] = sum / k;
            }
        for (int i = 0; i < n * n; i++) { T[i] = U[i]; E[i] += T[i]; size = fmax(size, fabs(T[i])); }
        if (size < 1e-18) break;  /* |E| >= about 1/2 here: the next terms are below rounding */
    }
    for (int q = 0; q < s; q++) {
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++) {
                double sum = 0.0;
                for (int m = 0; m < n; m++) sum += E[i * n + m] * E[m * n + j];
                U[i * n + j] = sum;
            }
        memcpy(E, U, sizeof(double) * n * n);
    }
}

/* Whether the run may finish as the free vibration now (phase 0, ground at rest for good): no
 * uplift guard can reach 0 and no coordinate can beat its largest |value|, both by the margin
 * of the settled-demand certificate. */
static int free_contact_now(ctx_t *c, out_t *o, const double *y) {
    double g[MAX_GUARDS], reach[MAX_NX], margin = c->cfg[CFG_SETTLE_MARGIN];
    const double *arg[2] = {y, c->params};
    double *res[1] = {g};
    if (c->m->n_contact_guards > 0) {  /* a model without guards (the linear oscillator) never lifts */
        call(c, c->m->uplift_margin, arg, res);
        for (int k = 0; k < c->m->n_contact_guards; k++)
            if (!(g[k] > margin)) return 0;
    }
    res[0] = reach;
    call(c, c->m->coordinate_reach, arg, res);
    for (int i = 0; i < c->nq; i++)
        if (!(reach[i] * (1.0 + margin) <= o->sum[SUM_COORD_ABS_MAX + i])) return 0;
    return 1;
}

/* x = exp(A dt) x, with phi = exp(A h) over the active components (m x m) kept between calls:
 * made again when dt is not h, and used with the first-order correction
 * exp(A dt) = exp(A h) (1 + A (dt - h)) when dt is h but for rounding (the spacings of an even
 * grid) */
static void free_advance(const free_contact_t *fc, double *x, double dt, double *phi, double *h) {
    /* over the active components alone: exp(A dt) is the identity on the others, and the terms
     * left out of each sum are exact zeros, so the results are those over every component */
    const int *active = fc->active, m = fc->n_active;
    double M[MAX_NX * MAX_NX], xa[MAX_NX], xn[MAX_NX];
    if (dt == 0.0) return;
    int near = isfinite(*h) && fabs(dt - *h) <= 1e-9 * fabs(*h);
    if (!near) {
        for (int i = 0; i < m * m; i++) M[i] = fc->A_active[i] * dt;
        expm(M, m, phi);
        *h = dt;
    }
    for (int b = 0; b < m; b++) xa[b] = x[active[b]];
    for (int a = 0; a < m; a++) {
        double sum = 0.0;
        for (int b = 0; b < m; b++) sum += phi[a * m + b] * xa[b];
        xn[a] = sum;
    }
    if (near && dt != *h) {
        double delta = dt - *h;
        for (int a = 0; a < m; a++) {
            double sum = 0.0;
            for (int b = 0; b < m; b++) sum += fc->A_active[a * m + b] * xn[b];
            x[active[a]] = xn[a] + delta * sum;
        }
    } else {
        for (int a = 0; a < m; a++) x[active[a]] = xn[a];
    }
}

/* The rest of the run from (tau, y) in phase 0 as the free vibration: the output points after
 * tau and the state at tau_end (y becomes it, with W kept and D from the energy balance). */
/* S over dt of the free vibration, from x before it: S <- F x + E S, with [[E, 0], [F, E]] =
 * exp([[A, 0], [dA, A]] dt) of each direction (kept between calls for the same dt) */
static void sens_free_advance(ctx_t *c, sens_t *sn, const free_contact_t *fc, const double *x, double dt,
                              double *h) {
    int n = c->nx, m = 2 * n;
    if (dt == 0.0) return;
    if (!(isfinite(*h) && fabs(dt - *h) <= 1e-9 * fabs(*h))) {
        double M[MAX_EXPM * MAX_EXPM], X[MAX_EXPM * MAX_EXPM];
        for (int j = 0; j < sn->k; j++) {
            memset(M, 0, sizeof(double) * m * m);
            for (int r = 0; r < n; r++)
                for (int q = 0; q < n; q++) {
                    M[r * m + q] = M[(n + r) * m + n + q] = fc->A[r * n + q] * dt;
                    M[(n + r) * m + q] = sn->dA[j][r * n + q] * dt;
                }
            expm(M, m, X);
            for (int r = 0; r < n; r++)
                for (int q = 0; q < n; q++) { sn->F[j][r * n + q] = X[(n + r) * m + q]; sn->E[r * n + q] = X[(n + r) * m + n + q]; }
        }
        *h = dt;
    }
    for (int j = 0; j < sn->k; j++) {
        double next[MAX_NX];
        for (int r = 0; r < n; r++) {
            double sum = 0.0;
            for (int q = 0; q < n; q++) sum += sn->F[j][r * n + q] * x[q] + sn->E[r * n + q] * sn->S[j][q];
            next[r] = sum;
        }
        for (int r = 0; r < n; r++) { sn->S[j][r] = next[r]; sn->growth[j] = fmax(sn->growth[j], fabs(next[r])); }
    }
}

static void finish_free_contact(ctx_t *c, out_t *o, const free_contact_t *fc, double tau, double *y,
                                double tau_end) {
    int n = c->nx;
    double phi[MAX_NX * MAX_NX], h = NAN, h_sens = NAN, t_prev = tau, x[MAX_NX];
    double E_start = energy(c, 0, y), D_start = y[n + 1];  /* W = y[n] stays */
    while (o->filled < o->n_out && o->out_tau[o->filled] <= tau_end) {
        double t = o->out_tau[o->filled];
        memcpy(x, y, sizeof(double) * n);
        free_advance(fc, y, t - t_prev, phi, &h);
        if (o->sn != NULL) sens_free_advance(c, o->sn, fc, x, t - t_prev, &h_sens);
        y[n + 1] = D_start + (E_start - energy(c, 0, y));
        if (o->sn != NULL) sens_output(c, o, 0, NULL, t, y, 0);
        put_output(c, o, 0, y);
        t_prev = t;
    }
    memcpy(x, y, sizeof(double) * n);
    free_advance(fc, y, tau_end - t_prev, phi, &h);
    if (o->sn != NULL) sens_free_advance(c, o->sn, fc, x, tau_end - t_prev, &h_sens);
    y[n + 1] = D_start + (E_start - energy(c, 0, y));
}

/* An upper bound of |component i| of the dense output over its whole step, with a margin for
 * rounding: the largest Bernstein coefficient of its polynomial in x (the curve lies in their
 * hull), from its coefficients in powers of x. */
static double dense_bound(dense_t *d, int i) {
    dense_complete(d);
    /* the nested form y0 + x (r0 + x1 (r1 + x (r2 + ... + x1 (r5 + x r6)))), x1 = 1 - x, expanded
     * from the inside: a factor x shifts the powers up, a factor x1 also subtracts the shift */
    double a[8] = {d->r[6][i]}, size = fabs(d->y0[i]);
    for (int j = 5; j >= -1; j--) {
        int deg = 5 - j, m;  /* of a before this factor */
        if (j % 2 != 0) { for (m = deg + 1; m >= 1; m--) a[m] = a[m - 1]; a[0] = 0.0; }  /* times x */
        else for (m = deg + 1; m >= 1; m--) a[m] -= a[m - 1];                           /* times x1 */
        a[0] += j >= 0 ? d->r[j][i] : d->y0[i];
    }
    for (int j = 0; j < 7; j++) size += fabs(d->r[j][i]);
    /* b_k = sum_{j <= k} C(k, j) / C(7, j) a_j */
    static const double W[8][8] = {
        {1}, {1, 1. / 7}, {1, 2. / 7, 1. / 21}, {1, 3. / 7, 3. / 21, 1. / 35}, {1, 4. / 7, 6. / 21, 4. / 35, 1. / 35},
        {1, 5. / 7, 10. / 21, 10. / 35, 5. / 35, 1. / 21}, {1, 6. / 7, 15. / 21, 20. / 35, 15. / 35, 6. / 21, 1. / 7},
        {1, 1, 1, 1, 1, 1, 1, 1}};
    double bound = 0.0;
    for (int k = 0; k <= 7; k++) {
        double b = 0.0;
        for (int j = 0; j <= k; j++) b += W[k][j] * a[j];
        bound = fmax(bound, fabs(b));
    }
    return bound + 1e-12 * size;
}

/* The extrema of every coordinate inside an accepted step [ta, tb] of the dense output: where
 * its rate changes sign, the root of the rate (a non-terminal event: the step goes on). The
 * peaks of |theta| (the `peak` guards) are found here too. Only an extremum that can set a new
 * largest |value| is located: the others are bounded below it by dense_bound(). */
static void track_extrema(ctx_t *c, out_t *o, dense_t *d, double ta, const double *ya, double tb,
                          const double *yb) {
    for (int i = 0; i < c->nq; i++) {
        int r = c->nq + i, peaks = o->sn != NULL && i == c->m->theta_index;  /* with sensitivities, every peak of theta */
        bracket_t br = {ta, ya[r], tb, yb[r], 0};
        if (!(br.fa * br.fb < 0.0)) continue;
        double largest = o->sum[SUM_COORD_ABS_MAX + i];
        if (i == c->m->theta_index) largest = fmin(largest, o->sum[SUM_THETA_MAX]);
        if (!peaks && dense_bound(d, i) < largest) continue;
        for (int it = 0; it < 60 && br.b - br.a > 1e-14 * fmax(1.0, fabs(br.b)); it++) {
            double m = secant_point(&br), fm = dense_component(d, m, r);
            if (fm == 0.0) { br.a = br.b = m; break; }
            narrow(&br, m, fm, (fm < 0.0) == (br.fa < 0.0));
        }
        double t = 0.5 * (br.a + br.b), value = dense_component(d, t, i);
        if (o->sn != NULL && (peaks || fabs(value) > largest)) {
            double yt[MAX_NY], St[MAX_SENS][MAX_NX];
            dense_eval(d, t, yt);
            sens_dense(c, o->sn, d, t, St);
            if (peaks) sens_peak(c, o->sn, d->phase, t, yt, St);
            if (fabs(value) > o->sum[SUM_COORD_ABS_MAX + i]) sens_note(c, o->sn, d->phase, i, t, yt, St, 1);
        }
        note_coordinate(o, i, value, t);
        if (i == c->m->theta_index) note_theta(o, value, t);
    }
}

static void fill_outputs(ctx_t *c, out_t *o, int phase, dense_t *d, double tau_to, const double *y_to,
                         int use_dense) {
    while (o->filled < o->n_out && o->out_tau[o->filled] <= tau_to) {
        double t = o->out_tau[o->filled], y[MAX_NY];
        if (use_dense) dense_eval(d, t, y); else memcpy(y, y_to, sizeof(double) * c->ny);
        if (o->sn != NULL) sens_output(c, o, phase, d, t, y, use_dense);
        put_output(c, o, phase, y);
    }
}

/* The post-impact state of the chosen law, with the admissibility and return-to-contact
 * tests, at tau. Returns the new phase; sets *flags and *energy_change (of the map applied). */
static int impact(ctx_t *c, int phase, double tau, double *y, double tau_since_last, int *flags,
                  double *energy_change, kernel_fn *map_fwd) {
    const model_t *m = c->m;
    double s = (double)phase, s_new = -s, x_plus[MAX_NX], test;
    const double *arg[4] = {y, &s, c->params, &c->restitution};
    double *res[2] = {x_plus, energy_change};
    *flags = 0;
    call(c, m->impact[c->law], arg, res);
    *map_fwd = m->impact_fwd[c->law];
    int full = m->full_contact_law[c->law];
    if (!full) {
        const double *adm_arg[2] = {x_plus, &s_new};
        double *adm_res[1] = {&test};
        call(c, m->admissibility, adm_arg, adm_res);
        if (test <= 0.0) { full = 1; *flags |= FLAG_INADMISSIBLE; }
    }
    if (!full) {
        double x_est[MAX_NX];
        const double *est_arg[2] = {x_plus, c->params};
        double *est_res[1] = {&test};
        double k = c->v_kind != EXC_NONE ? 1.0 + accel_vertical(c, tau) : 1.0;
        if (k > 0.0 && k != 1.0) {  /* under gravity g k the time scale is sqrt(k) faster: the rate on it */
            memcpy(x_est, x_plus, sizeof(double) * c->nx);
            x_est[m->theta_index + c->nq] /= sqrt(k);
            est_arg[0] = x_est;
        }
        call(c, m->return_estimate, est_arg, est_res);
        if (test < c->cfg[CFG_RETURN_RATIO]) { full = 1; *flags |= FLAG_RETURN; }
    }
    if (!full && tau_since_last < c->cfg[CFG_ZENO_DTAU]) { full = 1; *flags |= FLAG_ZENO; }
    if (full && !m->full_contact_law[c->law]) {
        if (c->icfg[ICFG_LANDING] == 1) {  /* landing "rest": every rate 0, the positions kept */
            memcpy(x_plus, y, sizeof(double) * c->nx);
            for (int i = m->nq; i < c->nx; i++) x_plus[i] = 0.0;
            *energy_change = energy(c, 0, x_plus) - energy(c, phase, y);
            *map_fwd = NULL;
        } else {
            call(c, m->contact_map, arg, res);
            *map_fwd = m->contact_map_fwd;
        }
    }
    memcpy(y, x_plus, sizeof(double) * c->nx);
    return full ? 0 : -phase;
}

/* In full contact, uplift at once where a guard is already negative (chained transitions):
 * the pivot of the most negative uplift guard, or 0. */
static int immediate_uplift(ctx_t *c, double tau, const double *y) {
    double g[MAX_GUARDS];
    int n = indicators(c, 0, tau, y, g), best = -1;
    for (int k = 0; k < n; k++)
        if (c->m->contact_guard[k].kind == GUARD_UPLIFT && g[k] < 0.0 && (best < 0 || g[k] < g[best])) best = k;
    return best < 0 ? 0 : c->m->contact_guard[best].pivot;
}

/* A context on the stack, zeroed but for its buffers (kernel parameters, work memory), which are
 * written before they are read: clearing those too cost a 17 kB store per run. */
static void clear_context(ctx_t *c) { memset(c, 0, offsetof(ctx_t, kernel_params)); }

/* The context of one run: its model, law and excitation, the kernels' parameter vector and a
 * pulse's support, from the run's arrays. Returns ST_OK, or ST_BAD_INPUT for a model, law,
 * excitation or starting phase out of range. */
static int open_run(ctx_t *c, const double *cfg, const long *icfg, const double *exc, const double *table,
                    long n_table) {
    long model = icfg[ICFG_MODEL], law = icfg[ICFG_LAW], exc_kind = icfg[ICFG_EXCITATION];
    if (model < 0 || model >= N_MODELS || law < 0 || law >= N_LAWS || exc_kind < 0 || exc_kind >= N_EXCITATIONS)
        return ST_BAD_INPUT;
    c->cfg = cfg; c->icfg = icfg; c->exc = exc; c->table = table; c->n_table = n_table;
    c->m = &rk_models[model]; c->law = (int)law; c->exc_kind = (int)exc_kind; c->rhs = rhs_horizontal;
    c->pulse = exc_kind >= EXC_FIRST_PULSE ? &rk_pulses[exc_kind - EXC_FIRST_PULSE] : NULL;
    c->params = c->raw_params = cfg + CFG_PARAMS; c->restitution = cfg[CFG_RESTITUTION];
    if (c->m->kernel_params != NULL) {  /* the parameter-only work of every kernel, once */
        const double *arg[1] = {c->params};
        double *res[1] = {c->kernel_params};
        call(c, c->m->kernel_params, arg, res);
        c->params = c->kernel_params;
    }
    c->limits[0] = cfg[CFG_OVERTURN_ANGLE]; c->limits[1] = cfg[CFG_CLEARANCE_RATIO];
    c->nx = c->m->nx; c->nq = c->m->nq; c->ny = c->nx + 2;
    int phase = (int)icfg[ICFG_PHASE0];
    if (phase != 0 && (c->m->theta_index < 0 || phase * phase != 1)) return ST_BAD_INPUT;
    if (c->pulse != NULL) {
        const double *arg[1] = {exc};
        double *res[1] = {c->support};
        call(c, c->pulse->support, arg, res);
        c->support_margin = 1e-9 * fmax(1.0, fmax(fabs(c->support[0]), fabs(c->support[1])));
        c->n_angles = c->pulse->n_angles;
        if (c->n_angles > 0) {
            double *res_rates[1] = {c->ang_rate};
            call(c, c->pulse->rates, arg, res_rates);
            for (int k = 0; k < c->n_angles; k++) c->ang_rate_max = fmax(c->ang_rate_max, fabs(c->ang_rate[k]));
        }
    }
    long v_kind = icfg[ICFG_VERTICAL];
    if (v_kind != EXC_NONE) {  /* a vertical excitation: the model must have the kernels of it */
        long start = icfg[ICFG_V_TABLE_START];
        if (v_kind < 0 || v_kind >= N_EXCITATIONS || c->m->rocking_rhs_vertical == NULL
            || c->m->contact_rhs_vertical == NULL
            || (c->m->n_contact_guards > 0 && c->m->contact_guards_vertical == NULL))
            return ST_BAD_INPUT;
        c->v_kind = (int)v_kind; c->rhs = rhs_vertical;
        if (v_kind == EXC_TABLE) {
            if (start < 0 || n_table - start < 2) return ST_BAD_INPUT;
            c->v_table = table + start; c->v_n_table = n_table - start;
            c->n_table = start;  /* the horizontal record's samples come first */
        } else {
            c->v_pulse = &rk_pulses[v_kind - EXC_FIRST_PULSE];
            c->v_exc = cfg + CFG_V_EXC;
            const double *arg[1] = {c->v_exc};
            double *res[1] = {c->v_support};
            call(c, c->v_pulse->support, arg, res);
            c->v_support_margin = 1e-9 * fmax(1.0, fmax(fabs(c->v_support[0]), fabs(c->v_support[1])));
        }
    }
    return ST_OK;
}

static double rest_energy(ctx_t *c) {
    double E;
    const double *arg[1] = {c->params};
    double *res[1] = {&E};
    call(c, c->m->rest_energy, arg, res);
    return E;
}

/* Whether the model of an opened run has every forward kernel a run with sensitivities calls
 * (an engine built with them, and no vertical excitation, whose kernels have none yet). */
static int sensitivities_ready(const ctx_t *c) {
    const model_t *m = c->m;
    if (c->v_kind != EXC_NONE || m->contact_rhs_fwd == NULL || (m->kernel_params != NULL && m->kernel_params_fwd == NULL))
        return 0;
    if (c->pulse != NULL && (c->pulse->acceleration_grad == NULL || c->pulse->support_fwd == NULL)) return 0;
    if (m->theta_index >= 0 && (m->rocking_rhs_fwd == NULL || m->rocking_guards_fwd == NULL
                                || m->impact_fwd[c->law] == NULL || m->contact_map_fwd == NULL))
        return 0;
    return m->n_contact_guards == 0 || m->contact_guards_fwd != NULL;
}

static int simulate_run(const double *cfg, const long *icfg, const double *exc, const double *table, long n_table,
                        const double *out_tau, long n_out, double *out_y, double *out_aux, double *ev, long ev_cap,
                        double *sum, sens_t *sn) {
    ctx_t c;
    clear_context(&c);
    memset(sum, 0, sizeof(double) * SUM_N);
    if (open_run(&c, cfg, icfg, exc, table, n_table) != ST_OK || (sn != NULL && !sensitivities_ready(&c))) {
        sum[SUM_STATUS] = ST_BAD_INPUT;
        return ST_BAD_INPUT;
    }
    int phase = (int)icfg[ICFG_PHASE0];
    for (int j = 0; sn != NULL && j < sn->k; j++) {  /* d(kernels' parameter vector)/dz, once */
        const double *dparams = sn->seed + j * SEED_N + SEED_PARAMS;
        if (c.m->kernel_params_fwd != NULL) {
            const double *arg[2] = {c.raw_params, dparams};
            double *res[1] = {sn->dkp[j]};
            call(&c, c.m->kernel_params_fwd, arg, res);
        } else {
            memcpy(sn->dkp[j], dparams, sizeof(double) * c.m->n_params);
        }
    }
    double breaks[4] = {c.support[0], c.support[1]};  /* where a pulse starts and ends, in order */
    long n_breaks = c.pulse != NULL ? 2 : 0, bp = 0;
    if (c.v_pulse != NULL) {  /* and where a vertical one does */
        breaks[n_breaks++] = c.v_support[0]; breaks[n_breaks++] = c.v_support[1];
        for (long i = 1; i < n_breaks; i++)
            for (long j = i; j > 0 && breaks[j - 1] > breaks[j]; j--) {
                double t = breaks[j]; breaks[j] = breaks[j - 1]; breaks[j - 1] = t;
            }
    }
    out_t o = {out_tau, n_out, out_y, out_aux, ev, ev_cap, sum, 0, 0.0, 0.0, 0.0, sn};
    /* the certificate: asked for, summary only (no output grid), and the model and law allow it */
    settle_t st = {icfg[ICFG_STOP_WHEN_SETTLED] != 0 && n_out == 0 && c.m->theta_index >= 0
                       && c.m->settle_potential != NULL && c.m->uplift_margin != NULL && c.m->settle_law[c.law],
                   -INFINITY, -1.0, 0.0};
    if (sn != NULL) st.enabled = 0;  /* the sensitivities follow the whole run */
    if (c.exc_kind == EXC_TABLE) st.quiet = cfg[CFG_TABLE_TAU0] + cfg[CFG_TABLE_DTAU] * (double)(c.n_table - 1);
    else if (c.pulse != NULL) st.quiet = c.support[1] + c.support_margin;
    if (c.v_kind == EXC_TABLE)  /* the ground is at rest once both components are */
        st.quiet = fmax(st.quiet, cfg[CFG_V_TABLE_TAU0] + cfg[CFG_V_TABLE_DTAU] * (double)(c.v_n_table - 1));
    else if (c.v_pulse != NULL) st.quiet = fmax(st.quiet, c.v_support[1] + c.v_support_margin);
    free_contact_t fc;
    /* not where the settled-demand certificate is on: in contact it stops the run first, under
     * the same margins, so the free-contact test would only repeat its kernel call */
    fc.enabled = !st.enabled && c.m->contact_matrix != NULL && c.m->coordinate_reach != NULL
                 && (c.m->uplift_margin != NULL || c.m->n_contact_guards == 0)
                 && (sn == NULL || c.m->contact_matrix_fwd != NULL);
    if (fc.enabled) {
        const double *arg[1] = {c.params};
        double *res[1] = {fc.A};
        call(&c, c.m->contact_matrix, arg, res);
        fc.n_active = 0;
        for (int i = 0; i < c.nx; i++) {
            int moves = 0;
            for (int j = 0; j < c.nx; j++) moves |= fc.A[i * c.nx + j] != 0.0 || fc.A[j * c.nx + i] != 0.0;
            if (moves) fc.active[fc.n_active++] = i;
        }
        for (int a = 0; a < fc.n_active; a++)
            for (int b = 0; b < fc.n_active; b++)
                fc.A_active[a * fc.n_active + b] = fc.A[fc.active[a] * c.nx + fc.active[b]];
        for (int j = 0; sn != NULL && j < sn->k; j++) {  /* dA/dz of each direction */
            const double *sarg[2] = {c.params, sn->dkp[j]};
            double *sres[1] = {sn->dA[j]};
            call(&c, c.m->contact_matrix_fwd, sarg, sres);
        }
    }
    sum[SUM_TAU_FREE_CONTACT] = -1.0;

    double y[MAX_NY] = {0}, k1[MAX_NY], y1[MAX_NY], k7[MAX_NY];
    for (int i = 0; i < c.nx; i++) y[i] = cfg[CFG_X0 + i];
    if (sn != NULL) {
        for (int j = 0; j < sn->k; j++)
            for (int i = 0; i < c.nx; i++) sn->S[j][i] = sn->seed[j * SEED_N + SEED_X0 + i];
        for (int q = 0; q < 4; q++) sn->kink_passed[q] = kink_reached(&c, q, 0.0);  /* from the start on */
    }
    double tau = 0.0, tau_end = cfg[CFG_TAU_END], h_max = cfg[CFG_H_MAX], h_max_free = cfg[CFG_H_MAX_FREE];
    double h = fmin(h_max, 1e-3), tau_last_impact = -INFINITY;
    double err_last = 0.0, h_last = 1.0;  /* the last accepted step's error norm and size */
    long max_steps = icfg[ICFG_MAX_STEPS];
    o.E_rest = rest_energy(&c);
    o.E0 = energy(&c, phase, y);
    sum[SUM_ENERGY_INITIAL] = o.E0; sum[SUM_ENERGY_REST] = o.E_rest;
    int status = ST_OK, fresh = 1, chain = 0, g_start_valid = 0, did_settle = 0;
    double g_start[MAX_GUARDS];  /* the guards at (tau, y) in `phase`, when g_start_valid */
    double tau_chain = -INFINITY;  /* the instant of the current chain of transitions */
    dense_t d;
    d.sn = sn;  /* NULL in a plain run */

    int overturned_at_start = 0;
    if (rocking(phase)) {  /* a start outside the model (the mass over the pivot) is an error; */
        double g0[MAX_GUARDS];  /* one past the overturning angle has overturned */
        int n = indicators(&c, phase, tau, y, g0);
        for (int k = 0; k < n; k++) {
            int kind = c.m->rocking_guard[k].kind;
            if (kind == GUARD_CLEARANCE && g0[k] <= 0.0) status = ST_SINGULAR;
            if (kind == GUARD_OVERTURN && g0[k] <= 0.0) overturned_at_start = 1;
        }
    } else {
        int up = immediate_uplift(&c, tau, y);
        if (up) {
            if (sn != NULL) sens_still(sn, c.nx);
            log_event(&c, &o, EVENT_UPLIFT, tau, 0, up, y, y, o.E0, o.E0, 0, 0, 0);
            sum[SUM_N_UPLIFTS] += 1; phase = up;
        }
    }
    fill_outputs(&c, &o, phase, &d, tau, y, 0);
    track(&c, &o, phase, tau, y);
    if (overturned_at_start && status == ST_OK) {
        sum[SUM_OVERTURNED] = 1; sum[SUM_TAU_OVERTURN] = tau;
        if (sn != NULL) sens_still(sn, c.nx);
        log_event(&c, &o, EVENT_OVERTURN, tau, phase, phase, y, y, o.E0, o.E0, 0, 0, 0);
        tau_end = tau;  /* nothing to integrate */
    }

    while (status == ST_OK && tau < tau_end) {
        if ((long)sum[SUM_N_STEPS] + (long)sum[SUM_N_REJECTED] >= max_steps) { status = ST_MAX_STEPS; break; }
        if (fresh) { c.rhs(&c, phase, tau, y, k1); fresh = 0; }
        while (bp < n_breaks && breaks[bp] <= tau * (1 + 1e-15) + 1e-15) bp++;
        double limit = tau_end;
        if (bp < n_breaks && breaks[bp] < limit) limit = breaks[bp];
        if (c.exc_kind == EXC_TABLE) {
            double t0 = cfg[CFG_TABLE_TAU0], dt = cfg[CFG_TABLE_DTAU];
            double k = fmax(floor((tau - t0) / dt + 1e-9) + 1.0, 0.0);  /* the next sample, or the first */
            double next = t0 + k * dt;
            if (k >= 0 && k <= (double)(c.n_table - 1) && next > tau && next < limit) limit = next;
        }
        int free_steps = bp >= n_breaks && c.pulse != NULL;  /* the pulse has ended */
        if (c.v_kind != EXC_NONE) {  /* a vertical record's samples are kinks too; long steps once both have ended */
            if (c.v_kind == EXC_TABLE) {
                double t0 = cfg[CFG_V_TABLE_TAU0], dt = cfg[CFG_V_TABLE_DTAU];
                double k = fmax(floor((tau - t0) / dt + 1e-9) + 1.0, 0.0);
                double next = t0 + k * dt;
                if (k <= (double)(c.v_n_table - 1) && next > tau && next < limit) limit = next;
            }
            free_steps = bp >= n_breaks && c.exc_kind != EXC_TABLE && c.v_kind != EXC_TABLE;
        }
        h = fmin(h, free_steps ? h_max_free : h_max);
        double h_wanted = h;  /* the controller's step, kept when a kink cuts this one short */
        int to_limit = 0;
        if (tau + h >= limit) { h = limit - tau; to_limit = 1; }
        if (h <= 1e-14 * fmax(1.0, fabs(tau))) {
            if (to_limit) {
                tau = limit; fresh = 1; g_start_valid = 0; h = h_wanted;
                if (sn != NULL) sens_kinks(&c, sn, phase, tau, y);
                continue;
            }
            status = ST_STEP_UNDERFLOW; break;
        }
        /* with sensitivities, S over the step beside x: the step must suit both */
        double err = sn != NULL ? sens_rk_step(&c, sn, phase, tau, h, y, k1, y1, k7, &d)
                                : rk_step(&c, phase, tau, h, y, k1, y1, k7, &d);
        if (!isfinite(err)) { err = 1e10; }
        if (err > 1.0) {
            sum[SUM_N_REJECTED] += 1;
            h *= fmax(0.2, 0.9 * pow(err, -0.125));
            continue;
        }
        sum[SUM_N_STEPS] += 1;
        for (int i = 0; i < c.ny; i++) if (!isfinite(y1[i])) status = ST_NONFINITE;
        if (status) break;
        /* the next step from this one's error, or from the error that the last step predicts
         * for this one's size (error ~ h^8) where that is larger: the estimate of an oscillating
         * error passes near 0 now and then, and a step grown on such a low estimate fails */
        double ratio = h / h_last, ratio2 = ratio * ratio, ratio4 = ratio2 * ratio2;
        double err_floor = ERR_FLOOR * err_last * (ratio4 * ratio4);
        err_last = err; h_last = h;
        double h_next = h * fmin(5.0, fmax(0.2, 0.9 * pow(fmax(fmax(err, err_floor), 1e-10), -0.125)));
        if (to_limit) h_next = fmax(h_next, h_wanted);

        /* events on this step: the earliest falling crossing. The guards at its start are the
         * previous step's at its end unless an event came between. */
        double g1[MAX_GUARDS], *g0 = g_start;
        int n0 = rocking(phase) ? c.m->n_rocking_guards : c.m->n_contact_guards;
        if (!g_start_valid) indicators(&c, phase, tau, y, g_start);
        indicators(&c, phase, tau + h, y1, g1);
        near_ends_t near = {1e-7 * ((tau + h) - tau), {{0}}, 0, 0};  /* as hidden_dip()'s step */
        int which = -1, settle = 0, on_boundary = 0;
        double t_ev = tau + h;
        for (int k = 0; k < n0; k++) {
            int kind = guard_info(&c, phase, k)->kind;
            if ((kind == GUARD_UPLIFT || kind == GUARD_IMPACT) && g0[k] <= 0.0) on_boundary = 1;
        }
        for (int k = 0; k < n0; k++) {
            int kind = guard_info(&c, phase, k)->kind;
            /* a peak of |theta| is an extremum of a coordinate, located by track_extrema()
             * without cutting the step; but on a step that starts on a transition's boundary
             * (just after an impact) it cuts the step, so that the next one starts inside
             * an excursion too short for the probes below */
            if (kind == GUARD_PEAK && !on_boundary) continue;
            /* guards of transitions: they start on their boundary just after one, and a
             * grazing crossing may hide inside a step */
            int transition = kind == GUARD_UPLIFT || kind == GUARD_IMPACT;
            double ta = tau, ga = g0[k], tb = tau + h, gb = g1[k];
            if (gb > 0.0 && !(transition && ga > 0.0 &&
                              hidden_dip(&c, phase, &d, k, tau, ga, tau + h, gb, &tb, &gb, &near))) {
                /* started on the boundary and positive at the end: an excursion that began and
                 * came back through 0 inside the step (its end is the event) is looked for
                 * between the probes after it became positive */
                if (!(transition && ga <= 0.0 && excursion_end(&c, phase, &d, k, tau, h, gb, &ta, &ga, &tb, &gb,
                                                                near.delta)))
                    continue;
            } else if (ga <= 0.0) {
                /* started on the boundary: the crossing counts only if the indicator became
                 * positive inside the step */
                if (!transition || gb == 0.0) continue;
                double gt[9];
                probe(&c, phase, &d, k, tau, h, gt);
                for (int j = 1; j < PROBES && ga <= 0.0; j++)
                    if (gt[j] > 0.0) { ta = tau + h * j / PROBES; ga = gt[j]; }
                if (ga <= 0.0) {
                    /* never positive: in contact an uplift now; rocking that never developed
                     * settles into full contact at the end of the step */
                    double tk = rocking(phase) ? tau + h : tau;
                    if (which < 0 || tk < t_ev) { t_ev = tk; which = k; settle = rocking(phase); }
                    continue;
                }
            }
            double tk = locate(&c, phase, &d, k, ta, ga, tb, gb);
            if (which < 0 || tk < t_ev) { t_ev = tk; which = k; settle = 0; }
        }
        if (which < 0) {
            track_extrema(&c, &o, &d, tau, y, tau + h, y1);
            fill_outputs(&c, &o, phase, &d, tau + h, y1, 1);
            tau += h;
            memcpy(y, y1, sizeof(double) * c.ny);
            memcpy(k1, k7, sizeof(double) * c.ny);  /* also at a kink: k7 is f at the same (tau, y) */
            if (sn != NULL) {
                sens_advance(sn, c.nx, NULL, NULL, 0.0);
                sens_kinks(&c, sn, phase, tau, y);
            }
            memcpy(g_start, g1, sizeof(double) * MAX_GUARDS); g_start_valid = 1;
            double E = track(&c, &o, phase, tau, y);
            h = h_next;
            if (st.enabled && settled(&c, &o, &st, phase, tau, y, E)) { did_settle = 1; break; }
            if (fc.enabled && phase == 0 && tau > st.quiet && tau < tau_end && free_contact_now(&c, &o, y)) {
                sum[SUM_TAU_FREE_CONTACT] = tau;
                finish_free_contact(&c, &o, &fc, tau, y, tau_end);
                tau = tau_end;
                break;
            }
            continue;
        }
        /* advance to the event */
        double ye[MAX_NY];
        if (t_ev >= tau + h) memcpy(ye, y1, sizeof(double) * c.ny); else dense_eval(&d, t_ev, ye);
        track_extrema(&c, &o, &d, tau, y, t_ev, ye);
        fill_outputs(&c, &o, phase, &d, t_ev, ye, 1);
        if (sn != NULL) sens_advance(sn, c.nx, &c, &d, t_ev >= tau + h ? NAN : t_ev);
        if (sn != NULL) sens_kinks(&c, sn, phase, t_ev, ye);
        tau = t_ev;
        memcpy(y, ye, sizeof(double) * c.ny);
        fresh = 1; g_start_valid = 0;
        h = fmax(h_next, 1e-6);
        track(&c, &o, phase, tau, y);
        double Eb = energy(&c, phase, y);
        double xb[MAX_NX];
        memcpy(xb, y, sizeof(double) * c.nx);
        int kind = guard_info(&c, phase, which)->kind;
        if (!rocking(phase)) {
            int up = c.m->contact_guard[which].pivot;
            if (sn != NULL) sens_switch(&c, sn, 0, up, which, tau, y, NULL);
            log_event(&c, &o, EVENT_UPLIFT, tau, 0, up, xb, xb, Eb, Eb, 0, 0, 0);
            sum[SUM_N_UPLIFTS] += 1; phase = up;
            continue;
        }
        if (!settle && kind == GUARD_PEAK) {  /* the step was cut at the peak; track() noted it */
            continue;
        }
        if (!settle && kind == GUARD_OVERTURN) {
            sum[SUM_OVERTURNED] = 1; sum[SUM_TAU_OVERTURN] = tau;
            if (sn != NULL) {
                sens_switch(&c, sn, phase, phase, which, tau, y, NULL);
                for (int j = 0; j < sn->k; j++) sn->ssum[j * SSUM_N + SSUM_TAU_OVERTURN] = sn->ev_dtau[j];
            }
            log_event(&c, &o, EVENT_OVERTURN, tau, phase, phase, xb, xb, Eb, Eb, 0, 0, 0);
            break;
        }
        if (!settle && kind == GUARD_CLEARANCE) { status = ST_SINGULAR; break; }
        double s = (double)phase, energy_change;
        if (settle) {  /* the contact map of the model, as after an inadmissible impact */
            const double *arg[4] = {y, &s, c.params, &c.restitution};
            double x_contact[MAX_NX], *res[2] = {x_contact, &energy_change};
            call(&c, c.m->contact_map, arg, res);
            if (sn != NULL) {
                double f[MAX_NY], after[MAX_SENS][MAX_NX];
                c.rhs(&c, phase, tau, y, f);
                sens_map(&c, sn, c.m->contact_map_fwd, phase, y, f, ZEROS, after);
                sn->flags |= SFLAG_NONSMOOTH;
                sens_land(&c, sn, 0, tau, x_contact, after, ZEROS, SFLAG_NONSMOOTH);
            }
            memcpy(y, x_contact, sizeof(double) * c.nx);
            double Ea = energy(&c, 0, y);
            o.L_total += Eb - Ea;
            log_event(&c, &o, EVENT_ABORTED_UPLIFT, tau, phase, 0, xb, y, Eb, Ea, 0, 0, 0);
            phase = 0;
        } else { /* impact */
            int flags, pb = phase;
            int corner = -pb;  /* the new pivot corner */
            double Lb = ang_mom(&c, pb, y, corner);
            y[c.m->theta_index] = 0.0;  /* the impact happens at theta = 0 */
            double fb[MAX_NY], x_minus[MAX_NY], dtau[MAX_SENS];
            int graze = 0;
            if (sn != NULL) {
                c.rhs(&c, pb, tau, y, fb);
                sens_event_time(&c, sn, pb, which, tau, y, fb, dtau, &graze);
                memcpy(x_minus, y, sizeof(double) * c.ny);
            }
            kernel_fn map_fwd;
            phase = impact(&c, pb, tau, y, tau - tau_last_impact, &flags, &energy_change, &map_fwd);
            if (sn != NULL) {
                double after[MAX_SENS][MAX_NX];
                sens_map(&c, sn, map_fwd, pb, x_minus, fb, dtau, after);
                if (flags & FLAG_ZENO) sn->flags |= SFLAG_NONSMOOTH;
                sens_land(&c, sn, phase, tau, y, after, dtau, graze ? SFLAG_GRAZING : 0);
            }
            tau_last_impact = tau;
            double Ea = energy(&c, phase, y), La = ang_mom(&c, phase, y, corner);
            if (energy_change > 0.0) { flags |= FLAG_ENERGY_GAIN; sum[SUM_N_ENERGY_GAIN] += 1; }
            o.L_total += Eb - Ea;
            log_event(&c, &o, EVENT_IMPACT, tau, pb, phase, xb, y, Eb, Ea, Lb, La, flags);
            sum[SUM_N_IMPACTS] += 1;
            if (phase == 0) sum[SUM_N_RETURNS] += 1;
        }
        /* chained: from full contact, uplift at once if a guard is already negative */
        if (phase == 0) {
            int up = immediate_uplift(&c, tau, y);
            if (up) {
                if (tau > tau_chain) { chain = 0; tau_chain = tau; }
                if (++chain > MAX_CHAIN) { status = ST_CHAIN; break; }
                double Ec = energy(&c, 0, y);
                if (sn != NULL) {
                    double moved[MAX_SENS];
                    memcpy(moved, sn->ev_dtau, sizeof moved);
                    sens_switch(&c, sn, 0, up, 0, tau, y, moved);
                }
                log_event(&c, &o, EVENT_UPLIFT, tau, 0, up, y, y, Ec, Ec, 0, 0, 0);
                sum[SUM_N_UPLIFTS] += 1; phase = up;
            }
        }
        double E = track(&c, &o, phase, tau, y);
        if (st.enabled && settled(&c, &o, &st, phase, tau, y, E)) { did_settle = 1; break; }
    }
    if (did_settle) { sum[SUM_SETTLED] = 1; sum[SUM_TAU_SETTLED] = tau; }
    fill_outputs(&c, &o, phase, &d, tau, y, 0);  /* only reached for points at the final time */
    sum[SUM_STATUS] = status; sum[SUM_TAU_FINAL] = tau;
    sum[SUM_GROUND_WORK] = y[c.nx]; sum[SUM_DAMPING_WORK] = y[c.nx + 1]; sum[SUM_IMPACT_LOSS] = o.L_total;
    sum[SUM_N_FILLED] = (double)o.filled;
    sum[SUM_PHASE_FINAL] = phase;
    for (int i = 0; i < c.nx; i++) sum[SUM_X_FINAL + i] = y[i];
    if (sn != NULL) {
        sum[SUM_N_PEAKS] = (double)sn->n_peaks;
        for (int j = 0; j < sn->k; j++) {
            double *row = sn->ssum + j * SSUM_N;
            for (int i = 0; i < c.nx; i++) row[SSUM_X_FINAL + i] = sn->S[j][i];
            row[SSUM_GROWTH] = sn->growth[j]; row[SSUM_FLAGS] = sn->flags; row[SSUM_TAU_BREAK] = sn->tau_break;
        }
    }
    return status;
}

int rk_simulate(const double *cfg, const long *icfg, const double *exc, const double *table, long n_table,
                const double *out_tau, long n_out, double *out_y, double *out_aux, double *ev, long ev_cap,
                double *sum) {
    return simulate_run(cfg, icfg, exc, table, n_table, out_tau, n_out, out_y, out_aux, ev, ev_cap, sum, NULL);
}

/* rk_simulate with the forward sensitivities along n_sens seeds (k rows of SEED_N): their
 * summary (k rows of SSUM_N), a row of ESV_N per direction for each logged event, the
 * sensitivities at fixed t on the output grid (n_out x k x nx, or NULL) and the peaks of theta
 * (peak_cap rows of PEAK_N + 2 k; SUM_N_PEAKS says how many there were). */
int rk_simulate_sens(const double *cfg, const long *icfg, const double *exc, const double *table, long n_table,
                     const double *out_tau, long n_out, double *out_y, double *out_aux, double *ev, long ev_cap,
                     double *sum, long n_sens, const double *seeds, double *ssum, double *ev_sens, double *out_sens,
                     double *peaks, long peak_cap) {
    sens_t *sn = n_sens >= 1 && n_sens <= MAX_SENS ? calloc(1, sizeof(sens_t)) : NULL;  /* 120 kB: off the stack */
    if (sn == NULL) {
        memset(sum, 0, sizeof(double) * SUM_N);
        sum[SUM_STATUS] = ST_BAD_INPUT;
        return ST_BAD_INPUT;
    }
    sn->k = (int)n_sens; sn->seed = seeds; sn->ssum = ssum; sn->ev = ev_sens; sn->ev_cap = ev_cap; sn->out = out_sens;
    sn->peaks = peaks; sn->peak_cap = peak_cap; sn->tau_break = INFINITY;
    memset(ssum, 0, sizeof(double) * SSUM_N * n_sens);
    for (long j = 0; j < n_sens; j++) ssum[j * SSUM_N + SSUM_TAU_OVERTURN] = NAN;
    int status = simulate_run(cfg, icfg, exc, table, n_table, out_tau, n_out, out_y, out_aux, ev, ev_cap, sum, sn);
    free(sn);
    return status;
}

/* The energy above rest and the horizontal and vertical ground accelerations over g [-] at n
 * rows of a run's output (its times, phases and states x, nx a row, as rk_simulate wrote them),
 * from the same kernels as the run: what a Response computes when they are first read. Any
 * output may be NULL. A pulse's angles are taken at each row's time, or rotated from the
 * instants out_anchor (not NULL: as a step that starts there computes them; for tests). */
int rk_output_values(const double *cfg, const long *icfg, const double *exc, const double *table, long n_table,
                     long n, const double *out_tau, const double *out_phase, const double *out_x,
                     const double *out_anchor, double *out_energy, double *out_ground_acc,
                     double *out_vertical_acc) {
    ctx_t c;
    clear_context(&c);
    if (open_run(&c, cfg, icfg, exc, table, n_table) != ST_OK) return ST_BAD_INPUT;
    double E_rest = rest_energy(&c);
    for (long r = 0; r < n; r++) {
        if (out_energy != NULL) out_energy[r] = energy(&c, (int)out_phase[r], out_x + r * c.nx) - E_rest;
        anchor_angles(&c, out_anchor != NULL ? out_anchor[r] : out_tau[r]);
        c.acc_valid = 0;
        if (out_ground_acc != NULL) out_ground_acc[r] = accel(&c, out_tau[r]);
        if (out_vertical_acc != NULL) out_vertical_acc[r] = accel_vertical(&c, out_tau[r]);
    }
    return ST_OK;
}

/* n simulations with summaries only (no output grid, events counted but not logged): the
 * sweeps' entry point. Row i of each array is one case; all share one record table. */
int rk_simulate_batch(long n, const double *cfgs, const long *icfgs, const double *excs, long n_exc,
                      const double *table, long n_table, double *sums) {
    double ev[EV_N];
    int worst = ST_OK;
    for (long i = 0; i < n; i++) {
        int st = rk_simulate(cfgs + i * CFG_N, icfgs + i * ICFG_N, excs + i * n_exc, table, n_table,
                             NULL, 0, NULL, NULL, ev, 0, sums + i * SUM_N);
        if (st < worst) worst = st;
    }
    return worst;
}

/* rk_simulate_batch with the forward sensitivities along n_sens seeds per case (case i's k rows
 * of SEED_N at seeds + i k SEED_N): each case's summary and its k rows of SSUM_N. */
int rk_simulate_sens_batch(long n, const double *cfgs, const long *icfgs, const double *excs, long n_exc,
                           const double *table, long n_table, double *sums, long n_sens, const double *seeds,
                           double *ssums) {
    double ev[EV_N];
    int worst = ST_OK;
    for (long i = 0; i < n; i++) {
        int st = rk_simulate_sens(cfgs + i * CFG_N, icfgs + i * ICFG_N, excs + i * n_exc, table, n_table,
                                  NULL, 0, NULL, NULL, ev, 0, sums + i * SUM_N, n_sens, seeds + i * n_sens * SEED_N,
                                  ssums + i * n_sens * SSUM_N, NULL, NULL, NULL, 0);
        if (st < worst) worst = st;
    }
    return worst;
}
