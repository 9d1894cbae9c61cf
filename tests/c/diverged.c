/*
 * diverged.c: at 5 Hz (sample_time 0.2 s, every other setting the default) BNFTSMC cannot hold
 * the airship of the paper's scenario: the roll mode is not held between samples
 * (docs/control.md). The C loop must end with STRATO_STATUS_DIVERGED from the library, with
 * strato_controller_last_error naming the quantity and channel, and no NaN may ever have been
 * written to u. Prints "diverged at t = T s (sample K): MESSAGE" for run.sh to compare with the
 * native run, then "diverged: N passed, M failed".
 */
#include "strato.h"
#include "check.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

int main(void) {
    const double dt = 0.2;
    strato_controller_config cfg;
    strato_airship_config acfg;
    strato_controller *c = NULL;
    strato_airship *a = NULL;
    double y[6], u[6], t = 0.0;
    strato_status s = STRATO_STATUS_OK;
    char why[256] = "", again[256] = "";
    long k, nan_outputs = 0;
    int i, by_controller = 0;

    CHECK(strato_controller_config_default(&cfg, sizeof cfg) == STRATO_STATUS_OK, "controller defaults");
    CHECK(cfg.law == STRATO_LAW_BNFTSMC && cfg.observer == STRATO_OBSERVER_DISCRETE, "defaults: BNFTSMC, discrete");
    cfg.sample_time = dt;
    CHECK(strato_controller_new(&cfg, &c, NULL) == STRATO_STATUS_OK, "controller built");
    CHECK(strato_airship_config_default(&acfg, sizeof acfg) == STRATO_STATUS_OK, "airship defaults");
    CHECK(strato_airship_new(&acfg, &a, NULL) == STRATO_STATUS_OK, "airship built");
    if (c == NULL || a == NULL) return 1;

    for (k = 0; k < 1000; k++) { /* 200 s */
        strato_airship_x1(a, y);
        for (i = 0; i < 6; i++) u[i] = 12345.0;
        s = strato_controller_step(c, t, y, u);
        if (s != STRATO_STATUS_OK) {
            strato_controller_last_error(c, why, sizeof why);
            for (i = 0; i < 6; i++) CHECK(u[i] == 12345.0, "a refused step writes no u");
            by_controller = 1;
            break;
        }
        for (i = 0; i < 6; i++) nan_outputs += !isfinite(u[i]);
        s = strato_airship_step(a, t, u, dt);
        if (s != STRATO_STATUS_OK) {
            strato_airship_last_error(a, why, sizeof why);
            break;
        }
        t += dt;
    }
    printf("diverged at t = %.3f s (sample %ld): %s\n", t, k, why);
    CHECK(k < 1000, "the 5 Hz run ends before 200 s");
    CHECK(s == STRATO_STATUS_DIVERGED, "the run ends with STRATO_STATUS_DIVERGED");
    CHECK(nan_outputs == 0, "no NaN ever written to u");
    CHECK(strncmp(why, "diverged: ", 10) == 0, "last_error says diverged");
    CHECK(strchr(why, '[') != NULL && strchr(why, '(') != NULL, "last_error names the channel and its axis");
    CHECK(strstr(strato_status_message(s), "diverged") != NULL, "status message says diverged");
    /* Refused atomically: the same call is refused again with the same reason. */
    strato_airship_x1(a, y);
    if (by_controller) {
        CHECK(strato_controller_step(c, t, y, u) == s, "the same sample is refused again");
        strato_controller_last_error(c, again, sizeof again);
    } else {
        CHECK(strato_airship_step(a, t, u, dt) == s, "the same plant step is refused again");
        strato_airship_last_error(a, again, sizeof again);
    }
    CHECK(strcmp(why, again) == 0, "with the same message");

    strato_airship_free(a);
    strato_controller_free(c);
    printf("diverged: %d passed, %d failed\n", passed, failed);
    return failed == 0 ? 0 : 1;
}
