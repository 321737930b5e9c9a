/* travlearn: one command, many subcommands (see commands.h). */
#include <stdio.h>
#include <string.h>

#include "commands.h"
#include "common/cli_doc.h"
#include "common/cli_tables.h"
#include "travlearn/core.h"

typedef struct {
    const tl_cli_cmd_t *cli;    /* options, usage, help (tools/common/cli_tables.c) */
    int (*fn)(int argc, char **argv);
} tl_command_t;

/* One line per subcommand; `travlearn help` lists them in the order of
 * tl_cli_commands. */
static const tl_command_t commands[] = {
    {&tl_cli_demo, tl_cmd_demo},   {&tl_cli_replay, tl_cmd_replay}, {&tl_cli_info, tl_cmd_info},
    {&tl_cli_sim, tl_cmd_sim},     {&tl_cli_bench, tl_cmd_bench},   {&tl_cli_label, tl_cmd_label},
    {&tl_cli_eval, tl_cmd_eval},   {&tl_cli_import, tl_cmd_import}, {&tl_cli_run, tl_cmd_run},
};

#define N_COMMANDS (sizeof commands / sizeof commands[0])

static const tl_command_t *find(const char *name)
{
    size_t i;
    for (i = 0; i < N_COMMANDS; i++)
        if (strcmp(commands[i].cli->name, name) == 0)
            return &commands[i];
    return NULL;
}

/* `travlearn help [COMMAND]`, `help --man`, `help --completion bash`. */
static int help(int argc, char **argv)
{
    tl_cli_args_t a;
    const tl_command_t *c;
    int rc = tl_cli_start(&tl_cli_help_cmd, argc, argv, &a, NULL);
    if (rc != TL_CLI_GO)
        return TL_CLI_EXIT(rc);
    if (tl_cli_given(&a, TL_HELP_MAN) || tl_cli_given(&a, TL_HELP_COMPLETION)) {
        rc = TL_EXIT_OK;
        if (a.n_operands > 0 || (tl_cli_given(&a, TL_HELP_MAN) &&
                                 tl_cli_given(&a, TL_HELP_COMPLETION))) {
            tl_cli_usage_error(&tl_cli_help_cmd, "--man and --completion take no COMMAND and "
                                                 "not each other");
            rc = TL_EXIT_USAGE;
        } else if (tl_cli_given(&a, TL_HELP_MAN)) {
            tl_cli_doc_man(stdout);
        } else {
            tl_cli_doc_bash(stdout);
        }
        return fflush(stdout) == 0 && rc == TL_EXIT_OK ? rc : (rc ? rc : TL_EXIT_FAIL);
    }
    if (a.n_operands == 0) {
        tl_cli_doc_list(stdout);
        return TL_EXIT_OK;
    }
    c = find(a.operands[0]);
    if (!c) {
        fprintf(stderr, "travlearn: unknown command '%s'\n\n", a.operands[0]);
        tl_cli_doc_list(stderr);
        return TL_EXIT_USAGE;
    }
    {
        char help_opt[] = "--help";
        char *sub[3];
        sub[0] = a.operands[0];
        sub[1] = help_opt;
        sub[2] = NULL;
        return c->fn(2, sub);
    }
}

int main(int argc, char **argv)
{
    const tl_command_t *c;
    if (argc < 2) {
        tl_cli_doc_list(stderr);
        return TL_EXIT_USAGE;
    }
    if (strcmp(argv[1], "help") == 0 || strcmp(argv[1], "--help") == 0 ||
        strcmp(argv[1], "-h") == 0)
        return help(argc - 1, argv + 1);
    if (strcmp(argv[1], "--version") == 0 || strcmp(argv[1], "version") == 0) {
        printf("travlearn %s\n", TL_VERSION_STRING);
        return TL_EXIT_OK;
    }
    c = find(argv[1]);
    if (!c) {
        fprintf(stderr, "travlearn: unknown command '%s'\n\n", argv[1]);
        tl_cli_doc_list(stderr);
        return TL_EXIT_USAGE;
    }
    return c->fn(argc - 1, argv + 1);
}
