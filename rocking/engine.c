/* The event-driven integrator of the rocking models, compiled once per code version.
 *
 * Every piece of physics (right-hand sides, guards, impact maps, energies, powers,
 * pulses) is a CasADi function generated from derive/ and code-generated to C in
 * rocking_kernels.c; this file only integrates (Dormand-Prince 5(4) with its
 * continuous extension), locates events on the dense output, and sequences the
 * phases of model.md section 2. Everything is dimensionless: tau = p t, lengths
 * over R0, accelerations over g. The layout of the config and output arrays is
 * mirrored in rocking/engine.py (see the CFG_, ICFG_, AUX_, EV_ and SUM_ names).
 */
#include <math.h>
#include <string.h>
#include "rocking_kernels.h"

#define NY 6          /* uh, theta, uh_d, th_d, W (ground work), D (damping dissipation) */
#define NQ 4          /* the mechanical part of the state */
#define WORK 2048     /* CasADi work vector; engine.py checks every kernel fits */
#define MAX_IND 4
#define MAX_CHAIN 8

/* double config */
enum { CFG_ALPHA, CFG_OMEGA, CFG_ZETA, CFG_R, CFG_THETA_OVER, CFG_RETURN_RATIO,
       CFG_CLEARANCE_RATIO, CFG_RTOL, CFG_ATOL, CFG_H_MAX, CFG_TAU_END,
       CFG_TABLE_TAU0, CFG_TABLE_DTAU, CFG_Y0, CFG_ZENO_DTAU = CFG_Y0 + NQ, CFG_N };
/* integer config */
enum { ICFG_MODEL, ICFG_LAW, ICFG_EXC, ICFG_MODE0, ICFG_MAX_STEPS, ICFG_N };
enum { MODEL_FLEXIBLE, MODEL_POINT_MASS, MODEL_BLOCK, MODEL_LINEAR };
enum { LAW_RIGID, LAW_MOMENTUM, LAW_STICKING, LAW_RESTITUTION };
enum { EXC_NONE, EXC_TABLE, EXC_MP, EXC_SINE, EXC_COSINE, EXC_RECT };
/* per output point: mode, a, E - E_rest, W, D, impact losses */
enum { AUX_MODE, AUX_A, AUX_E, AUX_W, AUX_D, AUX_L, AUX_N };
/* event rows */
enum { EV_KIND, EV_TAU, EV_MODE_BEFORE, EV_MODE_AFTER, EV_X_BEFORE, EV_X_AFTER = EV_X_BEFORE + NQ,
       EV_E_BEFORE = EV_X_AFTER + NQ, EV_E_AFTER, EV_L_BEFORE, EV_L_AFTER, EV_FLAGS, EV_N };
/* an impact that lands in full contact is an impact (its flags say why), not an event kind of its own */
enum { KIND_UPLIFT = 1, KIND_IMPACT = 2, KIND_OVERTURN = 4, KIND_ABORTED_UPLIFT = 5 };
enum { FLAG_INADMISSIBLE = 1, FLAG_RETURN = 2, FLAG_ZENO = 4, FLAG_ENERGY_GAIN = 8 };
/* summary */
enum { SUM_STATUS, SUM_TAU_FINAL, SUM_THETA_MAX, SUM_TAU_THETA_MAX, SUM_OVERTURNED, SUM_TAU_OVERTURN,
       SUM_N_IMPACTS, SUM_N_UPLIFTS, SUM_N_RETURNS, SUM_N_STEPS, SUM_N_REJECTED, SUM_N_GAIN,
       SUM_E0, SUM_E_REST, SUM_E_MAX, SUM_W, SUM_D, SUM_L, SUM_RESIDUAL, SUM_N_EVENTS,
       SUM_FILLED, SUM_N };
enum { ST_OK = 0, ST_MAX_STEPS = -1, ST_STEP_UNDERFLOW = -2, ST_NONFINITE = -3,
       ST_SINGULAR = -4, ST_CHAIN = -5, ST_BAD_INPUT = -6 };

typedef int (*kernel_fn)(const casadi_real **, casadi_real **, casadi_int *, casadi_real *, int);

typedef struct {
    const double *cfg; const long *icfg;
    const double *exc; const double *table; long n_table;
    const double *breaks; long n_breaks;
    double params[3];
    int model, law, exc_kind;
    double w[WORK]; casadi_int iw[64];
} ctx_t;

static void call(ctx_t *c, kernel_fn f, const double **arg, double **res) {
    f(arg, res, c->iw, c->w, 0);
}

/* ground acceleration over g at tau */
static double accel(ctx_t *c, double tau) {
    double a = 0.0, v = 0.0;
    const double *arg[2] = {&tau, c->exc};
    double *res[2] = {&a, &v};
    switch (c->exc_kind) {
    case EXC_TABLE: {
        double t0 = c->cfg[CFG_TABLE_TAU0], dt = c->cfg[CFG_TABLE_DTAU];
        double x = (tau - t0) / dt;
        if (x < 0.0 || x > (double)(c->n_table - 1)) return 0.0;
        long k = (long)floor(x);
        if (k >= c->n_table - 1) return c->table[c->n_table - 1];
        double f = x - (double)k;
        return (1.0 - f) * c->table[k] + f * c->table[k + 1];
    }
    case EXC_MP: call(c, excitation_mp_wavelet, arg, res); return a;
    case EXC_SINE: call(c, excitation_sine_pulse, arg, res); return a;
    case EXC_COSINE: call(c, excitation_cosine_pulse, arg, res); return a;
    case EXC_RECT: call(c, excitation_rectangular_pulse, arg, res); return a;
    default: return 0.0;
    }
}

static int rocking(int mode) { return mode != 0; }

static void rhs(ctx_t *c, int mode, double tau, const double *y, double *dy) {
    double a = accel(c, tau), s = (double)mode;
    memset(dy, 0, sizeof(double) * NY);
    if (c->model == MODEL_FLEXIBLE && rocking(mode)) {
        const double *arg[4] = {y, &s, c->params, &a};
        double *res[1] = {dy};
        call(c, flexible_rhs, arg, res);
        double pw[2];
        double *rp[1] = {pw};
        call(c, flexible_power, arg, rp);
        dy[4] = pw[0]; dy[5] = pw[1];
    } else if (c->model == MODEL_FLEXIBLE || c->model == MODEL_LINEAR) {
        double x[2] = {y[0], y[2]}, dx[2], pw[2];
        const double *arg[3] = {x, c->params, &a};
        double *res[1] = {dx}, *rp[1] = {pw};
        call(c, flexible_contact_rhs, arg, res);
        call(c, flexible_contact_power, arg, rp);
        dy[0] = dx[0]; dy[2] = dx[1]; dy[4] = pw[0]; dy[5] = pw[1];
    } else if (rocking(mode)) {
        double x[2] = {y[1], y[3]}, dx[2], pw;
        const double *arg[4] = {x, &s, c->params, &a};
        double *res[1] = {dx}, *rp[1] = {&pw};
        if (c->model == MODEL_POINT_MASS) {
            call(c, housner_point_mass_rhs, arg, res); call(c, housner_point_mass_power, arg, rp);
        } else {
            call(c, housner_rectangular_block_rhs, arg, res); call(c, housner_rectangular_block_power, arg, rp);
        }
        dy[1] = dx[0]; dy[3] = dx[1]; dy[4] = pw;
    }
}

static double energy(ctx_t *c, int mode, const double *y) {
    double e[3] = {0, 0, 0}, s = (double)mode;
    double *res[1] = {e};
    if (c->model == MODEL_FLEXIBLE && rocking(mode)) {
        const double *arg[3] = {y, &s, c->params};
        call(c, flexible_energy, arg, res);
        return e[0] + e[1] + e[2];
    }
    if (c->model == MODEL_FLEXIBLE || c->model == MODEL_LINEAR) {
        double x[2] = {y[0], y[2]};
        const double *arg[2] = {x, c->params};
        call(c, flexible_contact_energy, arg, res);
        return e[0] + e[1] + e[2];
    }
    if (!rocking(mode)) return cos(c->params[0]);
    double x[2] = {y[1], y[3]};
    const double *arg[3] = {x, &s, c->params};
    if (c->model == MODEL_POINT_MASS) call(c, housner_point_mass_energy, arg, res);
    else call(c, housner_rectangular_block_energy, arg, res);
    return e[0] + e[1];
}

/* angular momentum about corner k (+1 right, -1 left), flexible model only */
static double ang_mom(ctx_t *c, int mode, const double *y, int k) {
    if (c->model != MODEL_FLEXIBLE) return 0.0;
    double L[2], s = (double)(rocking(mode) ? mode : -k), yy[NQ];
    memcpy(yy, y, sizeof(yy));
    if (!rocking(mode)) { yy[1] = 0.0; yy[3] = 0.0; }
    const double *arg[3] = {yy, &s, c->params};
    double *res[1] = {L};
    call(c, flexible_angular_momentum, arg, res);
    return k > 0 ? L[0] : L[1];
}

/* event indicators of a mode; each fires when it falls from > 0 to <= 0 */
enum { IND_UPLIFT_RIGHT, IND_UPLIFT_LEFT, IND_IMPACT = 0, IND_OVERTURN, IND_PEAK, IND_CLEARANCE };
#define SETTLE 99     /* pseudo-indicator: rocking that never developed settles into full contact */

static int indicators(ctx_t *c, int mode, double tau, const double *y, double *g) {
    if (c->model == MODEL_LINEAR) return 0;
    if (!rocking(mode)) {
        double *res[1] = {g};
        if (c->model == MODEL_FLEXIBLE) {  /* the elastic force carries the ground motion */
            double x[2] = {y[0], y[2]};
            const double *arg[2] = {x, c->params};
            call(c, flexible_uplift_guards, arg, res);
        } else {
            double a = accel(c, tau);
            const double *arg[2] = {c->params, &a};
            if (c->model == MODEL_POINT_MASS) call(c, housner_point_mass_uplift_guards, arg, res);
            else call(c, housner_rectangular_block_uplift_guards, arg, res);
        }
        return 2;
    }
    double s = (double)mode;
    g[IND_IMPACT] = s * y[1];
    g[IND_OVERTURN] = c->cfg[CFG_THETA_OVER] - s * y[1];
    g[IND_PEAK] = s * y[3];
    if (c->model != MODEL_FLEXIBLE) return 3;
    double cl;
    const double *arg[3] = {y, &s, c->params};
    double *res[1] = {&cl};
    call(c, flexible_pivot_clearance, arg, res);
    g[IND_CLEARANCE] = cl - c->cfg[CFG_CLEARANCE_RATIO] * sin(c->params[0]);
    return 4;
}

/* --- Dormand-Prince 5(4) ------------------------------------------------------ */
static const double
    C2 = 1.0 / 5, C3 = 3.0 / 10, C4 = 4.0 / 5, C5 = 8.0 / 9,
    A21 = 1.0 / 5, A31 = 3.0 / 40, A32 = 9.0 / 40,
    A41 = 44.0 / 45, A42 = -56.0 / 15, A43 = 32.0 / 9,
    A51 = 19372.0 / 6561, A52 = -25360.0 / 2187, A53 = 64448.0 / 6561, A54 = -212.0 / 729,
    A61 = 9017.0 / 3168, A62 = -355.0 / 33, A63 = 46732.0 / 5247, A64 = 49.0 / 176, A65 = -5103.0 / 18656,
    A71 = 35.0 / 384, A73 = 500.0 / 1113, A74 = 125.0 / 192, A75 = -2187.0 / 6784, A76 = 11.0 / 84,
    E1 = 71.0 / 57600, E3 = -71.0 / 16695, E4 = 71.0 / 1920, E5 = -17253.0 / 339200, E6 = 22.0 / 525,
    E7 = -1.0 / 40,
    D1 = -12715105075.0 / 11282082432, D3 = 87487479700.0 / 32700410799,
    D4 = -10690763975.0 / 1880347072, D5 = 701980252875.0 / 199316789632,
    D6 = -1453857185.0 / 822651844, D7 = 69997945.0 / 29380423;

typedef struct { double tau0, h, r[5][NY]; } dense_t;

static void dense_eval(const dense_t *d, double tau, double *y) {
    double s = (tau - d->tau0) / d->h, s1 = 1.0 - s;
    for (int i = 0; i < NY; i++)
        y[i] = d->r[0][i] + s * (d->r[1][i] + s1 * (d->r[2][i] + s * (d->r[3][i] + s1 * d->r[4][i])));
}

/* One attempted step: y1, k7 (= f(tau+h, y1)), the error norm and the dense coefficients. */
static double dopri_step(ctx_t *c, int mode, double tau, double h, const double *y, const double *k1,
                         double *y1, double *k7, dense_t *d) {
    double k2[NY], k3[NY], k4[NY], k5[NY], k6[NY], yt[NY];
    int i;
    for (i = 0; i < NY; i++) yt[i] = y[i] + h * A21 * k1[i];
    rhs(c, mode, tau + C2 * h, yt, k2);
    for (i = 0; i < NY; i++) yt[i] = y[i] + h * (A31 * k1[i] + A32 * k2[i]);
    rhs(c, mode, tau + C3 * h, yt, k3);
    for (i = 0; i < NY; i++) yt[i] = y[i] + h * (A41 * k1[i] + A42 * k2[i] + A43 * k3[i]);
    rhs(c, mode, tau + C4 * h, yt, k4);
    for (i = 0; i < NY; i++) yt[i] = y[i] + h * (A51 * k1[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i]);
    rhs(c, mode, tau + C5 * h, yt, k5);
    for (i = 0; i < NY; i++)
        yt[i] = y[i] + h * (A61 * k1[i] + A62 * k2[i] + A63 * k3[i] + A64 * k4[i] + A65 * k5[i]);
    rhs(c, mode, tau + h, yt, k6);
    for (i = 0; i < NY; i++)
        y1[i] = y[i] + h * (A71 * k1[i] + A73 * k3[i] + A74 * k4[i] + A75 * k5[i] + A76 * k6[i]);
    rhs(c, mode, tau + h, y1, k7);
    double rtol = c->cfg[CFG_RTOL], atol = c->cfg[CFG_ATOL], err = 0.0;
    for (i = 0; i < NY; i++) {
        double e = h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
        double sc = atol + rtol * fmax(fabs(y[i]), fabs(y1[i]));
        err += (e / sc) * (e / sc);
    }
    d->tau0 = tau; d->h = h;
    for (i = 0; i < NY; i++) {
        double dy = y1[i] - y[i], bspl = h * k1[i] - dy;
        d->r[0][i] = y[i]; d->r[1][i] = dy; d->r[2][i] = bspl;
        d->r[3][i] = dy - h * k7[i] - bspl;
        d->r[4][i] = h * (D1 * k1[i] + D3 * k3[i] + D4 * k4[i] + D5 * k5[i] + D6 * k6[i] + D7 * k7[i]);
    }
    return sqrt(err / NY);
}

/* Root of indicator `which` on the dense output between ta (value ga > 0) and tb (gb <= 0). */
static double locate(ctx_t *c, int mode, const dense_t *d, int which, double ta, double ga, double tb,
                     double gb) {
    double y[NY], g[MAX_IND];
    int side = 0;
    for (int it = 0; it < 100 && tb - ta > 1e-14 * fmax(1.0, fabs(tb)); it++) {
        double tm = (ta * gb - tb * ga) / (gb - ga); /* Illinois regula falsi */
        if (!(tm > ta && tm < tb)) tm = 0.5 * (ta + tb);
        dense_eval(d, tm, y);
        indicators(c, mode, tm, y, g);
        double gm = g[which];
        if (gm > 0.0) {
            ta = tm; ga = gm;
            if (side == 1) gb *= 0.5;
            side = 1;
        } else {
            tb = tm; gb = gm;
            if (side == -1) ga *= 0.5;
            side = -1;
        }
    }
    return tb; /* the first point known to be at or past the crossing */
}

static double indicator_at(ctx_t *c, int mode, const dense_t *d, int k, double t) {
    double y[NY], g[MAX_IND];
    if (rocking(mode) && k == IND_IMPACT) {  /* s theta alone, without the other indicators */
        double s = (t - d->tau0) / d->h, s1 = 1.0 - s;
        return mode * (d->r[0][1] + s * (d->r[1][1] + s1 * (d->r[2][1] + s * (d->r[3][1] + s1 * d->r[4][1]))));
    }
    dense_eval(d, t, y);
    indicators(c, mode, t, y, g);
    return g[k];
}

/* An excursion of indicator k below zero that starts and ends inside one step (both ends
 * positive): found through the minimum between the ends, where the slope changes sign.
 * Returns 1 with a point *tb whose value *gb <= 0 if there is one. */
static int hidden_dip(ctx_t *c, int mode, const dense_t *d, int k, double t0, double g0, double t1,
                      double g1, double *tb, double *gb) {
    double h = t1 - t0, delta = 1e-7 * h;
    double s0 = indicator_at(c, mode, d, k, t0 + delta) - g0;
    double s1 = g1 - indicator_at(c, mode, d, k, t1 - delta);
    if (!(s0 < 0.0 && s1 > 0.0)) return 0;  /* no interior minimum */
    double a = t0, b = t1;
    for (int it = 0; it < 40 && b - a > 1e-6 * h; it++) {
        double m = 0.5 * (a + b), gm = indicator_at(c, mode, d, k, m);
        if (gm <= 0.0) { *tb = m; *gb = gm; return 1; }
        if (indicator_at(c, mode, d, k, m + delta) - gm < 0.0) a = m; else b = m;
    }
    return 0;
}

typedef struct {
    const double *out_tau; long n_out; double *out_y; double *out_aux;
    double *ev; long ev_cap; double *sum;
    long filled;
    double E0, E_rest, L_total;
} out_t;

static void log_event(out_t *o, int kind, double tau, int mb, int ma, const double *xb, const double *xa,
                      double Eb, double Ea, double Lb, double La, int flags) {
    long n = (long)o->sum[SUM_N_EVENTS];
    o->sum[SUM_N_EVENTS] = (double)(n + 1);
    if (n >= o->ev_cap) return;
    double *row = o->ev + n * EV_N;
    row[EV_KIND] = kind; row[EV_TAU] = tau; row[EV_MODE_BEFORE] = mb; row[EV_MODE_AFTER] = ma;
    for (int i = 0; i < NQ; i++) { row[EV_X_BEFORE + i] = xb[i]; row[EV_X_AFTER + i] = xa[i]; }
    row[EV_E_BEFORE] = Eb; row[EV_E_AFTER] = Ea; row[EV_L_BEFORE] = Lb; row[EV_L_AFTER] = La;
    row[EV_FLAGS] = flags;
}

static void track(ctx_t *c, out_t *o, int mode, double tau, const double *y) {
    double th = fabs(y[1]);
    if (th > o->sum[SUM_THETA_MAX]) { o->sum[SUM_THETA_MAX] = th; o->sum[SUM_TAU_THETA_MAX] = tau; }
    double E = energy(c, mode, y);
    if (E - o->E_rest > o->sum[SUM_E_MAX]) o->sum[SUM_E_MAX] = E - o->E_rest;
    double res = fabs((E - o->E0) - (y[4] - y[5] - o->L_total));
    if (res > o->sum[SUM_RESIDUAL]) o->sum[SUM_RESIDUAL] = res;
}

static void fill_outputs(ctx_t *c, out_t *o, int mode, const dense_t *d, double tau_to, const double *y_to,
                         int use_dense) {
    while (o->filled < o->n_out && o->out_tau[o->filled] <= tau_to) {
        double t = o->out_tau[o->filled], y[NY];
        if (use_dense) dense_eval(d, t, y); else memcpy(y, y_to, sizeof(y));
        double *row = o->out_y + o->filled * NQ, *aux = o->out_aux + o->filled * AUX_N;
        for (int i = 0; i < NQ; i++) row[i] = y[i];
        aux[AUX_MODE] = mode; aux[AUX_A] = accel(c, t); aux[AUX_E] = energy(c, mode, y) - o->E_rest;
        aux[AUX_W] = y[4]; aux[AUX_D] = y[5]; aux[AUX_L] = o->L_total;
        o->filled++;
    }
}

/* Predicted rocking amplitude over alpha of a rigid point mass leaving theta = 0 at rate th_d. */
static double predicted_amplitude_ratio(double alpha, double th_d) {
    double arg = cos(alpha) + 0.5 * th_d * th_d;
    if (arg >= 1.0) return 1.0;  /* enough to reach the vertical */
    return (alpha - acos(arg)) / alpha;
}

/* The post-impact state of the chosen law, with the admissibility and return-to-contact tests.
 * Returns the new mode; sets *flags. */
static int impact(ctx_t *c, int mode, double *y, double tau_since_last, int *flags) {
    double s = (double)mode, r = c->cfg[CFG_R], alpha = c->params[0];
    double xm[NQ] = {y[0], 0.0, y[2], y[3]}, xp[NQ];
    *flags = 0;
    if (c->model == MODEL_FLEXIBLE) {
        const double *arg[4] = {xm, &s, c->params, &r};
        double *res[1] = {xp};
        kernel_fn law = c->law == LAW_RIGID ? flexible_impact_rigid
                      : c->law == LAW_MOMENTUM ? flexible_impact_momentum
                      : c->law == LAW_STICKING ? flexible_impact_sticking : flexible_impact_restitution;
        call(c, law, arg, res);
        int full = c->law == LAW_STICKING;
        if (!full && -s * xp[3] <= 0.0) { full = 1; *flags |= FLAG_INADMISSIBLE; }
        if (!full && predicted_amplitude_ratio(alpha, xp[3]) < c->cfg[CFG_RETURN_RATIO]) {
            full = 1; *flags |= FLAG_RETURN;
        }
        if (!full && tau_since_last < c->cfg[CFG_ZENO_DTAU]) { full = 1; *flags |= FLAG_ZENO; }
        if (full && c->law != LAW_STICKING) call(c, flexible_impact_sticking, arg, res);
        memcpy(y, xp, sizeof(xp));
        return full ? 0 : -mode;
    }
    /* Housner models: the law's ratio on the rotation rate; sticking brings the block to rest. */
    double ratio;
    const double *arg[1] = {c->params};
    double *res[1] = {&ratio};
    if (c->law == LAW_RESTITUTION) ratio = r;
    else if (c->law == LAW_STICKING) ratio = 0.0;
    else if (c->model == MODEL_POINT_MASS) call(c, housner_point_mass_restitution, arg, res);
    else call(c, housner_rectangular_block_restitution, arg, res);
    double th_d = ratio * y[3];
    int full = c->law == LAW_STICKING;
    if (!full && -s * th_d <= 0.0) { full = 1; *flags |= FLAG_INADMISSIBLE; }
    if (!full && predicted_amplitude_ratio(alpha, th_d) < c->cfg[CFG_RETURN_RATIO]) { full = 1; *flags |= FLAG_RETURN; }
    if (!full && tau_since_last < c->cfg[CFG_ZENO_DTAU]) { full = 1; *flags |= FLAG_ZENO; }
    y[0] = 0.0; y[1] = 0.0; y[2] = 0.0; y[3] = full ? 0.0 : th_d;
    return full ? 0 : -mode;
}

/* In full contact, uplift at once where a guard is already negative (chained transitions). */
static int immediate_uplift(ctx_t *c, double tau, const double *y) {
    double g[MAX_IND];
    int n = indicators(c, 0, tau, y, g);
    if (n < 2) return 0;
    if (g[IND_UPLIFT_RIGHT] < 0.0 && g[IND_UPLIFT_RIGHT] <= g[IND_UPLIFT_LEFT]) return 1;
    if (g[IND_UPLIFT_LEFT] < 0.0) return -1;
    return 0;
}

/* The kinks of a pulse in tau (its start and end), where steps must stop. */
static long pulse_breaks(int kind, const double *p, double *out) {
    const double pi = 3.14159265358979323846;
    switch (kind) {
    case EXC_MP: { double half = pi * p[2] / p[1]; out[0] = p[4] - half; out[1] = p[4] + half; return 2; }
    case EXC_SINE: case EXC_COSINE: out[0] = 0.0; out[1] = 2.0 * pi / p[1]; return 2;
    case EXC_RECT: out[0] = 0.0; out[1] = p[1]; return 2;
    default: return 0;
    }
}

int rk_simulate(const double *cfg, const long *icfg, const double *exc, const double *table, long n_table,
                const double *out_tau, long n_out, double *out_y, double *out_aux, double *ev, long ev_cap,
                double *sum) {
    static ctx_t proto;  /* zeroed template; the context itself lives on the stack */
    ctx_t c = proto;
    double breaks[2];
    c.cfg = cfg; c.icfg = icfg; c.exc = exc; c.table = table; c.n_table = n_table;
    c.n_breaks = pulse_breaks((int)icfg[ICFG_EXC], exc, breaks);
    c.breaks = breaks;
    long n_breaks = c.n_breaks;
    c.params[0] = cfg[CFG_ALPHA]; c.params[1] = cfg[CFG_OMEGA]; c.params[2] = cfg[CFG_ZETA];
    c.model = (int)icfg[ICFG_MODEL]; c.law = (int)icfg[ICFG_LAW]; c.exc_kind = (int)icfg[ICFG_EXC];
    out_t o = {out_tau, n_out, out_y, out_aux, ev, ev_cap, sum, 0, 0.0, 0.0, 0.0};
    memset(sum, 0, sizeof(double) * SUM_N);

    int mode = (int)icfg[ICFG_MODE0];
    double y[NY] = {0}, k1[NY], y1[NY], k7[NY];
    for (int i = 0; i < NQ; i++) y[i] = cfg[CFG_Y0 + i];
    double tau = 0.0, tau_end = cfg[CFG_TAU_END], h_max = cfg[CFG_H_MAX];
    double h = fmin(h_max, 1e-3), tau_last_impact = -INFINITY;
    long max_steps = icfg[ICFG_MAX_STEPS], bp = 0;
    o.E_rest = (c.model == MODEL_LINEAR) ? energy(&c, 0, (double[NY]){0}) : cos(c.params[0]);
    o.E0 = energy(&c, mode, y);
    sum[SUM_E0] = o.E0; sum[SUM_E_REST] = o.E_rest;
    int status = ST_OK, fresh = 1, chain = 0;
    double tau_chain = -INFINITY;  /* the instant of the current chain of transitions */
    dense_t d;

    if (rocking(mode) && c.model == MODEL_FLEXIBLE) {
        double g0[MAX_IND];
        indicators(&c, mode, tau, y, g0);
        if (g0[IND_CLEARANCE] <= 0.0) status = ST_SINGULAR;  /* starts with the mass over the pivot */
    }
    if (mode == 0) {
        int up = immediate_uplift(&c, tau, y);
        if (up) {
            log_event(&o, KIND_UPLIFT, tau, 0, up, y, y, o.E0, o.E0, 0, 0, 0);
            sum[SUM_N_UPLIFTS] += 1; mode = up;
        }
    }
    fill_outputs(&c, &o, mode, &d, tau, y, 0);
    track(&c, &o, mode, tau, y);

    while (status == ST_OK && tau < tau_end) {
        if ((long)sum[SUM_N_STEPS] + (long)sum[SUM_N_REJECTED] >= max_steps) { status = ST_MAX_STEPS; break; }
        if (fresh) { rhs(&c, mode, tau, y, k1); fresh = 0; }
        while (bp < n_breaks && breaks[bp] <= tau * (1 + 1e-15) + 1e-15) bp++;
        double limit = tau_end;
        if (bp < n_breaks && breaks[bp] < limit) limit = breaks[bp];
        if (c.exc_kind == EXC_TABLE) {
            double t0 = cfg[CFG_TABLE_TAU0], dt = cfg[CFG_TABLE_DTAU];
            double k = fmax(floor((tau - t0) / dt + 1e-9) + 1.0, 0.0);  /* the next sample, or the first */
            double next = t0 + k * dt;
            if (k >= 0 && k <= (double)(n_table - 1) && next > tau && next < limit) limit = next;
        }
        h = fmin(h, h_max);
        double h_wanted = h;  /* the controller's step, kept when a kink cuts this one short */
        int to_limit = 0;
        if (tau + h >= limit) { h = limit - tau; to_limit = 1; }
        if (h <= 1e-14 * fmax(1.0, fabs(tau))) {
            if (to_limit) { tau = limit; fresh = 1; h = h_wanted; continue; }
            status = ST_STEP_UNDERFLOW; break;
        }
        double err = dopri_step(&c, mode, tau, h, y, k1, y1, k7, &d);
        if (!isfinite(err)) { err = 1e10; }
        if (err > 1.0) {
            sum[SUM_N_REJECTED] += 1;
            h *= fmax(0.2, 0.9 * pow(err, -0.2));
            continue;
        }
        sum[SUM_N_STEPS] += 1;
        for (int i = 0; i < NY; i++) if (!isfinite(y1[i])) status = ST_NONFINITE;
        if (status) break;
        double h_next = h * fmin(5.0, fmax(0.2, 0.9 * pow(fmax(err, 1e-10), -0.2)));
        if (to_limit) h_next = fmax(h_next, h_wanted);

        /* events on this step: the earliest falling crossing */
        double g0[MAX_IND], g1[MAX_IND];
        int n0 = indicators(&c, mode, tau, y, g0);
        indicators(&c, mode, tau + h, y1, g1);
        int which = -1;
        double t_ev = tau + h;
        for (int k = 0; k < n0; k++) {
            double tb = tau + h, gb = g1[k];
            if (gb > 0.0) {
                /* both ends positive: a grazing uplift or impact may still hide inside the step */
                int graze = !rocking(mode) || k == IND_IMPACT;
                if (!(graze && g0[k] > 0.0 && hidden_dip(&c, mode, &d, k, tau, g0[k], tau + h, gb, &tb, &gb)))
                    continue;
            }
            double ta = tau, ga = g0[k];
            if (ga <= 0.0) {
                /* started on the boundary (just after an uplift or an impact): the crossing
                 * counts only if the indicator became positive inside the step */
                int starts_on_guard = !rocking(mode) || k == IND_IMPACT;
                if (!starts_on_guard || gb == 0.0) continue;
                double yt[NY], gt[MAX_IND];
                for (int j = 1; j < 8 && ga <= 0.0; j++) {
                    double tj = tau + h * j / 8.0;
                    dense_eval(&d, tj, yt);
                    indicators(&c, mode, tj, yt, gt);
                    if (gt[k] > 0.0) { ta = tj; ga = gt[k]; }
                }
                if (ga <= 0.0) {
                    /* never positive: in contact an uplift now; rocking that never developed
                     * settles into full contact at the end of the step */
                    double tk = rocking(mode) ? tau + h : tau;
                    if (which < 0 || tk < t_ev) { t_ev = tk; which = rocking(mode) ? SETTLE : k; }
                    continue;
                }
            }
            double tk = locate(&c, mode, &d, k, ta, ga, tb, gb);
            if (which < 0 || tk < t_ev) { t_ev = tk; which = k; }
        }
        if (which < 0) {
            fill_outputs(&c, &o, mode, &d, tau + h, y1, 1);
            tau += h;
            memcpy(y, y1, sizeof(y));
            memcpy(k1, k7, sizeof(k1));
            if (to_limit) fresh = 1;
            track(&c, &o, mode, tau, y);
            h = h_next;
            continue;
        }
        /* advance to the event */
        double ye[NY];
        if (t_ev >= tau + h) memcpy(ye, y1, sizeof(ye)); else dense_eval(&d, t_ev, ye);
        fill_outputs(&c, &o, mode, &d, t_ev, ye, 1);
        tau = t_ev;
        memcpy(y, ye, sizeof(y));
        fresh = 1;
        h = fmax(h_next, 1e-6);
        track(&c, &o, mode, tau, y);
        double Eb = energy(&c, mode, y);
        double xb[NQ] = {y[0], y[1], y[2], y[3]};
        if (!rocking(mode)) {
            int up = which == IND_UPLIFT_RIGHT ? 1 : -1;
            log_event(&o, KIND_UPLIFT, tau, 0, up, xb, xb, Eb, Eb, 0, 0, 0);
            sum[SUM_N_UPLIFTS] += 1; mode = up;
            continue;
        }
        if (which == IND_PEAK) {
            if (fabs(y[1]) > sum[SUM_THETA_MAX]) { sum[SUM_THETA_MAX] = fabs(y[1]); sum[SUM_TAU_THETA_MAX] = tau; }
            continue;
        }
        if (which == IND_OVERTURN) {
            sum[SUM_OVERTURNED] = 1; sum[SUM_TAU_OVERTURN] = tau;
            log_event(&o, KIND_OVERTURN, tau, mode, mode, xb, xb, Eb, Eb, 0, 0, 0);
            break;
        }
        if (which == IND_CLEARANCE) { status = ST_SINGULAR; break; }
        if (which == SETTLE) {
            double xa[NQ] = {y[0], 0.0, y[2] + cos(c.params[0]) * y[3], 0.0};
            y[1] = 0.0; y[3] = 0.0; y[2] = xa[2];
            if (c.model != MODEL_FLEXIBLE) { y[2] = 0.0; xa[2] = 0.0; }
            double Ea = energy(&c, 0, y);
            o.L_total += Eb - Ea;
            log_event(&o, KIND_ABORTED_UPLIFT, tau, mode, 0, xb, xa, Eb, Ea, 0, 0, 0);
            mode = 0;
        } else { /* impact */
            int flags, mb = mode;
            int corner = -mb;  /* the new pivot corner */
            double Lb = ang_mom(&c, mb, y, corner);
            y[1] = 0.0;
            mode = impact(&c, mb, y, tau - tau_last_impact, &flags);
            tau_last_impact = tau;
            double Ea = energy(&c, mode, y), La = ang_mom(&c, mode == 0 ? 0 : mode, y, corner);
            if (Ea > Eb) { flags |= FLAG_ENERGY_GAIN; sum[SUM_N_GAIN] += 1; }
            o.L_total += Eb - Ea;
            double xa[NQ] = {y[0], y[1], y[2], y[3]};
            log_event(&o, KIND_IMPACT, tau, mb, mode, xb, xa, Eb, Ea, Lb, La, flags);
            sum[SUM_N_IMPACTS] += 1;
            if (mode == 0) sum[SUM_N_RETURNS] += 1;
        }
        /* chained: from full contact, uplift at once if a guard is already negative */
        if (mode == 0) {
            int up = immediate_uplift(&c, tau, y);
            if (up) {
                if (tau > tau_chain) { chain = 0; tau_chain = tau; }
                if (++chain > MAX_CHAIN) { status = ST_CHAIN; break; }
                double Ec = energy(&c, 0, y), xc[NQ] = {y[0], y[1], y[2], y[3]};
                log_event(&o, KIND_UPLIFT, tau, 0, up, xc, xc, Ec, Ec, 0, 0, 0);
                sum[SUM_N_UPLIFTS] += 1; mode = up;
            }
        }
        track(&c, &o, mode, tau, y);
    }
    fill_outputs(&c, &o, mode, &d, tau, y, 0);  /* only reached for points at the final time */
    sum[SUM_STATUS] = status; sum[SUM_TAU_FINAL] = tau;
    sum[SUM_W] = y[4]; sum[SUM_D] = y[5]; sum[SUM_L] = o.L_total;
    sum[SUM_FILLED] = (double)o.filled;
    return status;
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
