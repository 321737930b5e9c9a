/*
 * Regression runner for a fuzz target, for ordinary CI without libFuzzer:
 * feeds every file named on the command line (or in the directories named)
 * to LLVMFuzzerTestOneInput, then as many deterministic pseudo-random
 * inputs as TL_FUZZ_RANDOM says (default 200).
 */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static int tl_run_file(const char *path)
{
    FILE *f = fopen(path, "rb");
    uint8_t *buf;
    long n;
    if (f == NULL) {
        fprintf(stderr, "fuzz: cannot open %s\n", path);
        return 1;
    }
    fseek(f, 0, SEEK_END);
    n = ftell(f);
    fseek(f, 0, SEEK_SET);
    buf = malloc(n > 0 ? (size_t)n : 1u);
    if (buf == NULL || (n > 0 && fread(buf, 1, (size_t)n, f) != (size_t)n)) {
        fprintf(stderr, "fuzz: cannot read %s\n", path);
        fclose(f);
        free(buf);
        return 1;
    }
    fclose(f);
    LLVMFuzzerTestOneInput(buf, (size_t)n);
    free(buf);
    return 0;
}

static int tl_run_path(const char *path, unsigned *count)
{
    struct stat sb;
    if (stat(path, &sb) != 0) {
        fprintf(stderr, "fuzz: no such file or directory: %s\n", path);
        return 1;
    }
    if (S_ISDIR(sb.st_mode)) {
        DIR *d = opendir(path);
        struct dirent *e;
        int err = 0;
        if (d == NULL) {
            return 1;
        }
        while ((e = readdir(d)) != NULL) {
            char full[4096];
            if (e->d_name[0] == '.') {
                continue;
            }
            snprintf(full, sizeof(full), "%s/%s", path, e->d_name);
            err |= tl_run_file(full);
            (*count)++;
        }
        closedir(d);
        return err;
    }
    (*count)++;
    return tl_run_file(path);
}

int main(int argc, char **argv)
{
    unsigned files = 0, randoms = 200, i;
    const char *env = getenv("TL_FUZZ_RANDOM");
    uint64_t s = 0x243F6A8885A308D3ull;
    int err = 0;
    for (i = 1; i < (unsigned)argc; i++) {
        err |= tl_run_path(argv[i], &files);
    }
    if (env != NULL) {
        randoms = (unsigned)strtoul(env, NULL, 10);
    }
    for (i = 0; i < randoms; i++) {
        uint8_t buf[4096];
        size_t n = (size_t)(i * 37u % sizeof(buf)), j;
        for (j = 0; j < n; j++) {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            buf[j] = (uint8_t)s;
        }
        LLVMFuzzerTestOneInput(buf, n);
    }
    printf("fuzz regression: %u corpus inputs and %u random inputs ran without a finding\n", files,
           randoms);
    return err;
}
