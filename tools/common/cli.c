/*
 * The one option parser (see cli.h): getopt_long over a command's table,
 * values checked against the table, messages in one style.
 */
#define _GNU_SOURCE /* getopt_long */
#include "cli.h"

#include <getopt.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "travlearn/port.h"

#define HELP_COLUMN 22 /* option help starts here in --help */

const tl_cli_opt_t tl_cli_common_opts[] = {
    {.name = "help", .short_name = 'h', .kind = TL_CLI_FLAG, .help = "this help"},
    {.name = "quiet", .short_name = 'q', .kind = TL_CLI_FLAG,
     .help = "no progress bar, notes or warnings (errors still print)"},
    {.name = "verbose", .short_name = 'v', .kind = TL_CLI_FLAG, .help = "more detail"},
};
const size_t tl_cli_n_common_opts = sizeof tl_cli_common_opts / sizeof tl_cli_common_opts[0];

enum { COMMON_HELP, COMMON_QUIET, COMMON_VERBOSE };

/* getopt_long's val for table option i (above every char). */
#define VAL_OPT(i) (256 + (int)(i))
#define VAL_COMMON(i) (512 + (int)(i))

static int fail(char *msg, size_t msg_len, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

static int fail(char *msg, size_t msg_len, const char *fmt, ...)
{
    va_list ap;
    if (msg != NULL && msg_len > 0) {
        va_start(ap, fmt);
        (void)vsnprintf(msg, msg_len, fmt, ap);
        va_end(ap);
    }
    return TL_CLI_BAD;
}

/* Option i of the command's table followed by the common options. */
static const tl_cli_opt_t *nth(const tl_cli_cmd_t *cmd, size_t i)
{
    return i < cmd->n_opts ? &cmd->opts[i] : &tl_cli_common_opts[i - cmd->n_opts];
}

/* getopt_long's val of option i (as nth counts). */
static int val_of(const tl_cli_cmd_t *cmd, size_t i)
{
    return i < cmd->n_opts ? VAL_OPT(i) : VAL_COMMON(i - cmd->n_opts);
}

/* Decimal digits only, at most max. */
static int parse_u64(const char *s, uint64_t *out)
{
    uint64_t v = 0;
    if (*s == '\0')
        return -1;
    for (; *s != '\0'; s++) {
        uint64_t d;
        if (*s < '0' || *s > '9')
            return -1;
        d = (uint64_t)(*s - '0');
        if (v > (UINT64_MAX - d) / 10u)
            return -1;
        v = v * 10u + d;
    }
    *out = v;
    return 0;
}

/* "a, b or c" from "a|b|c". */
static void choice_list(const char *choices, char *buf, size_t len)
{
    size_t n = 0, i, k = 0, o = 0;
    for (i = 0; choices[i]; i++)
        n += choices[i] == '|';
    buf[0] = '\0';
    for (i = 0; choices[i] && o + 6 < len; i++) {
        if (choices[i] == '|') {
            const char *sep = ++k == n ? " or " : ", ";
            size_t sl = strlen(sep);
            memcpy(buf + o, sep, sl);
            o += sl;
        } else {
            buf[o++] = choices[i];
        }
    }
    buf[o] = '\0';
}

int tl_cli_convert(const tl_cli_opt_t *o, const char *text, tl_cli_value_t *v, char *msg,
                   size_t msg_len)
{
    v->text = text;
    switch (o->kind) {
    case TL_CLI_UINT: {
        uint64_t u;
        if (parse_u64(text, &u) != 0 || u < o->umin || u > o->umax) {
            fail(msg, msg_len, "bad --%s '%s': expected a whole number %llu..%llu", o->name, text,
                 (unsigned long long)o->umin, (unsigned long long)o->umax);
            return -1;
        }
        v->u = u;
        return 0;
    }
    case TL_CLI_NUMBER: {
        double d;
        if (tl_parse_double(text, strlen(text), &d) != TL_OK) {
            fail(msg, msg_len, "bad --%s '%s': expected a number", o->name, text);
            return -1;
        }
        if (d < o->dmin || (o->min_open && d == o->dmin) || d > o->dmax) {
            fail(msg, msg_len, "--%s %s is out of range: expected %s %.15g and at most %.15g",
                 o->name, text, o->min_open ? "more than" : "at least", o->dmin, o->dmax);
            return -1;
        }
        v->d = d;
        return 0;
    }
    case TL_CLI_CHOICE: {
        const char *c = o->choices;
        unsigned k = 0;
        size_t tl = strlen(text);
        char list[256];
        while (c && *c) {
            const char *bar = strchr(c, '|');
            size_t cl = bar ? (size_t)(bar - c) : strlen(c);
            if (cl == tl && strncmp(c, text, tl) == 0) {
                v->choice = k;
                return 0;
            }
            k++;
            c = bar ? bar + 1 : c + cl;
        }
        choice_list(o->choices ? o->choices : "", list, sizeof list);
        fail(msg, msg_len, "--%s takes %s, not '%s'", o->name, list, text);
        return -1;
    }
    default:
        return 0;
    }
}

/* The option text as typed, without "=value" (for messages). */
static void typed(const char *arg, char *buf, size_t len)
{
    const char *eq = strchr(arg, '=');
    size_t n = eq ? (size_t)(eq - arg) : strlen(arg);
    if (n >= len)
        n = len - 1;
    memcpy(buf, arg, n);
    buf[n] = '\0';
}

/* An unknown or ambiguous long option: name the candidates of a prefix. */
static int unknown(const tl_cli_cmd_t *cmd, const char *arg, char *msg, size_t msg_len)
{
    char name[64], cands[256];
    size_t i, n = 0, o = 0, pl;
    typed(arg, name, sizeof name);
    if (strncmp(name, "--", 2) != 0)
        return fail(msg, msg_len, "unknown option '%s'", name);
    pl = strlen(name) - 2;
    cands[0] = '\0';
    for (i = 0; i < cmd->n_opts + tl_cli_n_common_opts; i++) {
        const tl_cli_opt_t *op = nth(cmd, i);
        if (pl > 0 && strncmp(op->name, name + 2, pl) == 0) {
            int w = snprintf(cands + o, sizeof cands - o, "%s--%s", n ? ", " : "", op->name);
            if (w > 0 && (size_t)w < sizeof cands - o)
                o += (size_t)w;
            n++;
        }
    }
    if (n > 1)
        return fail(msg, msg_len, "ambiguous option '%s' (%s)", name, cands);
    return fail(msg, msg_len, "unknown option '%s'", name);
}

static const tl_cli_opt_t *opt_of(const tl_cli_cmd_t *cmd, int val)
{
    if (val >= VAL_COMMON(0) && val < VAL_COMMON(tl_cli_n_common_opts))
        return &tl_cli_common_opts[val - VAL_COMMON(0)];
    if (val >= VAL_OPT(0) && val < VAL_OPT(cmd->n_opts))
        return &cmd->opts[val - VAL_OPT(0)];
    return NULL;
}

/* The val of short option c, or 0. */
static int short_val(const tl_cli_cmd_t *cmd, int c)
{
    size_t i;
    for (i = 0; i < cmd->n_opts + tl_cli_n_common_opts; i++)
        if (nth(cmd, i)->short_name == c)
            return val_of(cmd, i);
    return 0;
}

int tl_cli_parse(const tl_cli_cmd_t *cmd, int argc, char **argv, tl_cli_args_t *a, char *msg,
                 size_t msg_len)
{
    struct option longs[TL_CLI_MAX_OPTS + 8];
    char shorts[2 * (TL_CLI_MAX_OPTS + 8) + 4];
    size_t i, n_long = 0, n_short = 0;
    int quiet = 0, verbose = 0, help = 0, c;

    memset(a, 0, sizeof *a);
    a->cmd = cmd;
    if (cmd->n_opts > TL_CLI_MAX_OPTS)
        return fail(msg, msg_len, "internal: %s has more than %d options", cmd->name,
                    TL_CLI_MAX_OPTS);
    /* Operands are gathered at the front of argv, after argv[0]: each lands
     * at or before the slot it was read from, which getopt_long has passed. */
    a->operands = argv + 1;
    /* "-": operands come back in order as option 1 (so the order never
     * depends on POSIXLY_CORRECT); ":": a missing value is ':', not '?'. */
    shorts[n_short++] = '-';
    shorts[n_short++] = ':';
    for (i = 0; i < cmd->n_opts + tl_cli_n_common_opts; i++) {
        const tl_cli_opt_t *o = nth(cmd, i);
        longs[n_long].name = o->name;
        longs[n_long].has_arg = o->kind == TL_CLI_FLAG ? no_argument : required_argument;
        longs[n_long].flag = NULL;
        longs[n_long].val = val_of(cmd, i);
        n_long++;
        if (o->short_name) {
            shorts[n_short++] = o->short_name;
            if (o->kind != TL_CLI_FLAG)
                shorts[n_short++] = ':';
        }
    }
    memset(&longs[n_long], 0, sizeof longs[n_long]);
    shorts[n_short] = '\0';

    /* Defaults, parsed as given values would be. */
    for (i = 0; i < cmd->n_opts; i++) {
        if (cmd->opts[i].dflt != NULL &&
            tl_cli_convert(&cmd->opts[i], cmd->opts[i].dflt, &a->v[i], msg, msg_len) != 0)
            return TL_CLI_BAD;
    }

    optind = 0; /* glibc: a full re-initialisation, so commands can call each other */
    opterr = 0;
    while ((c = getopt_long(argc, argv, shorts, longs, NULL)) != -1) {
        const tl_cli_opt_t *o;
        int val = c;
        if (c == 1) {
            argv[1 + a->n_operands++] = optarg;
            continue;
        }
        if (c == '?' || c == ':') {
            const char *arg = argv[optind - 1];
            /* optopt: the short option, or the long option's val */
            const tl_cli_opt_t *known = opt_of(cmd, optopt);
            if (known == NULL && optopt > 0 && optopt < 256) {
                known = opt_of(cmd, short_val(cmd, optopt));
                if (known == NULL)
                    return fail(msg, msg_len, "unknown option '-%c'", optopt);
            }
            if (known == NULL)
                return unknown(cmd, arg, msg, msg_len);
            if (c == ':')
                return fail(msg, msg_len, "--%s needs a value", known->name);
            return fail(msg, msg_len, "--%s takes no value", known->name);
        }
        if (c < 256) /* a short option */
            val = short_val(cmd, c);
        o = opt_of(cmd, val);
        if (o == NULL)
            return fail(msg, msg_len, "unknown option '%s'", argv[optind - 1]);
        if (val >= VAL_COMMON(0)) {
            int k = val - VAL_COMMON(0);
            help |= k == COMMON_HELP;
            quiet |= k == COMMON_QUIET;
            verbose |= k == COMMON_VERBOSE;
            continue;
        }
        if (o->kind != TL_CLI_FLAG) {
            if (optarg == NULL || optarg[0] == '\0' ||
                (optarg[0] == '-' && optarg[1] == '-' && optarg[2] != '\0'))
                return fail(msg, msg_len, "--%s needs a value%s%s%s", o->name,
                            optarg && optarg[0] ? " (got the option '" : "",
                            optarg && optarg[0] ? optarg : "", optarg && optarg[0] ? "')" : "");
            if (tl_cli_convert(o, optarg, &a->v[val - VAL_OPT(0)], msg, msg_len) != 0)
                return TL_CLI_BAD;
        }
        a->v[val - VAL_OPT(0)].given++;
    }
    while (optind < argc) /* after "--" */
        argv[1 + a->n_operands++] = argv[optind++];
    if (help)
        return TL_CLI_HELP;
    if (quiet && verbose)
        return fail(msg, msg_len, "--quiet and --verbose contradict each other");
    a->verbosity = quiet ? -1 : verbose ? 1 : 0;
    if (cmd->max_operands >= 0 && a->n_operands > cmd->max_operands) {
        if (cmd->max_operands == 0)
            return fail(msg, msg_len, "unexpected argument '%s'", a->operands[0]);
        if (cmd->max_operands == 1)
            return fail(msg, msg_len, "one %s only ('%s' is extra)", cmd->operand,
                        a->operands[1]);
        return fail(msg, msg_len, "at most %d %s arguments ('%s' is extra)", cmd->max_operands,
                    cmd->operand, a->operands[cmd->max_operands]);
    }
    if (a->n_operands < cmd->min_operands)
        return fail(msg, msg_len, "missing %s", cmd->operand);
    return TL_CLI_GO;
}

int tl_cli_given(const tl_cli_args_t *a, int id) { return a->v[id].given > 0; }

const char *tl_cli_text(const tl_cli_args_t *a, int id) { return a->v[id].text; }

static void usage_hint(const tl_cli_cmd_t *cmd)
{
    fprintf(stderr, "(travlearn %s --help for usage)\n", cmd->name);
}

int tl_cli_start(const tl_cli_cmd_t *cmd, int argc, char **argv, tl_cli_args_t *a,
                 tl_cli_more_fn more)
{
    char msg[512];
    int rc = tl_cli_parse(cmd, argc, argv, a, msg, sizeof msg);
    if (rc == TL_CLI_HELP) {
        tl_cli_help(stdout, cmd, more);
    } else if (rc == TL_CLI_BAD && argc <= 1) {
        /* nothing given: what to type */
        fprintf(stderr, "travlearn %s: %s\n", cmd->name, msg);
        tl_cli_usage(stderr, cmd);
        usage_hint(cmd);
    } else if (rc == TL_CLI_BAD) {
        fprintf(stderr, "travlearn %s: %s\n", cmd->name, msg);
        usage_hint(cmd);
    }
    return rc;
}

void tl_cli_usage_error(const tl_cli_cmd_t *cmd, const char *fmt, ...)
{
    va_list ap;
    fprintf(stderr, "travlearn %s: ", cmd->name);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
    usage_hint(cmd);
}

/* ---- --help ---------------------------------------------------------------- */

void tl_cli_usage(FILE *fp, const tl_cli_cmd_t *cmd)
{
    const char *p = cmd->synopsis ? cmd->synopsis : "";
    int first = 1;
    size_t indent = strlen("usage: travlearn ") + strlen(cmd->name) + 1;
    for (;;) {
        const char *nl = strchr(p, '\n');
        int len = (int)(nl ? (size_t)(nl - p) : strlen(p));
        if (p[0] == ' ')
            fprintf(fp, "%*s%.*s\n", (int)indent, "", len - 1, p + 1);
        else
            fprintf(fp, "%s travlearn %s %.*s\n", first ? "usage:" : "      ", cmd->name, len, p);
        first = 0;
        if (!nl)
            break;
        p = nl + 1;
    }
}

/* Text with '\n' line breaks, each line after the first indented. */
static void indented(FILE *fp, const char *text, int indent)
{
    const char *p = text;
    for (;;) {
        const char *nl = strchr(p, '\n');
        int len = (int)(nl ? (size_t)(nl - p) : strlen(p));
        fprintf(fp, "%.*s\n", len, p);
        if (!nl)
            break;
        p = nl + 1;
        fprintf(fp, "%*s", indent, "");
    }
}

static void help_opt(FILE *fp, const tl_cli_opt_t *o, const char *help)
{
    char head[96];
    int n;
    if (o->short_name)
        n = snprintf(head, sizeof head, "  -%c, --%s%s%s", o->short_name, o->name,
                     o->arg ? " " : "", o->arg ? o->arg : "");
    else
        n = snprintf(head, sizeof head, "  --%s%s%s", o->name, o->arg ? " " : "",
                     o->arg ? o->arg : "");
    if (n < 0)
        return;
    if (n + 1 > HELP_COLUMN)
        fprintf(fp, "%s\n%*s", head, HELP_COLUMN, "");
    else
        fprintf(fp, "%-*s", HELP_COLUMN, head);
    if (o->dflt && !strchr(help, '\n')) {
        fprintf(fp, "%s (default %s)\n", help, o->dflt);
    } else {
        indented(fp, help, HELP_COLUMN);
        if (o->dflt)
            fprintf(fp, "%*s(default %s)\n", HELP_COLUMN, "", o->dflt);
    }
}

void tl_cli_help(FILE *fp, const tl_cli_cmd_t *cmd, tl_cli_more_fn more)
{
    size_t i;
    tl_cli_usage(fp, cmd);
    if (cmd->description)
        fprintf(fp, "\n%s\n", cmd->description);
    fprintf(fp, "\n");
    for (i = 0; i < cmd->n_opts; i++)
        help_opt(fp, &cmd->opts[i], cmd->opts[i].help);
    for (i = 0; i < tl_cli_n_common_opts; i++) {
        const tl_cli_opt_t *o = &tl_cli_common_opts[i];
        const char *h = o->help;
        if (i == COMMON_QUIET && cmd->quiet_help)
            h = cmd->quiet_help;
        if (i == COMMON_VERBOSE && cmd->verbose_help)
            h = cmd->verbose_help;
        help_opt(fp, o, h);
    }
    if (more) {
        fprintf(fp, "\n");
        more(fp);
    }
    if (cmd->exits)
        fprintf(fp, "\nexit: %s\n", cmd->exits);
}
