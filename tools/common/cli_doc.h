/*
 * Documents generated from the option tables (cli_tables.c): the man page
 * travlearn(1) and the bash completion script. The build runs
 * `travlearn help --man` and `travlearn help --completion bash` to make
 * them (tools/CMakeLists.txt), and installs both.
 */
#ifndef TRAVLEARN_TOOLS_CLI_DOC_H
#define TRAVLEARN_TOOLS_CLI_DOC_H

#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The list of commands, as `travlearn help` prints it. */
void tl_cli_doc_list(FILE *fp);
/* travlearn(1) in troff (man macros). */
void tl_cli_doc_man(FILE *fp);
/* A bash completion script: `complete -F _travlearn travlearn`. */
void tl_cli_doc_bash(FILE *fp);

#ifdef __cplusplus
}
#endif
#endif /* TRAVLEARN_TOOLS_CLI_DOC_H */
