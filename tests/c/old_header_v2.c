/*
 * old_header_v2.c: a program built against the header of the version-2 controller config
 * (abi/strato-config-v2.h, the strato.h of libstrato before measurement_noise, disturbance_rate
 * and error_source were added), linked against this library. Its strato_controller_config is
 * shorter than this library's, so strato_controller_config_default refuses its sizeof and the
 * constructors refuse a config carrying it, all with STRATO_STATUS_VERSION_MISMATCH and nothing
 * written: the program learns that it must be rebuilt, instead of the library reading the new
 * fields past the end of its struct. Its airship config is whatever the two headers say: the
 * same size is accepted (the airship layout did not change with controller version 3), another
 * refused the same way.
 * (strato_metrics also grew, by rms_pos and rms_att, so such a program must not call
 * strato_metrics_finish: that is the version rule of strato_version(), not checked here.)
 */
#include "abi/strato-config-v2.h"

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
    strato_status s, si, sa;

    printf("old_header_v2: library %s, config sizes %u (library) and %u (version-2 header)\n", strato_version(),
           (unsigned)strato_controller_config_size(), (unsigned)sizeof cfg);
    expect(strato_controller_config_size() != sizeof cfg, "the version-3 config has another size");

    memset(&cfg, 0x5A, sizeof cfg);
    before = cfg;
    s = strato_controller_config_default(&cfg, sizeof cfg);
    printf("old_header_v2: strato_controller_config_default(sizeof v2) -> %d (%s)\n", (int)s, strato_status_message(s));
    expect((int)s == VERSION_MISMATCH, "the version-2 default is refused with VERSION_MISMATCH");
    expect(memcmp(&cfg, &before, sizeof cfg) == 0, "a refused default writes nothing");

    /* A version-2 config as that header's rule builds it (size first, then the fields). */
    memset(&cfg, 0, sizeof cfg);
    cfg.size = (uint32_t)sizeof cfg;
    cfg.law = STRATO_LAW_BNFTSMC;
    cfg.observer = STRATO_OBSERVER_DISCRETE;
    cfg.sample_time = 0.01;
    cfg.max_step = 1e-3;
    memset(&err, 0x5A, sizeof err);
    err_before = err;
    s = strato_controller_new(&cfg, &c, &err);
    si = strato_controller_init(&storage, sizeof storage, &cfg, &c, &err);
    printf("old_header_v2: version-2 controller config -> new %d, init %d\n", (int)s, (int)si);
    expect((int)s == VERSION_MISMATCH && (int)si == VERSION_MISMATCH, "version-2 configs are refused with VERSION_MISMATCH");
    expect(c == (strato_controller *)&err && memcmp(&err, &err_before, sizeof err) == 0, "a refused config writes nothing");

    sa = strato_airship_config_default(&acfg, sizeof acfg);
    if (strato_airship_config_size() == sizeof acfg) {
        expect(sa == STRATO_STATUS_OK && strato_airship_new(&acfg, &a, NULL) == STRATO_STATUS_OK,
               "an airship config of the same size still works");
    } else {
        expect((int)sa == VERSION_MISMATCH, "an airship config of another size is refused");
    }
    printf("old_header_v2: airship config (%u bytes here, %u in the library) -> %d\n", (unsigned)sizeof acfg,
           (unsigned)strato_airship_config_size(), (int)sa);
    strato_airship_free(a);
    return failed == 0 ? 0 : 1;
}
