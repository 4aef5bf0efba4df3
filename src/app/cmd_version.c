/* cmd_version.c: `owt-hil version`: program version and the versions of the libraries linked. */
#include <stdio.h>

#ifndef OWT_VERSION /* from project(VERSION) in CMakeLists.txt */
#error "OWT_VERSION must be defined by the build"
#endif

const char cmd_version_summary[] = "print the version";

int cmd_version(int argc, char **argv);
int cmd_version(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    printf("owt-hil %s\n", OWT_VERSION);
    return 0;
}
