/*
 * The output policy's same-file check for a parsed command line (see
 * cli.h): the tables mark which options are read and which written.
 */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "travlearn/port.h"

int tl_cli_check_files(const tl_cli_args_t *a)
{
    const tl_cli_cmd_t *cmd = a->cmd;
    tl_files_t f;
    char msg[1024], role[64];
    size_t i;
    int k, rc = TL_OK;
    tl_files_init(&f);
    /* inputs first, so a message names the input an output would destroy */
    for (k = 0; cmd->operands_in && k < a->n_operands && rc == TL_OK; k++)
        rc = tl_files_input(&f, a->operands[k],
                            cmd->operand && !strchr(cmd->operand, ' ') ? cmd->operand : "input",
                            msg, sizeof msg);
    for (i = 0; i < cmd->n_opts && rc == TL_OK; i++) {
        if (cmd->opts[i].io == TL_CLI_IN && a->v[i].given) {
            snprintf(role, sizeof role, "--%s", cmd->opts[i].name);
            rc = tl_files_input(&f, a->v[i].text, role, msg, sizeof msg);
        }
    }
    for (i = 0; i < cmd->n_opts && rc == TL_OK; i++) {
        if (cmd->opts[i].io == TL_CLI_OUT && a->v[i].given) {
            snprintf(role, sizeof role, "--%s", cmd->opts[i].name);
            rc = tl_files_output(&f, a->v[i].text, role, msg, sizeof msg);
        }
    }
    tl_files_free(&f);
    if (rc != TL_OK) {
        fprintf(stderr, "travlearn %s: %s\n", cmd->name, msg);
        return -1;
    }
    return 0;
}
