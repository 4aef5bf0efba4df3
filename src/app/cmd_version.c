/* cmd_version.c: `owt-hil version`: program version and the versions of the libraries linked. */
#include <stdio.h>

const char cmd_version_summary[] = "print the version";

int cmd_version(int argc, char **argv);
int cmd_version(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    printf("owt-hil 0.1.0\n");
    return 0;
}
