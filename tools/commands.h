/*
 * The subcommands of `travlearn`. Each one is `int tl_cmd_<name>(int argc,
 * char **argv)` in tools/cmd_<name>.c: argv[0] is the subcommand's name,
 * the return value is the process exit status (TL_EXIT_*). Each prints
 * its own usage for -h/--help.
 *
 * To add a subcommand: write tools/cmd_<name>.c, declare its function
 * here, and add one line to the table in tools/main.c.
 */
#ifndef TRAVLEARN_TOOLS_COMMANDS_H
#define TRAVLEARN_TOOLS_COMMANDS_H

#define TL_EXIT_OK 0
#define TL_EXIT_FAIL 1      /* the job failed (bad input, mismatch, I/O) */
#define TL_EXIT_USAGE 2     /* bad command line */
#define TL_EXIT_DAMAGED 3   /* done, but the input log was truncated or damaged */

int tl_cmd_replay(int argc, char **argv);
int tl_cmd_info(int argc, char **argv);
int tl_cmd_sim(int argc, char **argv);
int tl_cmd_bench(int argc, char **argv);
int tl_cmd_demo(int argc, char **argv);
int tl_cmd_label(int argc, char **argv);
int tl_cmd_eval(int argc, char **argv);
int tl_cmd_import(int argc, char **argv);

#endif /* TRAVLEARN_TOOLS_COMMANDS_H */
