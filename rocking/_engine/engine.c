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
 * What is here: Dormand-Prince 5(4) with its continuous extension, event location on the
 * dense output (with a search for excursions that start and end inside one step), and one
 * phase machine: full contact (phase 0) and rocking on corner s (phase s = +1 or -1).
 * The state is y = (x, W, D): the model's state, the work of the ground motion and the
 * energy dissipated by damping. Everything is dimensionless (tau = p t).
 */
#include <math.h>
#include <string.h>
#include "rocking_kernels.h"  /* the kernels, then the interface (rocking/_engine/layout.py) */

#define MAX_CHAIN 8

typedef struct {
    const double *cfg; const long *icfg;
    const double *exc; const double *table; long n_table;
    const model_t *m; const pulse_t *pulse;
    const double *params; double limits[2], restitution;
    int law, exc_kind, nx, nq, ny;
    /* the last ground acceleration evaluated: the last two stages of a step, the guards at its
     * end and the next step's first stage all read it at the same instant */
    double acc_tau, acc_value; int acc_valid;
    double w[WORK]; casadi_int iw[IWORK];
} ctx_t;

static void call(ctx_t *c, kernel_fn f, const double **arg, double **res) {
    f(arg, res, c->iw, c->w, 0);
}

/* ground acceleration over g at tau: a record's samples linearly interpolated, or a pulse */
static double accel_uncached(ctx_t *c, double tau) {
    if (c->exc_kind == EXC_TABLE) {
        double t0 = c->cfg[CFG_TABLE_TAU0], dt = c->cfg[CFG_TABLE_DTAU];
        double x = (tau - t0) / dt;
        if (x < 0.0 || x > (double)(c->n_table - 1)) return 0.0;
        long k = (long)floor(x);
        if (k >= c->n_table - 1) return c->table[c->n_table - 1];
        double f = x - (double)k;
        return (1.0 - f) * c->table[k] + f * c->table[k + 1];
    }
    if (c->pulse == NULL) return 0.0;
    double a = 0.0, v = 0.0;
    const double *arg[2] = {&tau, c->exc};
    double *res[2] = {&a, &v};
    call(c, c->pulse->acceleration, arg, res);
    return a;
}

static double accel(ctx_t *c, double tau) {
    if (!(c->acc_valid && tau == c->acc_tau)) {
        c->acc_value = accel_uncached(c, tau); c->acc_tau = tau; c->acc_valid = 1;
    }
    return c->acc_value;
}

static int rocking(int phase) { return phase != 0; }

static void rhs(ctx_t *c, int phase, double tau, const double *y, double *dy) {
    double a = accel(c, tau), s = (double)phase, power[2] = {0.0, 0.0};
    memset(dy, 0, sizeof(double) * c->ny);
    double *res[2] = {dy, power};
    if (rocking(phase)) {
        const double *arg[4] = {y, &s, c->params, &a};
        call(c, c->m->rocking_rhs, arg, res);
    } else {
        const double *arg[3] = {y, c->params, &a};
        call(c, c->m->contact_rhs, arg, res);
    }
    dy[c->nx] = power[0]; dy[c->nx + 1] = power[1];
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
    double a = c->m->contact_guards_need_a ? accel(c, tau) : 0.0;
    const double *arg[3] = {y, c->params, &a};
    call(c, c->m->contact_guards, arg, res);
    return c->m->n_contact_guards;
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

typedef struct { double tau0, h, r[5][MAX_NY]; int ny; } dense_t;

static double dense_component(const dense_t *d, double tau, int i) {
    double s = (tau - d->tau0) / d->h, s1 = 1.0 - s;
    return d->r[0][i] + s * (d->r[1][i] + s1 * (d->r[2][i] + s * (d->r[3][i] + s1 * d->r[4][i])));
}

/* the first n entries of the state at tau (the guards need the model's state only, not W, D) */
static void dense_eval_n(const dense_t *d, double tau, double *y, int n) {
    double s = (tau - d->tau0) / d->h, s1 = 1.0 - s;
    for (int i = 0; i < n; i++)
        y[i] = d->r[0][i] + s * (d->r[1][i] + s1 * (d->r[2][i] + s * (d->r[3][i] + s1 * d->r[4][i])));
}

static void dense_eval(const dense_t *d, double tau, double *y) { dense_eval_n(d, tau, y, d->ny); }

/* One attempted step: y1, k7 (= f(tau+h, y1)), the error norm and the dense coefficients. */
static double dopri_step(ctx_t *c, int phase, double tau, double h, const double *y, const double *k1,
                         double *y1, double *k7, dense_t *d) {
    double k2[MAX_NY], k3[MAX_NY], k4[MAX_NY], k5[MAX_NY], k6[MAX_NY], yt[MAX_NY];
    int i, ny = c->ny;
    for (i = 0; i < ny; i++) yt[i] = y[i] + h * A21 * k1[i];
    rhs(c, phase, tau + C2 * h, yt, k2);
    for (i = 0; i < ny; i++) yt[i] = y[i] + h * (A31 * k1[i] + A32 * k2[i]);
    rhs(c, phase, tau + C3 * h, yt, k3);
    for (i = 0; i < ny; i++) yt[i] = y[i] + h * (A41 * k1[i] + A42 * k2[i] + A43 * k3[i]);
    rhs(c, phase, tau + C4 * h, yt, k4);
    for (i = 0; i < ny; i++) yt[i] = y[i] + h * (A51 * k1[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i]);
    rhs(c, phase, tau + C5 * h, yt, k5);
    for (i = 0; i < ny; i++)
        yt[i] = y[i] + h * (A61 * k1[i] + A62 * k2[i] + A63 * k3[i] + A64 * k4[i] + A65 * k5[i]);
    rhs(c, phase, tau + h, yt, k6);
    for (i = 0; i < ny; i++)
        y1[i] = y[i] + h * (A71 * k1[i] + A73 * k3[i] + A74 * k4[i] + A75 * k5[i] + A76 * k6[i]);
    rhs(c, phase, tau + h, y1, k7);
    double rtol = c->cfg[CFG_RTOL], atol = c->cfg[CFG_ATOL], err = 0.0;
    for (i = 0; i < ny; i++) {
        double e = h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
        double sc = atol + rtol * fmax(fabs(y[i]), fabs(y1[i]));
        err += (e / sc) * (e / sc);
    }
    d->tau0 = tau; d->h = h; d->ny = ny;
    for (i = 0; i < ny; i++) {
        double dy = y1[i] - y[i], bspl = h * k1[i] - dy;
        d->r[0][i] = y[i]; d->r[1][i] = dy; d->r[2][i] = bspl;
        d->r[3][i] = dy - h * k7[i] - bspl;
        d->r[4][i] = h * (D1 * k1[i] + D3 * k3[i] + D4 * k4[i] + D5 * k5[i] + D6 * k6[i] + D7 * k7[i]);
    }
    return sqrt(err / ny);
}

/* Root of indicator `which` on the dense output between ta (value ga > 0) and tb (gb <= 0). */
static double locate(ctx_t *c, int phase, const dense_t *d, int which, double ta, double ga, double tb,
                     double gb) {
    double y[MAX_NY], g[MAX_GUARDS];
    int side = 0;
    for (int it = 0; it < 100 && tb - ta > 1e-14 * fmax(1.0, fabs(tb)); it++) {
        double tm = (ta * gb - tb * ga) / (gb - ga); /* Illinois regula falsi */
        if (!(tm > ta && tm < tb)) tm = 0.5 * (ta + tb);
        dense_eval_n(d, tm, y, c->nx);
        indicators(c, phase, tm, y, g);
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

static double indicator_at(ctx_t *c, int phase, const dense_t *d, int k, double t) {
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
typedef struct { double delta, g[2][MAX_GUARDS]; int have; } near_ends_t;

static double near_end(ctx_t *c, int phase, const dense_t *d, int k, double t0, double t1, int end,
                       near_ends_t *near) {
    double t = end ? t1 - near->delta : t0 + near->delta;
    if (guard_info(c, phase, k)->state_index >= 0) return indicator_at(c, phase, d, k, t);
    if (!near->have) {
        double y[MAX_NY];
        for (int e = 0; e < 2; e++) {
            double te = e ? t1 - near->delta : t0 + near->delta;
            dense_eval_n(d, te, y, c->nx);
            indicators(c, phase, te, y, near->g[e]);
        }
        near->have = 1;
    }
    return near->g[end][k];
}

/* An excursion of indicator k below zero that starts and ends inside one step (both ends
 * positive): found through the minimum between the ends, where the slope changes sign.
 * Returns 1 with a point *tb whose value *gb <= 0 if there is one. */
static int hidden_dip(ctx_t *c, int phase, const dense_t *d, int k, double t0, double g0, double t1,
                      double g1, double *tb, double *gb, near_ends_t *near) {
    double h = t1 - t0, delta = near->delta;
    double s0 = near_end(c, phase, d, k, t0, t1, 0, near) - g0;
    double s1 = g1 - near_end(c, phase, d, k, t0, t1, 1, near);
    if (!(s0 < 0.0 && s1 > 0.0)) return 0;  /* no interior minimum */
    double a = t0, b = t1;
    for (int it = 0; it < 40 && b - a > 1e-6 * h; it++) {
        double m = 0.5 * (a + b), gm = indicator_at(c, phase, d, k, m);
        if (gm <= 0.0) { *tb = m; *gb = gm; return 1; }
        if (indicator_at(c, phase, d, k, m + delta) - gm < 0.0) a = m; else b = m;
    }
    return 0;
}

typedef struct {
    const double *out_tau; long n_out; double *out_y; double *out_aux;
    double *ev; long ev_cap; double *sum;
    long filled;
    double E0, E_rest, L_total;
} out_t;

static void log_event(ctx_t *c, out_t *o, int kind, double tau, int pb, int pa, const double *xb,
                      const double *xa, double Eb, double Ea, double Lb, double La, int flags) {
    long n = (long)o->sum[SUM_N_EVENTS];
    o->sum[SUM_N_EVENTS] = (double)(n + 1);
    if (n >= o->ev_cap) return;
    double *row = o->ev + n * EV_N;
    memset(row, 0, sizeof(double) * EV_N);
    row[EV_KIND] = kind; row[EV_TAU] = tau; row[EV_PHASE_BEFORE] = pb; row[EV_PHASE_AFTER] = pa;
    for (int i = 0; i < c->nx; i++) { row[EV_X_BEFORE + i] = xb[i]; row[EV_X_AFTER + i] = xa[i]; }
    row[EV_ENERGY_BEFORE] = Eb; row[EV_ENERGY_AFTER] = Ea; row[EV_ANG_MOM_BEFORE] = Lb;
    row[EV_ANG_MOM_AFTER] = La; row[EV_FLAGS] = flags;
}

static void note_coordinate(out_t *o, int i, double value, double tau) {
    if (fabs(value) > o->sum[SUM_COORD_ABS_MAX + i]) {
        o->sum[SUM_COORD_ABS_MAX + i] = fabs(value); o->sum[SUM_TAU_COORD_ABS_MAX + i] = tau;
    }
}

static void track(ctx_t *c, out_t *o, int phase, double tau, const double *y) {
    if (c->m->theta_index >= 0) {
        double th = fabs(y[c->m->theta_index]);
        if (th > o->sum[SUM_THETA_MAX]) { o->sum[SUM_THETA_MAX] = th; o->sum[SUM_TAU_THETA_MAX] = tau; }
    }
    for (int i = 0; i < c->nq; i++) note_coordinate(o, i, y[i], tau);
    double E = energy(c, phase, y);
    if (E - o->E_rest > o->sum[SUM_ENERGY_MAX]) o->sum[SUM_ENERGY_MAX] = E - o->E_rest;
    double res = fabs((E - o->E0) - (y[c->nx] - y[c->nx + 1] - o->L_total));
    if (res > o->sum[SUM_RESIDUAL_MAX]) o->sum[SUM_RESIDUAL_MAX] = res;
}

/* The extrema of every coordinate inside an accepted step [ta, tb] of the dense output: where
 * its rate changes sign, the root of the rate (a non-terminal event: the step goes on). */
static void track_extrema(ctx_t *c, out_t *o, const dense_t *d, double ta, const double *ya, double tb,
                          const double *yb) {
    for (int i = 0; i < c->nq; i++) {
        int r = c->nq + i;
        double a = ta, b = tb, fa = ya[r], fb = yb[r];
        if (!(fa * fb < 0.0)) continue;
        int side = 0;
        for (int it = 0; it < 60 && b - a > 1e-14 * fmax(1.0, fabs(b)); it++) {
            double m = (a * fb - b * fa) / (fb - fa);  /* Illinois regula falsi, as locate() */
            if (!(m > a && m < b)) m = 0.5 * (a + b);
            double fm = dense_component(d, m, r);
            if (fm == 0.0) { a = b = m; break; }
            if ((fm < 0.0) == (fa < 0.0)) {
                a = m; fa = fm;
                if (side == 1) fb *= 0.5;
                side = 1;
            } else {
                b = m; fb = fm;
                if (side == -1) fa *= 0.5;
                side = -1;
            }
        }
        double t = 0.5 * (a + b);
        note_coordinate(o, i, dense_component(d, t, i), t);
    }
}

static void fill_outputs(ctx_t *c, out_t *o, int phase, const dense_t *d, double tau_to, const double *y_to,
                         int use_dense) {
    while (o->filled < o->n_out && o->out_tau[o->filled] <= tau_to) {
        double t = o->out_tau[o->filled], y[MAX_NY];
        if (use_dense) dense_eval(d, t, y); else memcpy(y, y_to, sizeof(double) * c->ny);
        double *row = o->out_y + o->filled * c->nx, *aux = o->out_aux + o->filled * AUX_N;
        for (int i = 0; i < c->nx; i++) row[i] = y[i];
        aux[AUX_PHASE] = phase; aux[AUX_GROUND_ACC] = accel(c, t); aux[AUX_ENERGY] = energy(c, phase, y) - o->E_rest;
        aux[AUX_GROUND_WORK] = y[c->nx]; aux[AUX_DAMPING_WORK] = y[c->nx + 1]; aux[AUX_IMPACT_LOSS] = o->L_total;
        o->filled++;
    }
}

/* The post-impact state of the chosen law, with the admissibility and return-to-contact
 * tests. Returns the new phase; sets *flags and *energy_change (of the map applied). */
static int impact(ctx_t *c, int phase, double *y, double tau_since_last, int *flags, double *energy_change) {
    const model_t *m = c->m;
    double s = (double)phase, s_new = -s, x_plus[MAX_NX], test;
    const double *arg[4] = {y, &s, c->params, &c->restitution};
    double *res[2] = {x_plus, energy_change};
    *flags = 0;
    call(c, m->impact[c->law], arg, res);
    int full = m->full_contact_law[c->law];
    if (!full) {
        const double *adm_arg[2] = {x_plus, &s_new};
        double *adm_res[1] = {&test};
        call(c, m->admissibility, adm_arg, adm_res);
        if (test <= 0.0) { full = 1; *flags |= FLAG_INADMISSIBLE; }
    }
    if (!full) {
        const double *est_arg[2] = {x_plus, c->params};
        double *est_res[1] = {&test};
        call(c, m->return_estimate, est_arg, est_res);
        if (test < c->cfg[CFG_RETURN_RATIO]) { full = 1; *flags |= FLAG_RETURN; }
    }
    if (!full && tau_since_last < c->cfg[CFG_ZENO_DTAU]) { full = 1; *flags |= FLAG_ZENO; }
    if (full && !m->full_contact_law[c->law]) call(c, m->contact_map, arg, res);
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

int rk_simulate(const double *cfg, const long *icfg, const double *exc, const double *table, long n_table,
                const double *out_tau, long n_out, double *out_y, double *out_aux, double *ev, long ev_cap,
                double *sum) {
    static ctx_t proto;  /* zeroed template; the context itself lives on the stack */
    ctx_t c = proto;
    memset(sum, 0, sizeof(double) * SUM_N);
    long model = icfg[ICFG_MODEL], law = icfg[ICFG_LAW], exc_kind = icfg[ICFG_EXCITATION];
    if (model < 0 || model >= N_MODELS || law < 0 || law >= N_LAWS || exc_kind < 0 || exc_kind >= N_EXCITATIONS) {
        sum[SUM_STATUS] = ST_BAD_INPUT;
        return ST_BAD_INPUT;
    }
    c.cfg = cfg; c.icfg = icfg; c.exc = exc; c.table = table; c.n_table = n_table;
    c.m = &rk_models[model]; c.law = (int)law; c.exc_kind = (int)exc_kind;
    c.pulse = exc_kind >= EXC_FIRST_PULSE ? &rk_pulses[exc_kind - EXC_FIRST_PULSE] : NULL;
    c.params = cfg + CFG_PARAMS; c.restitution = cfg[CFG_RESTITUTION];
    c.limits[0] = cfg[CFG_OVERTURN_ANGLE]; c.limits[1] = cfg[CFG_CLEARANCE_RATIO];
    c.nx = c.m->nx; c.nq = c.m->nq; c.ny = c.nx + 2;
    int phase = (int)icfg[ICFG_PHASE0];
    if (phase != 0 && (c.m->theta_index < 0 || phase * phase != 1)) {
        sum[SUM_STATUS] = ST_BAD_INPUT;
        return ST_BAD_INPUT;
    }

    double breaks[2];
    long n_breaks = 0, bp = 0;
    if (c.pulse != NULL) {
        const double *arg[1] = {exc};
        double *res[1] = {breaks};
        call(&c, c.pulse->support, arg, res);
        n_breaks = 2;
    }
    out_t o = {out_tau, n_out, out_y, out_aux, ev, ev_cap, sum, 0, 0.0, 0.0, 0.0};

    double y[MAX_NY] = {0}, k1[MAX_NY], y1[MAX_NY], k7[MAX_NY];
    for (int i = 0; i < c.nx; i++) y[i] = cfg[CFG_X0 + i];
    double tau = 0.0, tau_end = cfg[CFG_TAU_END], h_max = cfg[CFG_H_MAX];
    double h = fmin(h_max, 1e-3), tau_last_impact = -INFINITY;
    long max_steps = icfg[ICFG_MAX_STEPS];
    {
        const double *arg[1] = {c.params};
        double *res[1] = {&o.E_rest};
        call(&c, c.m->rest_energy, arg, res);
    }
    o.E0 = energy(&c, phase, y);
    sum[SUM_ENERGY_INITIAL] = o.E0; sum[SUM_ENERGY_REST] = o.E_rest;
    int status = ST_OK, fresh = 1, chain = 0, g_start_valid = 0;
    double g_start[MAX_GUARDS];  /* the guards at (tau, y) in `phase`, when g_start_valid */
    double tau_chain = -INFINITY;  /* the instant of the current chain of transitions */
    dense_t d;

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
            log_event(&c, &o, EVENT_UPLIFT, tau, 0, up, y, y, o.E0, o.E0, 0, 0, 0);
            sum[SUM_N_UPLIFTS] += 1; phase = up;
        }
    }
    fill_outputs(&c, &o, phase, &d, tau, y, 0);
    track(&c, &o, phase, tau, y);
    if (overturned_at_start && status == ST_OK) {
        sum[SUM_OVERTURNED] = 1; sum[SUM_TAU_OVERTURN] = tau;
        log_event(&c, &o, EVENT_OVERTURN, tau, phase, phase, y, y, o.E0, o.E0, 0, 0, 0);
        tau_end = tau;  /* nothing to integrate */
    }

    while (status == ST_OK && tau < tau_end) {
        if ((long)sum[SUM_N_STEPS] + (long)sum[SUM_N_REJECTED] >= max_steps) { status = ST_MAX_STEPS; break; }
        if (fresh) { rhs(&c, phase, tau, y, k1); fresh = 0; }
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
            if (to_limit) { tau = limit; fresh = 1; g_start_valid = 0; h = h_wanted; continue; }
            status = ST_STEP_UNDERFLOW; break;
        }
        double err = dopri_step(&c, phase, tau, h, y, k1, y1, k7, &d);
        if (!isfinite(err)) { err = 1e10; }
        if (err > 1.0) {
            sum[SUM_N_REJECTED] += 1;
            h *= fmax(0.2, 0.9 * pow(err, -0.2));
            continue;
        }
        sum[SUM_N_STEPS] += 1;
        for (int i = 0; i < c.ny; i++) if (!isfinite(y1[i])) status = ST_NONFINITE;
        if (status) break;
        double h_next = h * fmin(5.0, fmax(0.2, 0.9 * pow(fmax(err, 1e-10), -0.2)));
        if (to_limit) h_next = fmax(h_next, h_wanted);

        /* events on this step: the earliest falling crossing. The guards at its start are the
         * previous step's at its end unless an event came between. */
        double g1[MAX_GUARDS], *g0 = g_start;
        int n0 = rocking(phase) ? c.m->n_rocking_guards : c.m->n_contact_guards;
        if (!g_start_valid) indicators(&c, phase, tau, y, g_start);
        indicators(&c, phase, tau + h, y1, g1);
        near_ends_t near = {1e-7 * ((tau + h) - tau), {{0}}, 0};  /* as hidden_dip()'s step */
        int which = -1, settle = 0;
        double t_ev = tau + h;
        for (int k = 0; k < n0; k++) {
            int kind = guard_info(&c, phase, k)->kind;
            /* guards of transitions: they start on their boundary just after one, and a
             * grazing crossing may hide inside a step */
            int transition = kind == GUARD_UPLIFT || kind == GUARD_IMPACT;
            double tb = tau + h, gb = g1[k];
            if (gb > 0.0) {
                if (!(transition && g0[k] > 0.0 && hidden_dip(&c, phase, &d, k, tau, g0[k], tau + h, gb, &tb, &gb, &near)))
                    continue;
            }
            double ta = tau, ga = g0[k];
            if (ga <= 0.0) {
                /* started on the boundary: the crossing counts only if the indicator became
                 * positive inside the step */
                if (!transition || gb == 0.0) continue;
                double yt[MAX_NY], gt[MAX_GUARDS];
                for (int j = 1; j < 8 && ga <= 0.0; j++) {
                    double tj = tau + h * j / 8.0;
                    dense_eval_n(&d, tj, yt, c.nx);
                    indicators(&c, phase, tj, yt, gt);
                    if (gt[k] > 0.0) { ta = tj; ga = gt[k]; }
                }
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
            memcpy(g_start, g1, sizeof(double) * MAX_GUARDS); g_start_valid = 1;
            track(&c, &o, phase, tau, y);
            h = h_next;
            continue;
        }
        /* advance to the event */
        double ye[MAX_NY];
        if (t_ev >= tau + h) memcpy(ye, y1, sizeof(double) * c.ny); else dense_eval(&d, t_ev, ye);
        track_extrema(&c, &o, &d, tau, y, t_ev, ye);
        fill_outputs(&c, &o, phase, &d, t_ev, ye, 1);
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
            log_event(&c, &o, EVENT_UPLIFT, tau, 0, up, xb, xb, Eb, Eb, 0, 0, 0);
            sum[SUM_N_UPLIFTS] += 1; phase = up;
            continue;
        }
        if (!settle && kind == GUARD_PEAK) {
            double th = fabs(y[c.m->theta_index]);
            if (th > sum[SUM_THETA_MAX]) { sum[SUM_THETA_MAX] = th; sum[SUM_TAU_THETA_MAX] = tau; }
            continue;
        }
        if (!settle && kind == GUARD_OVERTURN) {
            sum[SUM_OVERTURNED] = 1; sum[SUM_TAU_OVERTURN] = tau;
            log_event(&c, &o, EVENT_OVERTURN, tau, phase, phase, xb, xb, Eb, Eb, 0, 0, 0);
            break;
        }
        if (!settle && kind == GUARD_CLEARANCE) { status = ST_SINGULAR; break; }
        double s = (double)phase, energy_change;
        if (settle) {  /* the contact map of the model, as after an inadmissible impact */
            const double *arg[4] = {y, &s, c.params, &c.restitution};
            double x_contact[MAX_NX], *res[2] = {x_contact, &energy_change};
            call(&c, c.m->contact_map, arg, res);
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
            phase = impact(&c, pb, y, tau - tau_last_impact, &flags, &energy_change);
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
                log_event(&c, &o, EVENT_UPLIFT, tau, 0, up, y, y, Ec, Ec, 0, 0, 0);
                sum[SUM_N_UPLIFTS] += 1; phase = up;
            }
        }
        track(&c, &o, phase, tau, y);
    }
    fill_outputs(&c, &o, phase, &d, tau, y, 0);  /* only reached for points at the final time */
    sum[SUM_STATUS] = status; sum[SUM_TAU_FINAL] = tau;
    sum[SUM_GROUND_WORK] = y[c.nx]; sum[SUM_DAMPING_WORK] = y[c.nx + 1]; sum[SUM_IMPACT_LOSS] = o.L_total;
    sum[SUM_N_FILLED] = (double)o.filled;
    sum[SUM_PHASE_FINAL] = phase;
    for (int i = 0; i < c.nx; i++) sum[SUM_X_FINAL + i] = y[i];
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
