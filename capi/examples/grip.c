/*
 * A parallel-jaw gripper holding a cube against its weight through the C
 * API's per-cycle solve, gk_solver_forces (fixtures/newcomer-parallel-jaw-cube.toml:
 * two soft pads, mu = 0.5, torsion 0.2, at the centres of the faces x = -1
 * and x = +1, each jaw one prismatic joint). Three cycles, the same as
 *
 *   grasp forces fixtures/newcomer-parallel-jaw-cube.toml --wrench 0,-4.905,0,0,0,0 --safety 1.5
 *   ... --safety 1.5 --tau-max 7
 *   ... --objective margin --budget 2
 *
 * printed as "key value" lines (the keys of `grasp forces --json`'s `forces`,
 * prefixed by the cycle's name), which scripts/capi.sh compares with those
 * three runs.
 *
 * Build: scripts/capi.sh (C11, -Wall -Wextra -Werror -pedantic, sanitizers).
 */
#include <math.h>
#include <stdio.h>

#include "grasp_kernel.h"

/* Static storage at the Small preset (4 contacts, 12 joints). */
static _Alignas(GK_GRASP_ALIGN) unsigned char grasp_mem[GK_GRASP_SMALL_SIZE];
static _Alignas(GK_SOLVER_ALIGN) unsigned char solver_mem[GK_SOLVER_SMALL_SIZE];

static int check(gk_status s, const gk_error_detail *d, const char *what) {
    if (s == GK_OK) {
        return 0;
    }
    fprintf(stderr, "%s: %s (contact %u, joint %u, %s)\n", what, gk_status_str(s), d->contact,
            d->joint, d->setting);
    return 1;
}

static gk_status build(gk_grasp *g, gk_error_detail *d) {
    const gk_contact pads[2] = {
        {{-1.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, 1, GK_MODEL_SF, 0.5, 0.2},
        {{1.0, 0.0, 0.0}, {-1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, 1, GK_MODEL_SF, 0.5, 0.2},
    };
    /* Each jaw slides along its pad's normal; contacts: bit 0 = contact 1. */
    const gk_joint jaws[2] = {
        {GK_JOINT_PRISMATIC, 0, {0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, 1u},
        {GK_JOINT_PRISMATIC, 0, {0.0, 0.0, 0.0}, {-1.0, 0.0, 0.0}, 2u},
    };
    gk_status s = GK_OK;
    for (size_t i = 0; i < 2 && s == GK_OK; i++) {
        s = gk_grasp_add_contact(g, &pads[i], d);
    }
    for (size_t j = 0; j < 2 && s == GK_OK; j++) {
        s = gk_grasp_add_joint(g, &jaws[j], d);
    }
    return s;
}

static const char *status_name(gk_resist r) {
    switch (r) {
    case GK_RESISTED: return "resisted";
    case GK_CANNOT_RESIST: return "cannot_resist";
    case GK_RESIST_SOLVER: return "solver";
    case GK_RESIST_INACCURATE: return "inaccurate";
    }
    return "?";
}

/* `null` for a value not computed (NaN), as the JSON writes it. */
static void number(const char *cycle, const char *key, bool has, double v) {
    if (has) {
        printf("%s.%s %.17g\n", cycle, key, v);
    } else {
        printf("%s.%s null\n", cycle, key);
    }
}

static void print(const char *cycle, const gk_force_answer *a, const double *lambda,
                  const double *tau, const double *usage) {
    printf("%s.status %s\n", cycle, status_name(a->resist));
    number(cycle, "grip", a->has_grip, a->grip);
    number(cycle, "margin", a->has_margin, a->margin);
    static const struct { uint32_t bit; const char *name; } families[] = {
        {GK_BLOCKED_EQUILIBRIUM, "equilibrium"}, {GK_BLOCKED_FRICTION, "friction"},
        {GK_BLOCKED_FORCE_LIMITS, "force_limits"}, {GK_BLOCKED_TORQUE_LIMITS, "torque_limits"},
        {GK_BLOCKED_BUDGET, "budget"},
    };
    printf("%s.reason", cycle);
    const char *sep = " ";
    for (size_t k = 0; k < sizeof families / sizeof families[0]; k++) {
        if (a->blocked_by & families[k].bit) {
            printf("%s%s", sep, families[k].name);
            sep = ",";
        }
    }
    printf("%s\n", a->blocked_by ? "" : " -");
    for (size_t i = 0; i < a->l; i++) printf("%s.lambda.%zu %.17g\n", cycle, i + 1, lambda[i]);
    for (size_t j = 0; j < a->n_q; j++) printf("%s.tau.%zu %.17g\n", cycle, j + 1, tau[j]);
    for (size_t i = 0; i < a->n_c; i++) {
        number(cycle, "friction_use", !isnan(usage[i]), usage[i]);
    }
}

int main(void) {
    gk_error_detail d = {0};
    gk_grasp *grasp = NULL;
    gk_solver *solver = NULL;
    if (check(gk_grasp_init(grasp_mem, sizeof grasp_mem, GK_PRESET_SMALL, GK_SPACE_SPATIAL, &grasp, &d),
              &d, "gk_grasp_init") ||
        check(gk_solver_init(solver_mem, sizeof solver_mem, GK_PRESET_SMALL, &solver, &d), &d,
              "gk_solver_init") ||
        check(build(grasp, &d), &d, "build") || check(gk_solver_load(solver, grasp, &d), &d, "gk_solver_load")) {
        return 1;
    }

    printf("scalar_bits %u\n", gk_scalar_bits());
    const double weight[6] = {0.0, -4.905, 0.0, 0.0, 0.0, 0.0};
    double lambda[8], tau[2], usage[2];
    const double tau_max[2] = {7.0, 7.0};
    gk_force_request req;
    if (check(gk_force_request_default(&req, &d), &d, "gk_force_request_default")) {
        return 1;
    }
    req.wrench = weight;
    req.wrench_len = 6;
    req.lambda = lambda;
    req.lambda_len = 8;
    req.tau = tau;
    req.tau_len = 2;
    req.friction_use = usage;
    req.friction_use_len = 2;

    /* The least grip that holds the weight with friction 1.5 times smaller. */
    gk_force_answer a;
    req.safety = 1.5;
    if (check(gk_solver_forces(solver, &req, &a, &d), &d, "grip")) return 1;
    print("grip", &a, lambda, tau, usage);

    /* The same with the jaws' loads limited to 7: not resisted (an outcome). */
    req.tau_max = tau_max;
    req.tau_max_len = 2;
    if (check(gk_solver_forces(solver, &req, &a, &d), &d, "torque")) return 1;
    print("torque", &a, lambda, tau, usage);

    /* Deepest inside the cones with the normal forces summing to at most 2. */
    req.safety = 1.0;
    req.tau_max = NULL;
    req.tau_max_len = 0;
    req.objective = GK_OBJECTIVE_MARGIN;
    req.budget = 2.0;
    if (check(gk_solver_forces(solver, &req, &a, &d), &d, "margin")) return 1;
    print("margin", &a, lambda, tau, usage);

    /* A bad limit is an error naming its entry: f_max of contact 2. */
    const double f_max[2] = {8.0, -1.0};
    req.f_max = f_max;
    req.f_max_len = 2;
    gk_status s = gk_solver_forces(solver, &req, &a, &d);
    printf("bad.status %u\nbad.contact %u\nbad.setting %s\n", (unsigned)s, d.contact, d.setting);
    return s == GK_ERR_BAD_LIMIT && d.contact == 2 ? 0 : 1;
}
