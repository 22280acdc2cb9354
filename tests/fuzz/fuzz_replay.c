/*
 * fuzz_replay - runs the fuzz_rx harness without libFuzzer (any compiler): every file given
 * (directories are walked one level), then --random N pseudo-random inputs with a fixed seed
 * (--save PATH before it keeps each random input in PATH while it runs: a reproducer), biased
 * toward the records fuzz_rx.c reads deepest: its identifiers, actions and XCP commands.
 * The ctest `fuzz_rx_replay` runs tests/fuzz/corpus/ and 3000 random inputs this way.
 */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static uint8_t buf[1 << 16];

static int run_file(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        perror(path);
        return 1;
    }
    size_t n = fread(buf, 1, sizeof buf, f);
    fclose(f);
    LLVMFuzzerTestOneInput(buf, n);
    return 0;
}

/* --save PATH: every random input is written there before it runs, so the one that aborts
 * stays behind as a reproducer (for fuzz_rx or this program) */
static const char *save_path = NULL;

static void save(const uint8_t *data, size_t len)
{
    if (save_path == NULL) {
        return;
    }
    FILE *f = fopen(save_path, "wb");
    if (f != NULL) {
        (void)fwrite(data, 1, len, f);
        fclose(f);
    }
}

int main(int argc, char **argv)
{
    unsigned files = 0;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--save") == 0 && i + 1 < argc) {
            save_path = argv[++i];
            continue;
        }
        if (strcmp(argv[i], "--random") == 0 && i + 1 < argc) {
            unsigned long n = strtoul(argv[++i], NULL, 10);
            uint32_t r = 0x12345678u;
            for (unsigned long k = 0; k < n; k++) {
                size_t len = 1 + 12 * (k % 60);
                for (size_t j = 0; j < len; j++) {
                    r ^= r << 13;
                    r ^= r >> 17;
                    r ^= r << 5;
                    buf[j] = (uint8_t)r;
                    /* bias toward our ids, DLC 8, good CRCs, actions and XCP commands so the
                     * deep paths run */
                    if (j % 12 == 1 && (r & 0x100u)) {
                        buf[j] &= 0xFCu | (uint8_t)((r >> 9) & 1u);
                    } else if (j % 12 == 1 && (r & 0x3000u) == 0x3000u) {
                        buf[j] = 0x1Eu; /* an action record (fuzz_rx.c) */
                    } else if (j % 12 == 1 && (r & 0x3000u) == 0x1000u) {
                        /* an XCP record, with [0] bit 3 a command (addresses mapped or not) */
                        buf[j] = (uint8_t)(0x0Cu | (r & 0x10u));
                    }
                    if (j % 12 == 3 && (r & 0x200u)) {
                        buf[j] = 8;
                    }
                    if (j % 12 == 0 && (r & 0x400u)) {
                        buf[j] = (uint8_t)((buf[j] & 0xF0u) | 0x08u);
                    }
                }
                save(buf, len);
                LLVMFuzzerTestOneInput(buf, len);
            }
            printf("fuzz_replay: %lu random inputs\n", n);
            continue;
        }
        struct stat st;
        if (stat(argv[i], &st) != 0) {
            perror(argv[i]);
            return 1;
        }
        if (S_ISDIR(st.st_mode)) {
            DIR *d = opendir(argv[i]);
            struct dirent *e;
            while (d != NULL && (e = readdir(d)) != NULL) {
                if (e->d_name[0] == '.') {
                    continue;
                }
                char path[4096];
                snprintf(path, sizeof path, "%s/%s", argv[i], e->d_name);
                if (run_file(path) != 0) {
                    return 1;
                }
                files++;
            }
            if (d != NULL) {
                closedir(d);
            }
        } else {
            if (run_file(argv[i]) != 0) {
                return 1;
            }
            files++;
        }
    }
    printf("fuzz_replay: %u files\n", files);
    return 0;
}
