/*
 * Example 1 of the chapter (fixtures/example-1-sf-hf.toml; Figs. 28.11-28.12,
 * Table 28.8) through the C API: a unit sphere held by two fingers, contact 1
 * soft finger, contact 2 hard finger, mu = 1, five revolute joints. Prints the
 * ranks, nullities, classes and closure results as "key value" lines (the
 * keys of `grasp analyze --json`), then one bad input and its error detail.
 *
 * Build: scripts/capi.sh (C11, -Wall -Wextra -Werror -pedantic, sanitizers).
 */
#include <stdio.h>
#include <string.h>

#include "grasp_kernel.h"

/* Static storage at the Small preset (4 contacts, 12 joints). */
static _Alignas(GK_GRASP_ALIGN) unsigned char grasp_mem[GK_GRASP_SMALL_SIZE];
static _Alignas(GK_ANALYZER_ALIGN) unsigned char analyzer_mem[GK_ANALYZER_SMALL_SIZE];

static int check(gk_status s, const gk_error_detail *d, const char *what) {
    if (s == GK_OK) {
        return 0;
    }
    fprintf(stderr, "%s: %s (contact %u, joint %u)\n", what, gk_status_str(s),
            d ? d->contact : 0u, d ? d->joint : 0u);
    return 1;
}

static const char *yes(bool b) { return b ? "true" : "false"; }

static const char *exact(gk_exact v) {
    switch (v) {
    case GK_EXACT_CLOSED: return "closed";
    case GK_EXACT_NOT_CLOSED: return "not_closed";
    case GK_EXACT_UNDECIDED: return "undecided";
    case GK_EXACT_NOT_COMPUTED: break;
    }
    return "not_computed";
}

/* Contacts and joints of the fixture, in {N}. */
static gk_status build(gk_grasp *g, gk_error_detail *d) {
    const gk_contact contacts[2] = {
        {{-0.8, -0.6, 0.0}, {0.8, 0.6, 0.0}, {-0.6, 0.8, 0.0}, 1, GK_MODEL_SF, 1.0, 0.5},
        {{0.8, -0.6, 0.0}, {-0.8, 0.6, 0.0}, {-0.6, -0.8, 0.0}, 1, GK_MODEL_HF, 1.0, 0.5},
    };
    /* contacts: bit 0 = contact 1, bit 1 = contact 2. */
    const gk_joint joints[5] = {
        {GK_JOINT_REVOLUTE, 0, {-0.6, -1.7, 0.0}, {0.0, 0.0, 1.0}, 1u},
        {GK_JOINT_REVOLUTE, 0, {0.1, -1.8, 0.0}, {0.0, 0.0, 1.0}, 1u},
        {GK_JOINT_REVOLUTE, 0, {1.3, -1.6, 0.0}, {0.6, 0.8, 0.0}, 2u},
        {GK_JOINT_REVOLUTE, 0, {1.3, -1.6, 0.0}, {0.9899494936611664, 0.1414213562373095, 0.0}, 2u},
        {GK_JOINT_REVOLUTE, 0, {1.44, -1.08, 0.0}, {0.0, 0.0, 1.0}, 2u},
    };
    const double origin[3] = {0.0, 0.0, 0.0};
    gk_status s = gk_grasp_set_object_origin(g, origin, d);
    for (size_t i = 0; i < 2 && s == GK_OK; i++) {
        s = gk_grasp_add_contact(g, &contacts[i], d);
    }
    for (size_t j = 0; j < 5 && s == GK_OK; j++) {
        s = gk_grasp_add_joint(g, &joints[j], d);
    }
    return s;
}

static void print(const gk_analysis *a) {
    printf("dims.n_nu %zu\ndims.n_c %zu\ndims.l %zu\ndims.n_q %zu\n", a->n_nu, a->n_c, a->l, a->n_q);
    printf("rank.G %zu\nrank.J %zu\nrank.GJ %zu\nrank.Gn %zu\n", a->rank_g, a->rank_j, a->rank_gj,
           a->rank_gn);
    printf("nullity.J %zu\nnullity.GT %zu\nnullity.G %zu\nnullity.JT %zu\nnullity.G_JT %zu\n",
           a->nullity_j, a->nullity_gt, a->nullity_g, a->nullity_jt, a->nullity_g_jt);
    printf("classes.redundant %s\nclasses.indeterminate %s\nclasses.graspable %s\n"
           "classes.defective %s\nclasses.hyperstatic %s\n",
           yes(a->redundant), yes(a->indeterminate), yes(a->graspable), yes(a->defective),
           yes(a->hyperstatic));
    printf("properties.all_wrenches_possible %s\nproperties.control_all_wrenches %s\n"
           "properties.control_internal_forces %s\n",
           yes(a->all_wrenches_possible), yes(a->control_all_wrenches),
           yes(a->control_internal_forces));
    printf("svd.converged %s\n", yes(a->svd_converged));
    printf("form_closure.closed %s\n", yes(a->form_closure));
    if (a->has_form_d) {
        printf("form_closure.d %.17g\n", a->form_d);
    } else {
        printf("form_closure.d null\n");
    }
    printf("force_closure.frictional_form_closure %s\n", yes(a->frictional_form_closure));
    if (a->has_d_lp2) {
        printf("force_closure.d_lp2 %.17g\n", a->d_lp2);
    } else {
        printf("force_closure.d_lp2 null\n");
    }
    if (a->has_d_lp3) {
        printf("force_closure.lp3_d %.17g\n", a->d_lp3);
    } else {
        printf("force_closure.lp3_d null\n");
    }
    printf("force_closure.lp3_skipped %s\n", yes(a->lp3_skipped));
    printf("force_closure.closed %s\n", yes(a->force_closure));
    /* The exact cones (gk_analyzer_set_exact; the JSON's force_closure.exact). */
    if (a->exact_frictional_form_closure != GK_EXACT_NOT_COMPUTED) {
        printf("force_closure.exact.verdict %s\n", exact(a->exact_frictional_form_closure));
        printf("force_closure.exact.closed %s\n", exact(a->exact_force_closure));
        printf("force_closure.exact.generators %zu\n", a->exact_generators);
        if (a->has_exact_d) {
            printf("force_closure.exact.d_inscribed %.17g\n", a->exact_d_inscribed);
            printf("force_closure.exact.d_circumscribed %.17g\n", a->exact_d_circumscribed);
        }
    }
}

int main(void) {
    gk_grasp *grasp = NULL;
    gk_analyzer *analyzer = NULL;
    gk_error_detail d;
    memset(&d, 0, sizeof d);
    if (check(gk_grasp_init(grasp_mem, sizeof grasp_mem, GK_PRESET_SMALL, GK_SPACE_SPATIAL, &grasp, &d),
              &d, "gk_grasp_init") ||
        check(gk_analyzer_init(analyzer_mem, sizeof analyzer_mem, GK_PRESET_SMALL, &analyzer, &d), &d,
              "gk_analyzer_init") ||
        check(build(grasp, &d), &d, "build") ||
        /* The exact cones' verdicts too, as grasp analyze gives them. */
        check(gk_analyzer_set_exact(analyzer, true, &d), &d, "gk_analyzer_set_exact")) {
        return 1;
    }
    gk_analysis a;
    if (check(gk_analyze(analyzer, grasp, &a, &d), &d, "gk_analyze")) {
        return 1;
    }
    print(&a);

    /* N(G) (28.67): l x 1, one column. */
    double basis[7 * 7];
    gk_basis_shape shape;
    if (check(gk_analyzer_basis(analyzer, GK_BASIS_G, basis, 7 * 7, &shape, &d), &d, "basis")) {
        return 1;
    }
    printf("basis.G %zux%zu\n", shape.rows, shape.cols);

    /* One bad input: contact 2's normal not unit (length 2). */
    gk_contact bad = {{0.8, -0.6, 0.0}, {-1.6, 1.2, 0.0}, {-0.6, -0.8, 0.0}, 1, GK_MODEL_HF, 1.0, 0.5};
    gk_grasp *g2 = NULL;
    static _Alignas(GK_GRASP_ALIGN) unsigned char bad_mem[GK_GRASP_SMALL_SIZE];
    gk_contact good = {{-0.8, -0.6, 0.0}, {0.8, 0.6, 0.0}, {-0.6, 0.8, 0.0}, 1, GK_MODEL_SF, 1.0, 0.5};
    if (check(gk_grasp_init(bad_mem, sizeof bad_mem, GK_PRESET_SMALL, GK_SPACE_SPATIAL, &g2, &d), &d,
              "init") ||
        check(gk_grasp_add_contact(g2, &good, &d), &d, "add")) {
        return 1;
    }
    /* Refused when added, naming the contact and the field. */
    gk_status s = gk_grasp_add_contact(g2, &bad, &d);
    printf("bad.status %u\nbad.message %s\nbad.contact %u\nbad.field %u\nbad.value %.17g\n",
           (unsigned)s, gk_status_str(s), d.contact, d.field, d.value);
    if (s != GK_ERR_NOT_UNIT || d.contact != 2 || d.field != GK_FIELD_NORMAL) {
        fprintf(stderr, "the bad normal was not reported as contact 2's normal\n");
        return 1;
    }
    /* A too-small buffer and a NULL pointer are errors, never undefined behaviour. */
    if (gk_analyzer_init(analyzer_mem, 16, GK_PRESET_SMALL, &analyzer, &d) != GK_ERR_BUFFER_TOO_SMALL ||
        d.expected != GK_ANALYZER_SMALL_SIZE ||
        gk_analyze(NULL, grasp, &a, &d) != GK_ERR_NULL_POINTER ||
        gk_analyzer_init(analyzer_mem + 1, sizeof analyzer_mem - 1, GK_PRESET_SMALL, &analyzer,
                         NULL) != GK_ERR_MISALIGNED ||
        gk_grasp_init(bad_mem, sizeof bad_mem, 7u, GK_SPACE_SPATIAL, &g2, NULL) != GK_ERR_BAD_ENUM) {
        fprintf(stderr, "a bad argument was not refused\n");
        return 1;
    }
    /* A configuration is checked once, when it is set; a bad one names the setting. */
    gk_config config;
    gk_config_default(&config);
    config.cone_generators = 2; /* n_g must be at least 3 */
    s = gk_analyzer_set_config(analyzer, &config, &d);
    printf("bad_config.status %u\nbad_config.setting %s\n", (unsigned)s, d.setting);
    if (s != GK_ERR_BAD_SETTING || strcmp(d.setting, "cone.generators") != 0) {
        fprintf(stderr, "the bad cone setting was not refused by name\n");
        return 1;
    }
    /* Partial form closure on the force rows only (1-based rows 1..3): the
     * two contacts' normals span only the plane of the fingers, so even the
     * force rows are not form closed (rank(G_n) = 2 < 3). */
    const uint32_t force_rows[3] = {1, 2, 3};
    if (check(gk_analyzer_set_form_rows(analyzer, force_rows, 3, &d), &d, "set_form_rows") ||
        check(gk_analyze(analyzer, grasp, &a, &d), &d, "gk_analyze (rows 1-3)")) {
        return 1;
    }
    printf("partial.form_closure.rank_Gn %zu\npartial.form_closure.closed %s\n", a.rank_gn,
           yes(a.form_closure));

    /* A force cycle on the solver the analyzer holds (no solver memory of its
     * own): 0.1 kg along -y, normal forces at most 4 N in all. */
    gk_solver *solver = NULL;
    double weight[6] = {0.0, -0.981, 0.0, 0.0, 0.0, 0.0}, lambda[7], tau[5];
    gk_resist_request req = {weight, 6, 4.0, lambda, 7, tau, 5};
    gk_forces f;
    if (check(gk_analyzer_solver(analyzer, &solver, &d), &d, "gk_analyzer_solver") ||
        check(gk_solver_load(solver, grasp, &d), &d, "gk_solver_load") ||
        check(gk_solver_resist(solver, &req, &f, &d), &d, "gk_solver_resist")) {
        return 1;
    }
    if (f.resist != GK_RESISTED || !f.has_margin || f.l != 7 || f.n_q != 5) {
        fprintf(stderr, "the analyzer's solver did not resist Example 1's weight\n");
        return 1;
    }
    /* An analysis unloads it until the next load. */
    if (check(gk_analyze(analyzer, grasp, &a, &d), &d, "gk_analyze (after the cycle)") ||
        gk_solver_resist(solver, &req, &f, &d) != GK_ERR_NOT_LOADED) {
        fprintf(stderr, "an analysis did not unload the analyzer's solver\n");
        return 1;
    }
    return 0;
}
