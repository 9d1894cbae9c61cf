/*
 * old_header_v3.c: a program built against the header of the version-2 airship config
 * (abi/strato-config-v3.h, the strato.h of libstrato with controller config version 3, before
 * the airship's `atmosphere` and `wind` were added), linked against this library. Its
 * strato_airship_config is shorter than this library's, so strato_airship_config_default
 * refuses its sizeof and both constructors refuse a config carrying it, all with
 * STRATO_STATUS_VERSION_MISMATCH and nothing written: the program learns that it must be
 * rebuilt, instead of the library reading a wind field past the end of its struct. Its
 * controller config is whatever the two headers say: the same size is accepted, another refused
 * the same way.
 */
#include "abi/strato-config-v3.h"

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
    static strato_airship_storage storage;
    strato_airship_config acfg, before;
    strato_controller_config cfg;
    strato_config_error err, err_before;
    strato_airship *a = (strato_airship *)&err;
    strato_controller *c = NULL;
    strato_status s, si, sc;

    printf("old_header_v3: library %s, airship config sizes %u (library) and %u (version-3 header)\n", strato_version(),
           (unsigned)strato_airship_config_size(), (unsigned)sizeof acfg);
    expect(strato_airship_config_size() != sizeof acfg, "the version-3 airship config has another size");

    memset(&acfg, 0x5A, sizeof acfg);
    before = acfg;
    s = strato_airship_config_default(&acfg, sizeof acfg);
    printf("old_header_v3: strato_airship_config_default(sizeof v2 layout) -> %d (%s)\n", (int)s,
           strato_status_message(s));
    expect((int)s == VERSION_MISMATCH, "the version-2 airship default is refused with VERSION_MISMATCH");
    expect(memcmp(&acfg, &before, sizeof acfg) == 0, "a refused default writes nothing");

    /* A version-2 airship config as that header's rule builds it (size first, then the fields). */
    memset(&acfg, 0, sizeof acfg);
    acfg.size = (uint32_t)sizeof acfg;
    acfg.disturbance = STRATO_DISTURBANCE_PAPER;
    acfg.disturbance_scale = 1.0;
    acfg.disturbance_frequency_scale = 1.0;
    acfg.max_step = 1e-3;
    strato_model_preset("strato80", &acfg.params);
    memset(&err, 0x5A, sizeof err);
    err_before = err;
    s = strato_airship_new(&acfg, &a, &err);
    si = strato_airship_init(&storage, sizeof storage, &acfg, &a, &err);
    printf("old_header_v3: version-2 airship config -> new %d, init %d\n", (int)s, (int)si);
    expect((int)s == VERSION_MISMATCH && (int)si == VERSION_MISMATCH,
           "version-2 airship configs are refused with VERSION_MISMATCH");
    expect(a == (strato_airship *)&err && memcmp(&err, &err_before, sizeof err) == 0, "a refused config writes nothing");

    sc = strato_controller_config_default(&cfg, sizeof cfg);
    if (strato_controller_config_size() == sizeof cfg) {
        expect(sc == STRATO_STATUS_OK && strato_controller_new(&cfg, &c, NULL) == STRATO_STATUS_OK,
               "a controller config of the same size still works");
    } else {
        expect((int)sc == VERSION_MISMATCH, "a controller config of another size is refused");
    }
    printf("old_header_v3: controller config (%u bytes here, %u in the library) -> %d\n", (unsigned)sizeof cfg,
           (unsigned)strato_controller_config_size(), (int)sc);
    strato_controller_free(c);
    return failed == 0 ? 0 : 1;
}
