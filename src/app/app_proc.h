/* app_proc.h: the child processes and folders of the commands that run other programs
 * (sweep, experiment): this executable's path, nested folders, fork/exec with the output to
 * a file, and the wait for an exit status. */
#ifndef APP_PROC_H
#define APP_PROC_H

#include <stddef.h>
#include <sys/types.h>

/* The path of this executable (/proc/self/exe), "" when unknown. */
void app_self_exe(char *buf, size_t size);

/* mkdir -p path (mode 0777 before the umask): 0 or -errno. */
int app_mkdirs(const char *path);

/* fork/exec argv (argv[0] searched in PATH when it holds no '/'), in cwd (NULL: this one),
 * stdin from /dev/null, stdout and stderr to out_path (created or truncated, never through a
 * symbolic link; NULL: inherited). Returns the child's pid, or -1 when fork failed; a child
 * that cannot chdir exits 127, one that cannot exec says so on its stderr and exits 127. */
pid_t app_spawn(char *const argv[], const char *out_path, const char *cwd);

/* Wait for pid: its exit status, 128 + the signal that killed it, 127 when waitpid fails. */
int app_wait(pid_t pid);

#endif
