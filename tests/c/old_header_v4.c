/*
 * old_header_v4.c: a program built against the header of controller config version 3
 * (abi/strato-config-v4.h, the strato.h of libstrato before `hold` and `route` were added to
 * strato_controller_config), linked against this library. Its strato_controller_config is
 * shorter than this library's, so strato_controller_config_default refuses its sizeof and both
 * constructors refuse a config carrying it, with STRATO_STATUS_VERSION_MISMATCH and nothing
 * written: the program learns that it must be rebuilt, instead of the library reading a route
 * past the end of its struct. Its airship config (version 3 in both headers) still works.
 */
#include "abi/strato-config-v4.h"

#include <stdio.h>
#include <string.h>

#define VERSION_MISMATCH 10

static int failed = 0;

static void expect(int cond, const char *what) {
    if (!cond) {
        fprintf(stderr, "FAILED: %s\n", what);
        failed++;
    }
}

int main(void) {
    static strato_controller_storage storage;
    strato_controller_config cfg, before;
    strato_airship_config acfg;
    strato_config_error err, err_before;
    strato_controller *c = (strato_controller *)&err;
    strato_airship *a = NULL;
    strato_status s, si;

    printf("old_header_v4: library %s, controller config sizes %u (library) and %u (version-3 layout)\n",
           strato_version(), (unsigned)strato_controller_config_size(), (unsigned)sizeof cfg);
    expect(strato_controller_config_size() != sizeof cfg, "the version-3 controller config has another size");

    memset(&cfg, 0x5A, sizeof cfg);
    before = cfg;
    s = strato_controller_config_default(&cfg, sizeof cfg);
    expect((int)s == VERSION_MISMATCH, "the version-3 controller default is refused with VERSION_MISMATCH");
    expect(memcmp(&cfg, &before, sizeof cfg) == 0, "a refused default writes nothing");

    /* A version-3 controller config as that header's rule builds it (size first). */
    memset(&cfg, 0, sizeof cfg);
    cfg.size = (uint32_t)sizeof cfg;
    cfg.law = STRATO_LAW_BNFTSMC;
    cfg.reference_source = STRATO_REFERENCE_HELIX;
    memset(&err, 0x5A, sizeof err);
    err_before = err;
    s = strato_controller_new(&cfg, &c, &err);
    si = strato_controller_init(&storage, sizeof storage, &cfg, &c, &err);
    printf("old_header_v4: version-3 controller config -> new %d, init %d\n", (int)s, (int)si);
    expect((int)s == VERSION_MISMATCH && (int)si == VERSION_MISMATCH,
           "version-3 controller configs are refused with VERSION_MISMATCH");
    expect(c == (strato_controller *)&err && memcmp(&err, &err_before, sizeof err) == 0,
           "a refused config writes nothing");

    expect(strato_airship_config_size() == sizeof acfg, "the airship config is the same version");
    expect(strato_airship_config_default(&acfg, sizeof acfg) == STRATO_STATUS_OK &&
               strato_airship_new(&acfg, &a, NULL) == STRATO_STATUS_OK,
           "the version-3 airship config still works");
    strato_airship_free(a);
    return failed == 0 ? 0 : 1;
}
