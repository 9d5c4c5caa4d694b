/* The subcommands of the noffset CLI.  Each takes argv starting at the command name and
 * returns the process exit code: 0 success, 1 failure (algorithm, check), 2 bad input or
 * usage.  Every error is one line on stderr, prefixed "noffset: ". */
#ifndef NOF_CLI_CLI_H
#define NOF_CLI_CLI_H

#include <noffset/abi.h>

#include "util/error.h"

#ifndef NOF_VERSION_STRING
#define NOF_VERSION_STRING "0.1.0"
#endif

int nof_cli_run(int argc, char **argv);
int nof_cli_plugins(int argc, char **argv);
int nof_cli_describe(int argc, char **argv);
int nof_cli_check(int argc, char **argv);
int nof_cli_bench(int argc, char **argv);

/* Exit code for a failed call's status: bad input / usage 2, everything else 1. */
int nof_cli_exit_code(int status);
/* Prints "noffset: MSG" and returns nof_cli_exit_code(status). */
int nof_cli_fail(const nof_error *err, int status);

#endif
