/*
 * The one option parser (tools/common/cli.c): what every command's command
 * line accepts and how each mistake is named, on a table made for the test
 * and on the real tables.
 */
#define _GNU_SOURCE /* open_memstream */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tl_check.h"

#include "common/cli_tables.h"

enum { T_OUT, T_N, T_X, T_MODE, T_FLAG, T_NAME, T_N_OPTS };

static const tl_cli_opt_t t_opts[T_N_OPTS] = {
    [T_OUT] = {.name = "out", .short_name = 'o', .kind = TL_CLI_FILE, .arg = "FILE",
               .help = "where"},
    [T_N] = {.name = "count", .kind = TL_CLI_UINT, .arg = "N", .umin = 1, .umax = 64,
             .help = "how many", .dflt = "4"},
    [T_X] = {.name = "scale", .kind = TL_CLI_NUMBER, .arg = "S", .dmin = 0.0, .dmax = 1e6,
             .min_open = 1, .help = "units per metre"},
    [T_MODE] = {.name = "mode", .kind = TL_CLI_CHOICE, .arg = "a|b|c", .choices = "fast|slow|off",
                .help = "mode", .dflt = "slow"},
    [T_FLAG] = {.name = "check", .kind = TL_CLI_FLAG, .help = "a flag"},
    [T_NAME] = {.name = "coat", .kind = TL_CLI_TEXT, .arg = "C", .help = "text"},
};

static const tl_cli_cmd_t t_cmd = {
    .name = "tst", .summary = "a test", .synopsis = "LOG [--out FILE]\n --count N",
    .opts = t_opts, .n_opts = T_N_OPTS, .operand = "LOG", .min_operands = 1,
    .max_operands = 2, .exits = "0 ok"};

static char msg[512];

/* Parse a space-separated command line (after the command's name). */
static int parse(const char *line, tl_cli_args_t *a)
{
    static char buf[512];
    static char *argv[32];
    int argc = 0;
    char *p;
    snprintf(buf, sizeof buf, "%s", line);
    argv[argc++] = (char *)"tst";
    for (p = strtok(buf, " "); p != NULL && argc < 31; p = strtok(NULL, " "))
        argv[argc++] = p;
    argv[argc] = NULL;
    msg[0] = '\0';
    return tl_cli_parse(&t_cmd, argc, argv, a, msg, sizeof msg);
}

static void refused(const char *line, const char *says)
{
    tl_cli_args_t a;
    ck_assert_msg(parse(line, &a) == TL_CLI_BAD, "accepted: %s", line);
    ck_assert_msg(strstr(msg, says) != NULL, "'%s': message '%s' lacks '%s'", line, msg, says);
}

START_TEST(test_values)
{
    tl_cli_args_t a;
    /* defaults, parsed as given values would be */
    ck_assert_int_eq(parse("log", &a), TL_CLI_GO);
    ck_assert_int_eq(a.n_operands, 1);
    ck_assert_str_eq(a.operands[0], "log");
    ck_assert(!tl_cli_given(&a, T_N));
    ck_assert(a.v[T_N].u == 4u);
    ck_assert_str_eq(tl_cli_text(&a, T_N), "4");
    ck_assert_uint_eq(a.v[T_MODE].choice, 1);
    ck_assert_ptr_null(tl_cli_text(&a, T_OUT));
    ck_assert_int_eq(a.verbosity, 0);
    /* --opt value, --opt=value, -o value, -ovalue; operands anywhere */
    ck_assert_int_eq(parse("--out a.mcap log --count=7 --scale 2.5 --mode off --check b", &a),
                     TL_CLI_GO);
    ck_assert_str_eq(tl_cli_text(&a, T_OUT), "a.mcap");
    ck_assert(a.v[T_N].u == 7u && tl_cli_given(&a, T_N));
    ck_assert(a.v[T_X].d == 2.5);
    ck_assert_uint_eq(a.v[T_MODE].choice, 2);
    ck_assert(tl_cli_given(&a, T_FLAG));
    ck_assert_int_eq(a.n_operands, 2);
    ck_assert_str_eq(a.operands[0], "log");
    ck_assert_str_eq(a.operands[1], "b");
    ck_assert_int_eq(parse("-o x.csv log", &a), TL_CLI_GO);
    ck_assert_str_eq(tl_cli_text(&a, T_OUT), "x.csv");
    ck_assert_int_eq(parse("-oy.csv log", &a), TL_CLI_GO);
    ck_assert_str_eq(tl_cli_text(&a, T_OUT), "y.csv");
    /* the last of a repeated option wins; a unique prefix is the option */
    ck_assert_int_eq(parse("log --count 2 --count 3 --sc 9", &a), TL_CLI_GO);
    ck_assert(a.v[T_N].u == 3u && a.v[T_N].given == 2);
    ck_assert(a.v[T_X].d == 9.0);
    /* -- ends the options: an operand may start with '-' */
    ck_assert_int_eq(parse("--check -- --out", &a), TL_CLI_GO);
    ck_assert_int_eq(a.n_operands, 1);
    ck_assert_str_eq(a.operands[0], "--out");
    ck_assert_int_eq(parse("log -", &a), TL_CLI_GO);
    ck_assert_str_eq(a.operands[1], "-");
    /* the common options */
    ck_assert_int_eq(parse("log -q", &a), TL_CLI_GO);
    ck_assert_int_eq(a.verbosity, -1);
    ck_assert_int_eq(parse("log --verbose", &a), TL_CLI_GO);
    ck_assert_int_eq(a.verbosity, 1);
    ck_assert_int_eq(parse("--help", &a), TL_CLI_HELP);
    ck_assert_int_eq(parse("--count=0 -h", &a), TL_CLI_BAD); /* bad values first */
    ck_assert_int_eq(parse("-h --count 2", &a), TL_CLI_HELP);
    /* a number may be negative where the bounds allow: the value is the next word */
    ck_assert_int_eq(parse("log --scale 1e6", &a), TL_CLI_GO);
}
END_TEST

START_TEST(test_refusals)
{
    refused("log --colour red", "unknown option '--colour'");
    refused("log --colour=red", "unknown option '--colour'");
    refused("log -x", "unknown option '-x'");
    refused("log --co 3", "ambiguous option '--co' (--count, --coat)");
    refused("log --count", "--count needs a value");
    refused("log --count=", "--count needs a value");
    refused("log --out --check", "--out needs a value (got the option '--check')");
    refused("log --check=yes", "--check takes no value");
    refused("log --count 0", "bad --count '0': expected a whole number 1..64");
    refused("log --count 65", "bad --count '65'");
    refused("log --count -1", "bad --count '-1'");
    refused("log --count 3x", "bad --count '3x'");
    refused("log --count 99999999999999999999999", "bad --count");
    refused("log --scale -5", "--scale -5 is out of range: expected more than 0 and at most "
                              "1000000");
    refused("log --scale 0", "--scale 0 is out of range");
    refused("log --scale 1e308", "--scale 1e308 is out of range");
    refused("log --scale nan", "bad --scale 'nan': expected a number");
    refused("log --scale 2m", "bad --scale '2m'");
    refused("log --mode quick", "--mode takes fast, slow or off, not 'quick'");
    refused("log -q -v", "--quiet and --verbose contradict each other");
    refused("", "missing LOG");
    refused("a b c", "at most 2 LOG arguments ('c' is extra)");
}
END_TEST

/* Every option of every real command is accepted with a valid value, and
 * its --help names it. */
START_TEST(test_real_tables)
{
    size_t c, i;
    for (c = 0; c < tl_cli_n_commands; c++) {
        const tl_cli_cmd_t *cmd = tl_cli_commands[c];
        char *text = NULL;
        size_t len = 0;
        FILE *fp = open_memstream(&text, &len);
        ck_assert_ptr_nonnull(fp);
        tl_cli_help(fp, cmd, NULL);
        fclose(fp);
        ck_assert_msg(strstr(text, "usage: travlearn ") == text, "%s: %s", cmd->name, text);
        ck_assert(cmd->n_opts <= TL_CLI_MAX_OPTS);
        for (i = 0; i < cmd->n_opts + tl_cli_n_common_opts; i++) {
            const tl_cli_opt_t *o =
                i < cmd->n_opts ? &cmd->opts[i] : &tl_cli_common_opts[i - cmd->n_opts];
            char want[80], value[64], *argv[8];
            tl_cli_args_t a;
            int argc = 0, k;
            ck_assert_ptr_nonnull(o->name);
            ck_assert_ptr_nonnull(o->help);
            snprintf(want, sizeof want, "--%s", o->name);
            ck_assert_msg(strstr(text, want) != NULL, "%s --help lacks %s", cmd->name, want);
            if (i >= cmd->n_opts)
                continue;
            ck_assert_msg((o->kind == TL_CLI_FLAG) == (o->arg == NULL),
                          "%s --%s: a value name exactly when it takes a value", cmd->name,
                          o->name);
            switch (o->kind) {
            case TL_CLI_UINT: snprintf(value, sizeof value, "%llu", (unsigned long long)o->umax); break;
            case TL_CLI_NUMBER: snprintf(value, sizeof value, "%.17g", o->dmax); break;
            case TL_CLI_CHOICE: {
                size_t n = strcspn(o->choices, "|");
                memcpy(value, o->choices, n);
                value[n] = '\0';
                break;
            }
            default: snprintf(value, sizeof value, "x"); break;
            }
            argv[argc++] = (char *)cmd->name;
            argv[argc++] = want;
            if (o->kind != TL_CLI_FLAG)
                argv[argc++] = value;
            for (k = 0; k < cmd->min_operands; k++)
                argv[argc++] = (char *)"operand";
            argv[argc] = NULL;
            ck_assert_msg(tl_cli_parse(cmd, argc, argv, &a, msg, sizeof msg) == TL_CLI_GO,
                          "%s --%s %s: %s", cmd->name, o->name, value, msg);
            ck_assert_msg(tl_cli_given(&a, (int)i), "%s --%s not seen", cmd->name, o->name);
            /* names are unique within a command */
            for (k = 0; k < (int)i; k++)
                ck_assert_msg(strcmp(cmd->opts[k].name, o->name) != 0, "%s: --%s twice",
                              cmd->name, o->name);
        }
        ck_assert_ptr_eq(tl_cli_find(cmd->name), cmd);
        free(text);
    }
    ck_assert_ptr_null(tl_cli_find("nosuch"));
}
END_TEST

/* Commands call each other (demo runs sim and eval): every parse starts
 * afresh. */
START_TEST(test_reentrant)
{
    tl_cli_args_t a;
    ck_assert_int_eq(parse("log --count", &a), TL_CLI_BAD); /* stops mid-way */
    ck_assert_int_eq(parse("log2 --count 5", &a), TL_CLI_GO);
    ck_assert(a.v[T_N].u == 5u);
    ck_assert_str_eq(a.operands[0], "log2");
    ck_assert_int_eq(parse("-o", &a), TL_CLI_BAD);
    ck_assert_int_eq(parse("log3", &a), TL_CLI_GO);
    ck_assert(!tl_cli_given(&a, T_OUT));
}
END_TEST

TL_SUITE("cli", test_values, test_refusals, test_real_tables, test_reentrant)
