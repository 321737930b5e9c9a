/*
 * The command line of every `travlearn` command: one parser (getopt_long)
 * over per-command option tables (cli_tables.c), and everything generated
 * from those tables: each command's --help, the man page and the bash
 * completion (cli_doc.c).
 *
 * What every command accepts:
 *   --opt VALUE and --opt=VALUE (an empty VALUE is refused, and so is a
 *   VALUE that is itself a long option: `--out --verify` names no file);
 *   a unique prefix of a long option (getopt_long's rule; an ambiguous one
 *   is refused with the candidates); the short options of the table;
 *   operands anywhere, and `--` to end the options;
 *   -h/--help, -q/--quiet, -v/--verbose (the common options: not in the
 *   tables, added to every command).
 * The last value of a repeated option wins. Values are checked against the
 * table (whole numbers and numbers within bounds, choices) and the message
 * names the option, the value and what was expected:
 *   "bad --frames '0': expected a whole number 1..1000000".
 *
 * To add an option: add its id to the command's enum in cli_tables.h and
 * its row to the command's table in cli_tables.c; read its value in
 * tools/cmd_<name>.c with tl_cli_given / tl_cli_text / .u / .d / .choice.
 * The help, the man page, the completion and test cli_doc follow.
 */
#ifndef TRAVLEARN_TOOLS_CLI_H
#define TRAVLEARN_TOOLS_CLI_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The kind of value an option takes. */
typedef enum {
    TL_CLI_FLAG = 0,    /* no value */
    TL_CLI_TEXT,        /* any non-empty text */
    TL_CLI_FILE,        /* a file's path (completes file names) */
    TL_CLI_DIR,         /* a folder's path (completes folder names) */
    TL_CLI_UINT,        /* a whole number in [umin, umax] (decimal digits only) */
    TL_CLI_NUMBER,      /* a finite decimal number in [dmin, dmax] (dmin excluded if min_open) */
    TL_CLI_CHOICE       /* one of `choices` ("skip|stop") */
} tl_cli_kind_t;

typedef struct {
    const char *name;       /* the long name without "--" */
    char short_name;        /* '\0': none */
    tl_cli_kind_t kind;
    const char *arg;        /* the value's name in the help ("N", "FILE"); NULL for flags */
    const char *help;       /* what it does; '\n' breaks lines */
    const char *dflt;       /* the value when not given (parsed as if given), or NULL */
    const char *choices;    /* TL_CLI_CHOICE: "a|b|c" */
    uint64_t umin, umax;    /* TL_CLI_UINT bounds */
    double dmin, dmax;      /* TL_CLI_NUMBER bounds */
    int min_open;           /* TL_CLI_NUMBER: dmin itself is refused */
    int io;                 /* TL_CLI_FILE: TL_CLI_IN (read) or TL_CLI_OUT (written), for
                               tl_cli_check_files; 0: neither */
} tl_cli_opt_t;

enum { TL_CLI_IN = 1, TL_CLI_OUT = 2 };

/* A command's table. */
typedef struct {
    const char *name;        /* "sim" */
    const char *summary;     /* one line, for `travlearn help` and the man page */
    /* Usage lines after "travlearn NAME ", '\n' between them; a line that
     * starts with a space continues the one before. */
    const char *synopsis;
    const char *description; /* paragraphs ('\n' breaks lines, "\n\n" paragraphs) */
    const tl_cli_opt_t *opts;
    size_t n_opts;
    const char *operand;     /* operands' name in messages ("LOG"), NULL if none */
    int min_operands, max_operands; /* max -1: no limit */
    int operands_in;         /* 1: the operands are files the command reads */
    const char *quiet_help;  /* what --quiet leaves out for this command */
    const char *verbose_help; /* what --verbose adds */
    const char *exits;       /* "0 done, 1 failed, 2 usage" */
} tl_cli_cmd_t;

/* Text a command adds after the options in its --help (e.g. the list of
 * scenarios, which lives above tools/common). */
typedef void (*tl_cli_more_fn)(FILE *fp);

/* An option's value after parsing. */
typedef struct {
    unsigned given;          /* times given on the command line */
    const char *text;        /* the (last) value's text, or the default's; NULL if neither */
    uint64_t u;              /* TL_CLI_UINT */
    double d;                /* TL_CLI_NUMBER */
    unsigned choice;         /* TL_CLI_CHOICE: index into choices */
} tl_cli_value_t;

#define TL_CLI_MAX_OPTS 48

typedef struct {
    const tl_cli_cmd_t *cmd;
    tl_cli_value_t v[TL_CLI_MAX_OPTS];  /* indexed by the command's option ids */
    char **operands;         /* argv + 1: the parser gathers the operands there */
    int n_operands;
    int verbosity;           /* -1 --quiet, 0, 1 --verbose */
} tl_cli_args_t;

/* What the parse found. */
enum {
    TL_CLI_GO = 0,           /* run the command */
    TL_CLI_HELP = 1,         /* --help was given */
    TL_CLI_BAD = 2           /* a usage error (msg says which) */
};

/* Parse argv (argv[0] is the command's name) into *a; no output. Returns
 * TL_CLI_GO, TL_CLI_HELP or TL_CLI_BAD with msg naming the problem (without
 * the "travlearn NAME: " prefix). Operand counts are checked against the
 * table. argv's order changes (as with getopt_long): the operands end up
 * in argv[1..n_operands]. Reentrant across calls (getopt_long's state is
 * reset), not across threads. */
int tl_cli_parse(const tl_cli_cmd_t *cmd, int argc, char **argv, tl_cli_args_t *a, char *msg,
                 size_t msg_len);

/* tl_cli_parse, then: on --help the help (with `more`'s text, which may be
 * NULL) on stdout; on a usage error "travlearn NAME: <msg>" and a pointer
 * to --help on stderr (with the usage lines between them when nothing was
 * given at all). Returns what tl_cli_parse returned. */
int tl_cli_start(const tl_cli_cmd_t *cmd, int argc, char **argv, tl_cli_args_t *a,
                 tl_cli_more_fn more);

/* A usage error found by the command itself, reported as tl_cli_start
 * does (printf format). */
#if defined(__GNUC__)
__attribute__((format(printf, 2, 3)))
#endif
void tl_cli_usage_error(const tl_cli_cmd_t *cmd, const char *fmt, ...);

/* The command's whole --help text (more may be NULL) / its usage lines. */
void tl_cli_help(FILE *fp, const tl_cli_cmd_t *cmd, tl_cli_more_fn more);
void tl_cli_usage(FILE *fp, const tl_cli_cmd_t *cmd);

/* Option `id` was given / its text (the default's when not given). */
int tl_cli_given(const tl_cli_args_t *a, int id);
const char *tl_cli_text(const tl_cli_args_t *a, int id);

/* Check a value against an option's table row as the parser does (also
 * for values that arrive another way); 0, or -1 with msg. */
int tl_cli_convert(const tl_cli_opt_t *o, const char *text, tl_cli_value_t *v, char *msg,
                   size_t msg_len);

/* The output policy's same-file check (port.h) for a parsed command line:
 * no option marked TL_CLI_OUT names one of the input files (operands_in
 * operands, options marked TL_CLI_IN) or another output, also through
 * links. Returns 0, or -1 after "travlearn NAME: --out x is the same file
 * as LOG y: ..." on stderr (the command then exits 1). */
int tl_cli_check_files(const tl_cli_args_t *a);

/* The common options every command accepts, after its own. */
extern const tl_cli_opt_t tl_cli_common_opts[];
extern const size_t tl_cli_n_common_opts;

#ifdef __cplusplus
}
#endif
#endif /* TRAVLEARN_TOOLS_CLI_H */
