/* travlearn: one command, many subcommands (see commands.h). */
#include <stdio.h>
#include <string.h>

#include "commands.h"
#include "travlearn/core.h"

typedef struct {
    const char *name;
    const char *help;           /* one line */
    int (*fn)(int argc, char **argv);
} tl_command_t;

/* One line per subcommand, in the order `travlearn help` lists them. */
static const tl_command_t commands[] = {
    {"demo", "simulate a run, replay it, print what was learned and evaluate it", tl_cmd_demo},
    {"replay", "feed a log through a fresh core; print, verify or write its outputs", tl_cmd_replay},
    {"info", "describe a log: frames, time span, channels, capacities, config", tl_cmd_info},
    {"sim", "simulate a LAGR-like scenario into a log (and ground truth)", tl_cmd_sim},
    {"bench", "time tl_step on synthetic frames with a full model table", tl_cmd_bench},
    {"label", "label ground-truth points of a log by hand, in a window", tl_cmd_label},
    {"eval", "score a log's classification against ground truth (the paper's tables)", tl_cmd_eval},
    {"import", "turn a folder of colour + depth images or a ROS 2 bag into a log", tl_cmd_import},
};

#define N_COMMANDS (sizeof commands / sizeof commands[0])

static void usage(FILE *out)
{
    size_t i;
    fprintf(out,
            "travlearn %s: terrain traversability learning (Shneier et al., NIST)\n"
            "\n"
            "usage: travlearn COMMAND [ARGS...]\n"
            "       travlearn help [COMMAND]\n"
            "\n"
            "commands:\n",
            TL_VERSION_STRING);
    for (i = 0; i < N_COMMANDS; i++)
        fprintf(out, "  %-10s %s\n", commands[i].name, commands[i].help);
    fprintf(out, "  %-10s %s\n", "help", "this list, or COMMAND's usage");
    fprintf(out, "\n'travlearn COMMAND --help' describes a command.\n");
}

static const tl_command_t *find(const char *name)
{
    size_t i;
    for (i = 0; i < N_COMMANDS; i++)
        if (strcmp(commands[i].name, name) == 0)
            return &commands[i];
    return NULL;
}

int main(int argc, char **argv)
{
    const tl_command_t *c;
    if (argc < 2) {
        usage(stderr);
        return TL_EXIT_USAGE;
    }
    if (strcmp(argv[1], "help") == 0 || strcmp(argv[1], "--help") == 0 ||
        strcmp(argv[1], "-h") == 0) {
        if (argc > 2) {
            char help[] = "--help";
            char *sub[3];
            c = find(argv[2]);
            if (!c) {
                fprintf(stderr, "travlearn: unknown command '%s'\n\n", argv[2]);
                usage(stderr);
                return TL_EXIT_USAGE;
            }
            sub[0] = argv[2];
            sub[1] = help;
            sub[2] = NULL;
            return c->fn(2, sub);
        }
        usage(stdout);
        return TL_EXIT_OK;
    }
    if (strcmp(argv[1], "--version") == 0 || strcmp(argv[1], "version") == 0) {
        printf("travlearn %s\n", TL_VERSION_STRING);
        return TL_EXIT_OK;
    }
    c = find(argv[1]);
    if (!c) {
        fprintf(stderr, "travlearn: unknown command '%s'\n\n", argv[1]);
        usage(stderr);
        return TL_EXIT_USAGE;
    }
    return c->fn(argc - 1, argv + 1);
}
