/* cmd_modal.c: `owt-hil modal`: natural frequencies and damping ratios of the structural
 * model linearized at rest (fixed base or with the soil-pile springs). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app_struct.h"
#include "owt/cfg.h"
#include "owt/modal.h"
#include "owt/model.h"
#include "owt/simulator.h"

const char cmd_modal_summary[] = "natural frequencies and damping of the structural model";

int cmd_modal(int argc, char **argv);

static void usage(FILE *f)
{
    fprintf(f,
            "usage: owt-hil modal [--config FILE] [--fixed-base] [--soil-damping RATIO]\n"
            "                     [--set key=value]... [--mbc [N]] [--json]\n"
            "Linearizes the model at rest (rotor speed from the configuration) and prints the\n"
            "modes: name, natural frequency [Hz], damping ratio. With simulation.use_aero the\n"
            "rotor's loads enter the linearization (aerodynamic stiffness and damping; the BEM\n"
            "solved history-free, docs/model.md section 7).\n"
            "--mbc [N]: a turning rotor in multi-blade coordinates (Coleman/MBC3), averaged over\n"
            "N azimuths of a revolution (default 12): blade modes as collective (coll), forward\n"
            "(fw) and backward (bw) whirl in the fixed frame.\n");
}

int cmd_modal(int argc, char **argv)
{
    struct app_struct_args a;
    int json = 0, mbc = 0;
    app_struct_args_init(&a);
    for (int i = 1; i < argc; i++) {
        int used = app_struct_parse_common(&a, argc, argv, &i);
        if (used < 0)
            return 2;
        if (used)
            continue;
        if (!strcmp(argv[i], "--json"))
            json = 1;
        else if (!strcmp(argv[i], "--mbc")) {
            mbc = 12;
            if (i + 1 < argc && argv[i + 1][0] != '-') {
                char *end = NULL;
                long v = strtol(argv[i + 1], &end, 10);
                if (!end || *end || v < 3 || v > 360) {
                    fprintf(stderr, "owt-hil modal: --mbc '%s': azimuths, 3..360\n", argv[i + 1]);
                    return 2;
                }
                mbc = (int)v;
                i++;
            }
        } else if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) {
            usage(stdout);
            return 0;
        } else {
            fprintf(stderr, "owt-hil modal: unknown argument '%s'\n", argv[i]);
            usage(stderr);
            return 2;
        }
    }
    struct owt_cfg *cfg = NULL;
    struct owt_sim *sim = NULL;
    int rc = app_struct_open(&a, "modal", &cfg, &sim);
    if (rc)
        return rc;
    struct owt_modal_result *r = malloc(sizeof *r);
    int status = 0;
    const struct owt_model_params *p = owt_model_params(owt_sim_model(sim));
    if (mbc && (!p->rotor || p->rotor_speed_dof)) {
        fprintf(stderr, "owt-hil modal: --mbc needs the rotor at a prescribed speed "
                        "(simulation.rotor_speed_dof: false)\n");
        status = 2;
        goto out;
    }
    if (!r || (mbc ? owt_modal_analyze_mbc(owt_sim_model(sim), mbc, r)
                   : owt_modal_analyze(owt_sim_model(sim), 0.0, NULL, r))) {
        fprintf(stderr, "owt-hil modal: eigenanalysis failed\n");
        status = 1;
        goto out;
    }
    if (json) {
        printf(
            "{\n  \"fixed_base\": %s,\n  \"flex_base_m\": %.3f,\n  \"rotor_speed_radps\": %.6g,\n"
            "  \"soil_omega1_radps\": %.6g,\n  \"mbc_azimuths\": %d,\n  \"modes\": [\n",
            p->fixed_base ? "true" : "false", p->z_flex_base_m, p->rotor_speed_radps,
            owt_sim_omega1_radps(sim), mbc);
        for (size_t k = 0; k < r->n_modes; k++)
            printf("    {\"name\": \"%s\", \"freq_Hz\": %.6f, \"damped_freq_Hz\": %.6f, "
                   "\"damping_ratio\": %.6f}%s\n",
                   r->mode[k].name, r->mode[k].freq_Hz, r->mode[k].damped_freq_Hz,
                   r->mode[k].damping_ratio, k + 1 < r->n_modes ? "," : "");
        printf("  ]\n}\n");
    } else {
        printf("# %s, flexible member from %.1f m, rotor %.4f rad/s%s\n",
               p->fixed_base ? "fixed base" : "soil-pile interaction", p->z_flex_base_m,
               p->rotor_speed_radps, mbc ? ", multi-blade coordinates" : "");
        printf("%-20s %12s %12s\n", "mode", "freq_Hz", "damping");
        for (size_t k = 0; k < r->n_modes; k++)
            printf("%-20s %12.6f %12.6f\n", r->mode[k].name, r->mode[k].freq_Hz,
                   r->mode[k].damping_ratio);
    }
out:
    free(r);
    owt_sim_free(&sim);
    owt_cfg_free(&cfg);
    return status;
}
