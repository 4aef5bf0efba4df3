/* app_sweep_slurm.c: `owt-hil sweep --slurm` (docs/sweeps.md): DIR/slurm/cases.sbatch, an
 * array of the same --case-index runs the workers make, and DIR/slurm/aggregate.sbatch, the
 * aggregation after all of them (--dependency=afterok), both submitted with sbatch (or
 * $OWT_SBATCH). */
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "app_proc.h"
#include "app_sweep.h"
#include "owt/out.h"

/* Read sbatch --parsable's job id from a pipe. */
static int sbatch(char *const argv[], char *jobid, size_t size)
{
    int fds[2];
    if (pipe(fds))
        return -errno;
    pid_t p = fork();
    if (p == 0) {
        close(fds[0]);
        dup2(fds[1], 1);
        close(fds[1]);
        execvp(argv[0], argv);
        fprintf(stderr, "exec %s: %s\n", argv[0], strerror(errno));
        _exit(127);
    }
    close(fds[1]);
    if (p < 0) {
        close(fds[0]);
        return -errno;
    }
    size_t k = 0;
    int stop = 0; /* set at the first non-digit after the id (";cluster", newline) */
    ssize_t r;
    char buf[256];
    while ((r = read(fds[0], buf, sizeof buf)) > 0)
        for (ssize_t j = 0; j < r; j++)
            if (!stop && k + 1 < size && buf[j] >= '0' && buf[j] <= '9')
                jobid[k++] = buf[j];
            else if (k > 0)
                stop = 1;
    close(fds[0]);
    jobid[k] = 0;
    int st = app_wait(p);
    return st == 0 && k > 0 ? 0 : -EIO;
}

int sw_submit(const struct sw_spec *s, const char *sweep_file, const char *out_dir,
              const char *partition, const char *time_limit, long array_max)
{
    char exe[PATH_MAX], file[PATH_MAX], out[PATH_MAX], dir[PATH_MAX + 16], p1[PATH_MAX + 64],
        p2[PATH_MAX + 64];
    app_self_exe(exe, sizeof exe);
    if (!realpath(sweep_file, file) || !realpath(out_dir, out))
        return fprintf(stderr, "owt-hil sweep: cannot resolve %s or %s\n", sweep_file, out_dir), 1;
    for (const char *c = out; *c; c++) /* the paths go into a shell script unquoted-safe */
        if (*c == '\'' || *c == '\n')
            return fprintf(stderr, "owt-hil sweep: --out path holds a quote or newline\n"), 2;
    if (strchr(file, '\'') || strchr(exe, '\''))
        return fprintf(stderr, "owt-hil sweep: a path holds a quote\n"), 2;
    snprintf(dir, sizeof dir, "%s/slurm", out);
    if (app_mkdirs(dir))
        return fprintf(stderr, "owt-hil sweep: cannot create %s\n", dir), 1;
    snprintf(p1, sizeof p1, "%s/cases.sbatch", dir);
    snprintf(p2, sizeof p2, "%s/aggregate.sbatch", dir);
    struct owt_out o;
    if (owt_out_open(&o, p1, OWT_OUT_FORCE, NULL))
        return 1;
    fprintf(o.f, "#!/bin/sh\n#SBATCH --job-name=owt-sweep\n#SBATCH --array=0-%zu", s->n_cases - 1);
    if (array_max > 0)
        fprintf(o.f, "%%%ld", array_max);
    fprintf(o.f,
            "\n#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=1\n#SBATCH --output='%s/case-%%a.out'\n",
            dir);
    if (partition)
        fprintf(o.f, "#SBATCH --partition=%s\n", partition);
    if (time_limit)
        fprintf(o.f, "#SBATCH --time=%s\n", time_limit);
    fprintf(o.f,
            "# one case per array task; the shared folder is the only contract\n"
            "exec '%s' sweep '%s' --out '%s' --case-index \"$SLURM_ARRAY_TASK_ID\"\n",
            exe, file, out);
    if (owt_out_commit(&o, NULL) || owt_out_open(&o, p2, OWT_OUT_FORCE, NULL))
        return 1;
    fprintf(o.f,
            "#!/bin/sh\n#SBATCH --job-name=owt-sweep-aggregate\n#SBATCH --ntasks=1\n"
            "#SBATCH --output='%s/aggregate.out'\n",
            dir);
    if (partition)
        fprintf(o.f, "#SBATCH --partition=%s\n", partition);
    if (time_limit)
        fprintf(o.f, "#SBATCH --time=%s\n", time_limit);
    fprintf(o.f, "exec '%s' sweep --aggregate '%s'\n", exe, out);
    if (owt_out_commit(&o, NULL))
        return 1;
    const char *sb = getenv("OWT_SBATCH");
    if (!sb || !*sb)
        sb = "sbatch";
    char id1[64], id2[64], dep[96];
    char *a1[] = {(char *)sb, "--parsable", p1, NULL};
    if (sbatch(a1, id1, sizeof id1))
        return fprintf(stderr, "owt-hil sweep: %s %s failed\n", sb, p1), 1;
    snprintf(dep, sizeof dep, "--dependency=afterok:%s", id1);
    char *a2[] = {(char *)sb, "--parsable", dep, p2, NULL};
    if (sbatch(a2, id2, sizeof id2))
        return fprintf(stderr, "owt-hil sweep: %s %s failed (array job %s is queued)\n", sb, p2,
                       id1),
               1;
    printf("cases: job %s (array 0-%zu)\naggregate: job %s (afterok:%s)\nresults: %s/metrics.csv\n",
           id1, s->n_cases - 1, id2, id1, out);
    return 0;
}
