/* model_cfg.c: struct owt_model_params from the `turbine` mapping (config/turbine.yaml) and
 * the IEA-22 CSV tables it names. Not RT-safe. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "owt/cfg.h"
#include "owt/model.h"

#define MAXROWS 128

/* Physical checks of a table column, each failure naming the file and line. */
enum col_rule {
    COL_ANY = 0,
    COL_POS,  /* > 0: mass per length, stiffness, diameter, wall thickness */
    COL_INCR, /* strictly increasing: stations */
};

static int check_col(const struct owt_csv *t, const char *name, const double *v, size_t rows,
                     enum col_rule rule, struct owt_diag *d)
{
    for (size_t i = 0; i < rows; i++) {
        if (rule == COL_POS && !(v[i] > 0))
            return owt_diag_set(d, OWT_E_CONFIG, owt_csv_path(t), owt_csv_line(t, i),
                                "column '%s' = %g: must be > 0", name, v[i]);
        if (rule == COL_INCR && i > 0 && !(v[i] > v[i - 1]))
            return owt_diag_set(d, OWT_E_CONFIG, owt_csv_path(t), owt_csv_line(t, i),
                                "column '%s' = %g: stations must increase (previous row %g)", name,
                                v[i], v[i - 1]);
    }
    return 0;
}

static int load_cols(const struct owt_cfg_node *n, const char *key, const char *const *names,
                     const enum col_rule *rules, int ncols, double out[][MAXROWS], size_t *rows,
                     struct owt_diag *d)
{
    char path[1024];
    int rc = owt_cfg_get_path(n, key, OWT_CFG_REQUIRED, path, sizeof path, d);
    if (rc)
        return rc;
    struct owt_csv *t = NULL;
    if ((rc = owt_csv_load(path, &t, d)))
        return rc;
    *rows = owt_csv_rows(t);
    if (*rows > MAXROWS || *rows < 2) {
        owt_csv_free(&t);
        return owt_cfg_error(owt_cfg_child(n, key), d, "%s: needs 2..%d rows", path, MAXROWS);
    }
    for (int c = 0; c < ncols && !rc; c++)
        if (!(rc = owt_csv_column(t, names[c], out[c], MAXROWS, d)))
            rc = check_col(t, names[c], out[c], *rows, rules[c], d);
    /* SubDyn members (z_bottom_m, z_top_m): positive lengths */
    if (!rc && ncols > 1 && !strcmp(names[0], "z_bottom_m") && !strcmp(names[1], "z_top_m"))
        for (size_t i = 0; i < *rows && !rc; i++)
            if (!(out[1][i] > out[0][i]))
                rc = owt_diag_set(d, OWT_E_CONFIG, owt_csv_path(t), owt_csv_line(t, i),
                                  "member from %g m to %g m: z_top_m must be above z_bottom_m",
                                  out[0][i], out[1][i]);
    /* tubes: the wall thinner than the radius */
    for (int c = 0; !rc && c + 1 < ncols; c++)
        if (!strcmp(names[c], "outer_diameter_m") && !strcmp(names[c + 1], "wall_thickness_m"))
            for (size_t i = 0; i < *rows && !rc; i++)
                if (!(out[c + 1][i] <= 0.5 * out[c][i]))
                    rc = owt_diag_set(d, OWT_E_CONFIG, owt_csv_path(t), owt_csv_line(t, i),
                                      "wall_thickness_m %g is more than the radius (%g m)",
                                      out[c + 1][i], 0.5 * out[c][i]);
    owt_csv_free(&t);
    return rc;
}

static int add_seg(struct owt_model_params *p, const struct owt_cfg_node *n,
                   const struct owt_model_seg *s, struct owt_diag *d)
{
    if (p->n_seg >= OWT_MODEL_MAX_SEG)
        return owt_cfg_error(n, d, "too many column segments (max %d)", OWT_MODEL_MAX_SEG);
    p->seg[p->n_seg++] = *s;
    return 0;
}

static int get_bool_opt(const struct owt_cfg_node *n, const char *k, int *v, struct owt_diag *d)
{
    return owt_cfg_get_bool(n, k, OWT_CFG_OPTIONAL, *v, v, d);
}

static int get_d(const struct owt_cfg_node *n, const char *k, double *v, double lo, double hi,
                 struct owt_diag *d)
{
    return owt_cfg_get_double(n, k, OWT_CFG_OPTIONAL, *v, lo, hi, v, d);
}

static int get_shape(const struct owt_cfg_node *n, const char *k, double *c, struct owt_diag *d)
{
    if (!owt_cfg_child(n, k))
        return 0;
    size_t cnt = 0;
    int rc = owt_cfg_get_doubles(n, k, OWT_CFG_REQUIRED, c, 5, &cnt, d);
    if (rc)
        return rc;
    if (cnt != 5)
        return owt_cfg_error(owt_cfg_child(n, k), d, "'%s' needs 5 coefficients (h^2..h^6)", k);
    return 0;
}

int owt_model_params_from_cfg(const struct owt_cfg_node *n, struct owt_model_params *p,
                              struct owt_diag *d)
{
    owt_model_params_default(p);
    if (!n || owt_cfg_kind(n) != OWT_CFG_MAP)
        return owt_diag_set(d, OWT_E_CONFIG, n ? owt_cfg_file(n) : "config",
                            n ? owt_cfg_line(n) : 0, "'turbine' must be a mapping");
    int rc;
    if ((rc = get_d(n, "pile_tip_m", &p->z_tip_m, -1e3, 0, d)) ||
        (rc = get_d(n, "mudline_m", &p->z_mudline_m, -1e3, 0, d)) ||
        (rc = get_d(n, "flex_base_m", &p->z_flex_base_m, -1e3, 1e3, d)) ||
        (rc = get_d(n, "tower_top_m", &p->z_tower_top_m, 0, 1e3, d)) ||
        (rc = get_d(n, "hub_height_m", &p->z_hub_m, 0, 1e3, d)) ||
        (rc = get_d(n, "tower_base_m", &p->z_tower_base_m, -1e3, 1e3, d)) ||
        (rc = get_d(n, "hub_radius_m", &p->hub_radius_m, 0, 100, d)) ||
        (rc = get_d(n, "water_density_kgpm3", &p->rho_water_kgpm3, 0, 2000, d)) ||
        (rc = get_d(n, "added_mass_coef", &p->added_mass_coef, 0, 10, d)) ||
        (rc = get_d(n, "flooded_to_m", &p->flooded_to_m, -1e3, 1e3, d)) ||
        (rc = get_d(n, "drivetrain_inertia_kgm2", &p->drivetrain_inertia_kgm2, 1, 1e12, d)) ||
        (rc = get_d(n, "tower_damping_fa_ratio", &p->tower_damping_fa_ratio, 0, 1, d)) ||
        (rc = get_d(n, "tower_damping_ss_ratio", &p->tower_damping_ss_ratio, 0, 1, d)) ||
        (rc = get_d(n, "blade_flap_damping_ratio", &p->blade_flap_damping_ratio, 0, 1, d)) ||
        (rc = get_d(n, "blade_edge_damping_ratio", &p->blade_edge_damping_ratio, 0, 1, d)) ||
        (rc = get_d(n, "gravity_mps2", &p->g_mps2, 0, 100, d)) ||
        (rc = get_bool_opt(n, "blade_gravity", &p->blade_gravity, d)) ||
        (rc = get_bool_opt(n, "p_delta", &p->p_delta, d)) ||
        (rc = get_bool_opt(n, "rotor", &p->rotor, d)) ||
        (rc = get_bool_opt(n, "rna_rigid", &p->rna_rigid, d)) ||
        (rc = get_d(n, "hub_x_m", &p->hub_x_m, -100, 100, d)) ||
        (rc = get_d(n, "shaft_tilt_deg", &p->shaft_tilt_rad, -20, 20, d)) ||
        (rc = get_d(n, "precone_deg", &p->precone_rad, -20, 20, d)) ||
        (rc = get_shape(n, "tower_shape_coef", p->tower_shape_coef, d)) ||
        (rc = get_shape(n, "flap_shape_coef", p->flap_shape_coef, d)) ||
        (rc = get_shape(n, "edge_shape_coef", p->edge_shape_coef, d)))
        return rc;
    /* the heights in order: the pile's tip below the mudline, the tower's base below its top,
     * the flexible member starting inside the structure */
    {
        const struct {
            const char *lo_key, *hi_key;
            double lo, hi;
        } ord[] = {
            {"pile_tip_m", "mudline_m", p->z_tip_m, p->z_mudline_m},
            {"tower_base_m", "tower_top_m", p->z_tower_base_m, p->z_tower_top_m},
            {"flex_base_m", "tower_top_m", p->z_flex_base_m, p->z_tower_top_m},
            {"pile_tip_m", "flex_base_m", p->z_tip_m, p->z_flex_base_m + 1e-9},
        };
        for (size_t i = 0; i < sizeof ord / sizeof ord[0]; i++)
            if (!(ord[i].lo < ord[i].hi)) {
                const struct owt_cfg_node *k = owt_cfg_child(n, ord[i].hi_key);
                return owt_cfg_error(k ? k : n, d, "%s = %g m must be above %s = %g m",
                                     ord[i].hi_key, ord[i].hi, ord[i].lo_key, ord[i].lo);
            }
    }
    int64_t g1 = p->gauss_per_seg, g2 = p->gauss_per_blade_seg;
    if ((rc = owt_cfg_get_int(n, "gauss_per_segment_count", OWT_CFG_OPTIONAL, g1, 1, 16, &g1, d)) ||
        (rc = owt_cfg_get_int(n, "gauss_per_blade_interval_count", OWT_CFG_OPTIONAL, g2, 1, 16, &g2,
                              d)))
        return rc;
    p->shaft_tilt_rad *= M_PI / 180.0; /* read in degrees */
    p->precone_rad *= M_PI / 180.0;
    p->gauss_per_seg = (int)g1;
    p->gauss_per_blade_seg = (int)g2;

    static double cols[6][MAXROWS];
    size_t rows;
    /* blade */
    if (owt_cfg_child(n, "blade_table")) {
        const char *bn[] = {"span_from_root_m", "mass_per_length_kg_per_m", "flap_EI_Nm2",
                            "edge_EI_Nm2"};
        static const enum col_rule br[] = {COL_INCR, COL_POS, COL_POS, COL_POS};
        if ((rc = load_cols(n, "blade_table", bn, br, 4, cols, &rows, d)))
            return rc;
        if (rows > OWT_MODEL_MAX_BLADE)
            return owt_cfg_error(owt_cfg_child(n, "blade_table"), d, "blade table too long");
        p->n_blade = rows;
        for (size_t i = 0; i < rows; i++) {
            p->blade_span_m[i] = cols[0][i];
            p->blade_m_kgpm[i] = cols[1][i];
            p->blade_ei_flap_Nm2[i] = cols[2][i];
            p->blade_ei_edge_Nm2[i] = cols[3][i];
        }
    } else if (p->rotor) {
        return owt_cfg_error(n, d, "missing key 'blade_table'");
    }
    /* embedded pile: monopile.csv stations at or below the mudline */
    p->n_seg = 0;
    {
        const char *en[] = {"z_above_msl_m", "mass_per_length_kg_per_m", "EI_Nm2",
                            "outer_diameter_m", "wall_thickness_m"};
        static const enum col_rule er[] = {COL_INCR, COL_POS, COL_POS, COL_POS, COL_POS};
        if ((rc = load_cols(n, "embedded_pile_table", en, er, 5, cols, &rows, d)))
            return rc;
        for (size_t i = 0; i + 1 < rows; i++) {
            if (cols[0][i + 1] > p->z_mudline_m + 1e-6)
                break;
            struct owt_model_seg s = {cols[0][i], cols[0][i + 1], cols[1][i], cols[1][i + 1],
                                      cols[2][i], cols[2][i + 1], cols[2][i], cols[2][i + 1],
                                      cols[3][i], cols[4][i]};
            if (s.z1_m - s.z0_m > 1e-9 && (rc = add_seg(p, n, &s, d)))
                return rc;
        }
    }
    /* monopile above the mudline: SubDyn members (section-constant) */
    {
        const char *mn[] = {"z_bottom_m", "z_top_m",          "mass_per_length_kg_per_m",
                            "EI_Nm2",     "outer_diameter_m", "wall_thickness_m"};
        static const enum col_rule mr[] = {COL_INCR, COL_INCR, COL_POS, COL_POS, COL_POS, COL_POS};
        if ((rc = load_cols(n, "monopile_table", mn, mr, 6, cols, &rows, d)))
            return rc;
        for (size_t i = 0; i < rows; i++) {
            struct owt_model_seg s = {cols[0][i], cols[1][i], cols[2][i], cols[2][i], cols[3][i],
                                      cols[3][i], cols[3][i], cols[3][i], cols[4][i], cols[5][i]};
            if ((rc = add_seg(p, n, &s, d)))
                return rc;
        }
    }
    /* tower: ElastoDyn stations, linear between stations */
    {
        const char *tn[] = {"z_above_msl_m", "mass_per_length_kg_per_m", "fa_EI_Nm2", "ss_EI_Nm2"};
        static const enum col_rule tr[] = {COL_INCR, COL_POS, COL_POS, COL_POS};
        if ((rc = load_cols(n, "tower_table", tn, tr, 4, cols, &rows, d)))
            return rc;
        for (size_t i = 0; i + 1 < rows; i++) {
            struct owt_model_seg s = {cols[0][i], cols[0][i + 1],
                                      cols[1][i], cols[1][i + 1],
                                      cols[2][i], cols[2][i + 1],
                                      cols[3][i], cols[3][i + 1],
                                      0.0,        0.0};
            if ((rc = add_seg(p, n, &s, d)))
                return rc;
        }
    }
    /* lumped masses */
    const struct owt_cfg_node *lm = owt_cfg_child(n, "lumped_masses");
    p->n_point = 0;
    if (lm) {
        if (owt_cfg_kind(lm) != OWT_CFG_SEQ)
            return owt_cfg_error(lm, d, "'lumped_masses' must be a sequence");
        for (size_t i = 0; i < owt_cfg_len(lm); i++) {
            const struct owt_cfg_node *it = owt_cfg_item(lm, i);
            if (p->n_point >= OWT_MODEL_MAX_POINTS)
                return owt_cfg_error(it, d, "at most %d lumped masses", OWT_MODEL_MAX_POINTS);
            const char *nm;
            struct owt_model_point *pt = &p->point[p->n_point++];
            if ((rc = owt_cfg_get_string(it, "name", OWT_CFG_OPTIONAL, "", &nm, d)) ||
                (rc = owt_cfg_get_double(it, "mass_kg", OWT_CFG_REQUIRED, 0, 0, 1e9, &pt->mass_kg,
                                         d)) ||
                (rc = owt_cfg_get_double(it, "z_m", OWT_CFG_REQUIRED, 0, -1e3, 1e3, &pt->z_m, d)) ||
                (rc = get_d(it, "x_m", &pt->x_m, -100, 100, d)) ||
                (rc = get_d(it, "y_m", &pt->y_m, -100, 100, d)) ||
                (rc = get_d(it, "inertia_xx_kgm2", &pt->inertia_xx_kgm2, 0, 1e12, d)) ||
                (rc = get_d(it, "inertia_yy_kgm2", &pt->inertia_yy_kgm2, 0, 1e12, d)))
                return rc;
        }
    }
    /* damper */
    const struct owt_cfg_node *dm = owt_cfg_child(n, "damper");
    if (dm) {
        p->damper_z_m = p->z_tower_top_m;
        if ((rc = get_bool_opt(dm, "enabled", &p->damper, d)) ||
            (rc = owt_cfg_get_double(dm, "mass_kg", OWT_CFG_REQUIRED, 0, 0, 1e8, &p->damper_mass_kg,
                                     d)) ||
            (rc = owt_cfg_get_double(dm, "stiffness_Npm", OWT_CFG_REQUIRED, 0, 0, 1e12,
                                     &p->damper_stiff_Npm, d)) ||
            (rc = owt_cfg_get_double(dm, "damping_Nspm", OWT_CFG_REQUIRED, 0, 0, 1e12,
                                     &p->damper_damp_Nspm, d)) ||
            (rc = get_d(dm, "stroke_m", &p->damper_stroke_m, 0, 100, d)) ||
            (rc = get_d(dm, "stop_stiffness_Npm", &p->damper_stop_stiff_Npm, 0, 1e13, d)) ||
            (rc = get_d(dm, "z_m", &p->damper_z_m, -1e3, 1e3, d)))
            return rc;
        if (p->damper && !(p->damper_mass_kg > 0))
            return owt_cfg_error(dm, d, "damper mass_kg must be > 0 when enabled");
    }
    return 0;
}
