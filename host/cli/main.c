/* pavedyn CLI — entry point and subcommand dispatch (command-line tool).
 *
 * After the subcommand: an interruption (pd_cli_catch_signals) exits 128 + the
 * signal number, and a failed write to standard output (a full disk behind a
 * redirection, a closed pipe) exits 1 with the reason.
 *
 * Before the subcommands that parallelize with OpenMP (run, merge, life, damage), OpenBLAS is set
 * to one thread (pd_blas_pin_single_thread, docs/cli.md "Threads"): no oversubscription, and
 * results that do not depend on the core count. `pavedyn bench` sets its own DGEMM thread count. */
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "pd_bench.h"

typedef struct {
    const char *name;
    int (*fn)(int, char **);
    const char *help;
} pd_cli_entry;

static const pd_cli_entry COMMANDS[] = {
#define PD_CLI_COMMAND(name) { #name, pd_cli_cmd_##name, pd_cli_help_##name },
#include "pd_cli_commands.h"
#undef PD_CLI_COMMAND
};

/* the subcommands whose CHOLMOD/LAPACK calls run beside (or inside) OpenMP threads */
static int pins_blas(const char *name)
{
    static const char *const PIN[] = { "run", "merge", "life", "damage" };
    for (size_t i = 0; i < sizeof PIN / sizeof PIN[0]; i++)
        if (strcmp(name, PIN[i]) == 0) return 1;
    return 0;
}

static void usage(FILE *fp)
{
    fprintf(fp,
            "usage: pavedyn [--version] [--help] SUBCOMMAND [ARGS]\n\n"
            "Heavy-vehicle dynamics on jointed concrete pavements (thesis: Abbo 1987, MIT).\n\n"
            "subcommands:\n");
    for (size_t i = 0; i < sizeof COMMANDS / sizeof COMMANDS[0]; i++)
        fprintf(fp, "  %-10s %s\n", COMMANDS[i].name, COMMANDS[i].help);
    fprintf(fp, "\nRun 'pavedyn SUBCOMMAND --help' for the options of one subcommand.\n");
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        usage(stderr);
        return PD_EXIT_INPUT;
    }
    if (strcmp(argv[1], "--version") == 0 || strcmp(argv[1], "version") == 0) {
        printf("pavedyn %s\n", pd_version());
        return PD_EXIT_OK;
    }
    if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0 || strcmp(argv[1], "help") == 0) {
        usage(stdout);
        return PD_EXIT_OK;
    }
    for (size_t i = 0; i < sizeof COMMANDS / sizeof COMMANDS[0]; i++)
        if (strcmp(argv[1], COMMANDS[i].name) == 0) {
            if (pins_blas(argv[1])) pd_blas_pin_single_thread();
            int code = COMMANDS[i].fn(argc - 1, argv + 1);
            int sig = pd_cli_signal_caught();
            if (sig) {
                fprintf(stderr, "pavedyn %s: interrupted by signal %d (%s): stopped, temporaries removed, no output "
                                "committed after the signal\n",
                        argv[1], sig, sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : sig == SIGHUP ? "SIGHUP" : "?");
                return 128 + sig;
            }
            /* a write that failed earlier set the error flag (its errno is the best guess
             * when the final flush itself succeeds); else the final flush reports it */
            int earlier = ferror(stdout), e_before = errno;
            int flushed = fflush(stdout) == 0;
            if (!flushed || earlier) {
                int e = !flushed ? errno : e_before;
                fprintf(stderr, "pavedyn %s: writing to standard output failed: %s\n", argv[1],
                        e ? strerror(e) : "I/O error");
                return PD_EXIT_FAIL;
            }
            return code;
        }
    fprintf(stderr, "pavedyn: unknown subcommand '%s'\n", argv[1]);
    usage(stderr);
    return PD_EXIT_INPUT;
}
