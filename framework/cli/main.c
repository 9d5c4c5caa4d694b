/* noffset: the command-line host. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "loader/loader.h"

static void usage(FILE *f)
{
    fputs("usage: noffset COMMAND [ARGS]\n"
          "\n"
          "  run PIPELINE.json [-i GEOMETRY] [-o OUTPUT|none] [--format FMT] [--set KEY=VALUE]...\n"
          "      [-q|-v] [--report REPORT.json] [--plugin-path DIR]\n"
          "                      run a pipeline (docs/pipelines.md); FMT: msh22 msh41 vtu node svg\n"
          "  plugins [--plugin-path DIR]\n"
          "                      list the plugins found, one a line, name first\n"
          "  describe PLUGIN [--markdown] [--plugin-path DIR]\n"
          "                      a plugin's parameters with types, defaults, units and ranges\n"
          "  check MESH [--geometry GEOMETRY] [--json] [--require valid|conforming|bmcdt]\n"
          "      [--allow sliver-deviations]\n"
          "                      exact BMCDT verification; exit 0 pass, 1 fail, 2 unreadable\n"
          "  bench A.json B.json... [-i GEOMETRY]... [-n RUNS] [--set KEY=VALUE]... [--json]\n"
          "                      run pipelines side by side (each run its own process) and\n"
          "                      compare times, memory, mesh, plugin and check figures\n"
          "  --help, --version\n",
          f);
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        usage(stderr);
        return 2;
    }
    const char *cmd = argv[1];
    if (strcmp(cmd, "--help") == 0 || strcmp(cmd, "-h") == 0 || strcmp(cmd, "help") == 0) {
        usage(stdout);
        return 0;
    }
    if (strcmp(cmd, "--version") == 0) {
        printf("noffset %s (plugin ABI %d.%d)\n", NOF_VERSION_STRING, NOF_ABI_MAJOR, NOF_ABI_MINOR);
        return 0;
    }
    nof_error err = {0};
    if (nof_loader_init(&err)) {
        fprintf(stderr, "noffset: %s\n", err.msg);
        return 2;
    }
    int rc;
    if (strcmp(cmd, "run") == 0)
        rc = nof_cli_run(argc - 1, argv + 1);
    else if (strcmp(cmd, "plugins") == 0)
        rc = nof_cli_plugins(argc - 1, argv + 1);
    else if (strcmp(cmd, "describe") == 0)
        rc = nof_cli_describe(argc - 1, argv + 1);
    else if (strcmp(cmd, "check") == 0)
        rc = nof_cli_check(argc - 1, argv + 1);
    else if (strcmp(cmd, "bench") == 0)
        rc = nof_cli_bench(argc - 1, argv + 1);
    else {
        fprintf(stderr, "noffset: unknown command '%s' (see noffset --help)\n", cmd);
        rc = 2;
    }
    nof_loader_exit();
    return rc;
}
