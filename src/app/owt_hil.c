/* owt_hil.c: the owt-hil program: dispatches to one subcommand per src/app/cmd_<name>.c.
 * Exit status: 0 success, 1 runtime failure, 2 bad usage or bad input (config, DBC, log). */
#include <stdio.h>
#include <string.h>

#define X(name)                                                                                    \
    int cmd_##name(int argc, char **argv);                                                         \
    extern const char cmd_##name##_summary[];
#include "cmd_table.h"
#undef X

struct command {
    const char *name;
    int (*run)(int argc, char **argv);
    const char *summary;
};

static const struct command commands[] = {
#define X(name) {#name, cmd_##name, cmd_##name##_summary},
#include "cmd_table.h"
#undef X
    {NULL, NULL, NULL},
};

static void usage(FILE *f)
{
    fprintf(
        f,
        "usage: owt-hil COMMAND [ARGS...]   (owt-hil help COMMAND, or COMMAND --help)\n"
        "       owt-hil --version\n\n"
        "A hardware-in-the-loop CAN emulator of the IEA 22-MW monopile offshore wind turbine.\n\n"
        "commands:\n");
    for (const struct command *c = commands; c->name; c++)
        fprintf(f, "  %-12s %s\n", c->name, c->summary);
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        usage(stderr);
        return 2;
    }
    if (!strcmp(argv[1], "--version") || !strcmp(argv[1], "-V"))
        return cmd_version(1, argv + 1);
    if (!strcmp(argv[1], "help") && argc >= 3) { /* help CMD = CMD --help */
        for (const struct command *c = commands; c->name; c++)
            if (!strcmp(c->name, argv[2])) {
                char *av[] = {argv[2], "--help", NULL};
                return c->run(2, av);
            }
        fprintf(stderr, "owt-hil: unknown command '%s'\n", argv[2]);
        usage(stderr);
        return 2;
    }
    if (!strcmp(argv[1], "-h") || !strcmp(argv[1], "--help") || !strcmp(argv[1], "help")) {
        usage(stdout);
        return 0;
    }
    for (const struct command *c = commands; c->name; c++)
        if (!strcmp(c->name, argv[1]))
            return c->run(argc - 1, argv + 1);
    fprintf(stderr, "owt-hil: unknown command '%s'\n", argv[1]);
    usage(stderr);
    return 2;
}
