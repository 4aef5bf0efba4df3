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

#define T_ struct owt_model_params
static const struct owt_cfg_field turbine_fields[] = {
    OWT_CFG_NUM_KEEP(T_, "pile_tip_m", z_tip_m, -1e3, 0),
    OWT_CFG_NUM_KEEP(T_, "mudline_m", z_mudline_m, -1e3, 0),
    OWT_CFG_NUM_KEEP(T_, "flex_base_m", z_flex_base_m, -1e3, 1e3),
    OWT_CFG_NUM_KEEP(T_, "tower_top_m", z_tower_top_m, 0, 1e3),
    OWT_CFG_NUM_KEEP(T_, "hub_height_m", z_hub_m, 0, 1e3),
    OWT_CFG_NUM_KEEP(T_, "tower_base_m", z_tower_base_m, -1e3, 1e3),
    OWT_CFG_NUM_KEEP(T_, "hub_radius_m", hub_radius_m, 0, 100),
    OWT_CFG_NUM_KEEP(T_, "water_density_kgpm3", rho_water_kgpm3, 0, 2000),
    OWT_CFG_NUM_KEEP(T_, "added_mass_coef", added_mass_coef, 0, 10),
    OWT_CFG_NUM_KEEP(T_, "flooded_to_m", flooded_to_m, -1e3, 1e3),
    OWT_CFG_NUM_KEEP(T_, "drivetrain_inertia_kgm2", drivetrain_inertia_kgm2, 1, 1e12),
    OWT_CFG_NUM_KEEP(T_, "tower_damping_fa_ratio", tower_damping_fa_ratio, 0, 1),
    OWT_CFG_NUM_KEEP(T_, "tower_damping_ss_ratio", tower_damping_ss_ratio, 0, 1),
    OWT_CFG_NUM_KEEP(T_, "blade_flap_damping_ratio", blade_flap_damping_ratio, 0, 1),
    OWT_CFG_NUM_KEEP(T_, "blade_edge_damping_ratio", blade_edge_damping_ratio, 0, 1),
    OWT_CFG_NUM_KEEP(T_, "gravity_mps2", g_mps2, 0, 100),
    OWT_CFG_BOOL_KEEP(T_, "blade_gravity", blade_gravity),
    OWT_CFG_BOOL_KEEP(T_, "p_delta", p_delta),
    OWT_CFG_BOOL_KEEP(T_, "rotor", rotor),
    OWT_CFG_BOOL_KEEP(T_, "rna_rigid", rna_rigid),
    OWT_CFG_NUM_KEEP(T_, "hub_x_m", hub_x_m, -100, 100),
    OWT_CFG_SCALED_KEEP(T_, "shaft_tilt_deg", shaft_tilt_rad, -20, 20, M_PI / 180.0),
    OWT_CFG_SCALED_KEEP(T_, "precone_deg", precone_rad, -20, 20, M_PI / 180.0),
};
/* read after the heights are checked */
static const struct owt_cfg_field gauss_fields[] = {
    OWT_CFG_NUM_KEEP(T_, "gauss_per_segment_count", gauss_per_seg, 1, 16),
    OWT_CFG_NUM_KEEP(T_, "gauss_per_blade_interval_count", gauss_per_blade_seg, 1, 16),
};
static const struct owt_cfg_field damper_fields[] = {
    OWT_CFG_BOOL_KEEP(T_, "enabled", damper),
    OWT_CFG_NUM_REQ(T_, "mass_kg", damper_mass_kg, 0, 1e8),
    OWT_CFG_NUM_REQ(T_, "stiffness_Npm", damper_stiff_Npm, 0, 1e12),
    OWT_CFG_NUM_REQ(T_, "damping_Nspm", damper_damp_Nspm, 0, 1e12),
    OWT_CFG_NUM_KEEP(T_, "stroke_m", damper_stroke_m, 0, 100),
    OWT_CFG_NUM_KEEP(T_, "stop_stiffness_Npm", damper_stop_stiff_Npm, 0, 1e13),
    OWT_CFG_NUM_KEEP(T_, "z_m", damper_z_m, -1e3, 1e3),
};
#undef T_
/* a lumped mass as read: its name is for the reader of the file only */
struct point_cfg {
    struct owt_model_point pt;
    const char *name;
};
#define T_ struct point_cfg
static const struct owt_cfg_field point_fields[] = {
    OWT_CFG_STR(T_, "name", name, ""),
    OWT_CFG_NUM_REQ(T_, "mass_kg", pt.mass_kg, 0, 1e9),
    OWT_CFG_NUM_REQ(T_, "z_m", pt.z_m, -1e3, 1e3),
    OWT_CFG_NUM_KEEP(T_, "x_m", pt.x_m, -100, 100),
    OWT_CFG_NUM_KEEP(T_, "y_m", pt.y_m, -100, 100),
    OWT_CFG_NUM_KEEP(T_, "inertia_xx_kgm2", pt.inertia_xx_kgm2, 0, 1e12),
    OWT_CFG_NUM_KEEP(T_, "inertia_yy_kgm2", pt.inertia_yy_kgm2, 0, 1e12),
};
#undef T_

/* The heights in order: the pile's tip below the mudline, the tower's base below its top,
 * the flexible member starting inside the structure. */
static int check_heights(const struct owt_cfg_node *n, const struct owt_model_params *p,
                         struct owt_diag *d)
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
            return owt_cfg_error(k ? k : n, d, "%s = %g m must be above %s = %g m", ord[i].hi_key,
                                 ord[i].hi, ord[i].lo_key, ord[i].lo);
        }
    return 0;
}

static int read_points(const struct owt_cfg_node *lm, struct owt_model_params *p,
                       struct owt_diag *d)
{
    p->n_point = 0;
    if (!lm)
        return 0;
    if (owt_cfg_kind(lm) != OWT_CFG_SEQ)
        return owt_cfg_error(lm, d, "'lumped_masses' must be a sequence");
    for (size_t i = 0; i < owt_cfg_len(lm); i++) {
        const struct owt_cfg_node *it = owt_cfg_item(lm, i);
        if (p->n_point >= OWT_MODEL_MAX_POINTS)
            return owt_cfg_error(it, d, "at most %d lumped masses", OWT_MODEL_MAX_POINTS);
        struct point_cfg pc = {.pt = p->point[p->n_point], .name = NULL};
        int rc = owt_cfg_read_fields(it, OWT_CFG_TABLE(point_fields), &pc, d);
        p->point[p->n_point++] = pc.pt;
        if (rc)
            return rc;
    }
    return 0;
}

static int read_damper(const struct owt_cfg_node *dm, struct owt_model_params *p,
                       struct owt_diag *d)
{
    if (!dm)
        return 0;
    p->damper_z_m = p->z_tower_top_m;
    int rc = owt_cfg_read_fields(dm, OWT_CFG_TABLE(damper_fields), p, d);
    if (!rc && p->damper && !(p->damper_mass_kg > 0))
        return owt_cfg_error(dm, d, "damper mass_kg must be > 0 when enabled");
    return rc;
}

int owt_model_params_from_cfg(const struct owt_cfg_node *n, struct owt_model_params *p,
                              struct owt_diag *d)
{
    owt_model_params_default(p);
    if (!n || owt_cfg_kind(n) != OWT_CFG_MAP)
        return owt_diag_set(d, OWT_E_CONFIG, n ? owt_cfg_file(n) : "config",
                            n ? owt_cfg_line(n) : 0, "'turbine' must be a mapping");
    int rc;
    if ((rc = owt_cfg_read_fields(n, OWT_CFG_TABLE(turbine_fields), p, d)) ||
        (rc = get_shape(n, "tower_shape_coef", p->tower_shape_coef, d)) ||
        (rc = get_shape(n, "flap_shape_coef", p->flap_shape_coef, d)) ||
        (rc = get_shape(n, "edge_shape_coef", p->edge_shape_coef, d)) ||
        (rc = check_heights(n, p, d)) ||
        (rc = owt_cfg_read_fields(n, OWT_CFG_TABLE(gauss_fields), p, d)))
        return rc;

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
    if ((rc = read_points(owt_cfg_child(n, "lumped_masses"), p, d)))
        return rc;
    return read_damper(owt_cfg_child(n, "damper"), p, d);
}
