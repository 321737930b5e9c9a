/*
 * Counts the guest instructions a qemu-user run executed, per function,
 * from its log (`qemu-<arch> -d in_asm,exec,nochain -D /dev/stdout`): every
 * translated block is listed once ("IN: <function>", one line per
 * instruction) and every execution of it once ("Trace ...
 * [flags/<pc>/...] <function>"); nochain makes qemu log each execution.
 *   insn_count < LOG        prints "<count> <function>" lines, largest first
 * Used by scripts/aarch64_instructions.sh; a helper, not part of travlearn.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define TABLE (1u << 20) /* open addressing on block start pc */
#define NAMES 65536

typedef struct {
    unsigned long long pc;
    unsigned n;
    int used;
} block_t;

typedef struct {
    char name[96];
    unsigned long long count;
} func_t;

static block_t blocks[TABLE];
static func_t funcs[NAMES];
static int n_funcs;

static block_t *block_at(unsigned long long pc)
{
    unsigned long long h = (pc * 0x9E3779B97F4A7C15ull) >> 44;
    unsigned i = (unsigned)h & (TABLE - 1u);
    while (blocks[i].used && blocks[i].pc != pc) {
        i = (i + 1u) & (TABLE - 1u);
    }
    return &blocks[i];
}

static func_t *func_named(const char *name)
{
    int i;
    for (i = 0; i < n_funcs; i++) {
        if (strcmp(funcs[i].name, name) == 0) {
            return &funcs[i];
        }
    }
    if (n_funcs == NAMES) {
        return &funcs[NAMES - 1];
    }
    snprintf(funcs[n_funcs].name, sizeof funcs[0].name, "%s", name);
    return &funcs[n_funcs++];
}

static int by_count(const void *a, const void *b)
{
    const func_t *x = a, *y = b;
    return x->count < y->count ? 1 : (x->count > y->count ? -1 : 0);
}

int main(void)
{
    static char line[4096];
    block_t *cur = NULL;
    int i;
    /* the last function name seen, so that repeated names are looked up once */
    func_t *last = NULL;
    char last_name[96] = "";
    while (fgets(line, sizeof line, stdin) != NULL) {
        if (strncmp(line, "IN:", 3) == 0) {
            cur = NULL; /* the block's first instruction line gives its pc */
            continue;
        }
        if (line[0] == '0' && line[1] == 'x' && strstr(line, ":  ") != NULL) {
            unsigned long long pc = strtoull(line, NULL, 16);
            if (cur == NULL) {
                cur = block_at(pc);
                cur->pc = pc;
                cur->used = 1;
                cur->n = 0;
            }
            cur->n++;
            continue;
        }
        if (strncmp(line, "Trace ", 6) == 0) {
            char *p = strchr(line, '['), *q, *name;
            unsigned long long pc;
            block_t *b;
            cur = NULL;
            if (p == NULL || (p = strchr(p, '/')) == NULL) {
                continue;
            }
            pc = strtoull(p + 1, &q, 16);
            b = block_at(pc);
            if (!b->used) {
                continue;
            }
            name = strchr(q, ']');
            name = name ? name + 1 : q;
            while (*name == ' ') {
                name++;
            }
            name[strcspn(name, " \n")] = '\0';
            if (*name == '\0') {
                name = "?";
            }
            if (last == NULL || strcmp(last_name, name) != 0) {
                last = func_named(name);
                snprintf(last_name, sizeof last_name, "%s", name);
            }
            last->count += b->n;
            continue;
        }
        cur = NULL;
    }
    qsort(funcs, (size_t)n_funcs, sizeof funcs[0], by_count);
    for (i = 0; i < n_funcs; i++) {
        printf("%llu %s\n", funcs[i].count, funcs[i].name);
    }
    return 0;
}
