/*
 * The subcommands of `travlearn`. Each one is `int tl_cmd_<name>(int argc,
 * char **argv)` in tools/cmd_<name>.c: argv[0] is the subcommand's name,
 * the return value is the process exit status (TL_EXIT_*). Each parses its
 * command line with tl_cli_start (tools/common/cli.h) over its table in
 * tools/common/cli_tables.c, which also gives its --help, the man page and
 * the bash completion.
 *
 * Messages: errors and warnings go to stderr as "travlearn <cmd>: ...";
 * results go to stdout.
 *
 * To add a subcommand: write tools/cmd_<name>.c, declare its function
 * here, add its table to tools/common/cli_tables.c (and to
 * tl_cli_commands) and one line to the table in tools/main.c.
 */
#ifndef TRAVLEARN_TOOLS_COMMANDS_H
#define TRAVLEARN_TOOLS_COMMANDS_H

#include "common/cli.h"

/* Exit codes, the same for every command (README.md lists them too). */
#define TL_EXIT_OK 0
#define TL_EXIT_FAIL 1      /* the job failed (bad input, mismatch, I/O) */
#define TL_EXIT_USAGE 2     /* bad command line */
#define TL_EXIT_DAMAGED 3   /* done, but the input log was truncated or damaged */

/* The exit code for what tl_cli_start returned when it was not TL_CLI_GO:
 * 0 after --help, 2 after a usage error. */
#define TL_CLI_EXIT(rc) ((rc) == TL_CLI_HELP ? TL_EXIT_OK : TL_EXIT_USAGE)

int tl_cmd_replay(int argc, char **argv);
int tl_cmd_info(int argc, char **argv);
int tl_cmd_sim(int argc, char **argv);
int tl_cmd_bench(int argc, char **argv);
int tl_cmd_demo(int argc, char **argv);
int tl_cmd_label(int argc, char **argv);
int tl_cmd_eval(int argc, char **argv);
int tl_cmd_import(int argc, char **argv);
int tl_cmd_run(int argc, char **argv);

#endif /* TRAVLEARN_TOOLS_COMMANDS_H */
