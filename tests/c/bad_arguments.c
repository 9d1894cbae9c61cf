/*
 * bad_arguments.c: every kind of bad call a C program can make (NULL everywhere, non-finite
 * measurements, an invalid gain or observer setting, a bad declared noise or disturbance rate,
 * a bad freshness mask, a singular attitude, a diverging measurement, bad step sizes and
 * intervals, bad codes, a config of another version, bad caller storage, a bad observer-gains
 * request or RMS start, a non-finite wind or a bad wind table) must return
 * its own status with a message, never crash, write no output, and leave the handle exactly as
 * it was. Prints one line per failed check and "N passed, M failed" at the end.
 */
#include "strato.h"
#include "check.h"

#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

/* The status, and a message that says something specific about it. */
#define EXPECT(call, status)                                                               \
    do {                                                                                   \
        strato_status got_ = (call);                                                       \
        const char *msg_ = strato_status_message(got_);                                    \
        CHECK(got_ == (status), #call " returns " #status);                                \
        CHECK(msg_ != NULL && strlen(msg_) >= 2 && strcmp(msg_, "unknown status") != 0,    \
              #call " has a message");                                                     \
    } while (0)

/* f(handle, out) refuses a NULL in either place. */
#define EXPECT_NULLS(f, handle, out)                          \
    do {                                                      \
        EXPECT(f(NULL, out), STRATO_STATUS_NULL_ARGUMENT);    \
        EXPECT(f(handle, NULL), STRATO_STATUS_NULL_ARGUMENT); \
    } while (0)

/* f(handle, scalars..., in, out) refuses a NULL in each pointer place. */
#define EXPECT_NULL_EACH(f, handle, in, out, ...)                               \
    do {                                                                        \
        EXPECT(f(NULL, __VA_ARGS__, in, out), STRATO_STATUS_NULL_ARGUMENT);     \
        EXPECT(f(handle, __VA_ARGS__, NULL, out), STRATO_STATUS_NULL_ARGUMENT); \
        EXPECT(f(handle, __VA_ARGS__, in, NULL), STRATO_STATUS_NULL_ARGUMENT);  \
    } while (0)

static const double Y0[6] = {-40.0, 460.0, -19960.0, 0.0, 0.0, 0.0};

/* Everything a controller exposes, to compare before and after a refused call. */
typedef struct {
    double v[7][6];
} snapshot;

static snapshot take(const strato_controller *c) {
    snapshot s;
    memset(&s, 0, sizeof s);
    strato_controller_x1_hat(c, s.v[0]);
    strato_controller_x2_hat(c, s.v[1]);
    strato_controller_d_hat(c, s.v[2]);
    strato_controller_e1(c, s.v[3]);
    strato_controller_s(c, s.v[4]);
    strato_controller_u_raw(c, s.v[5]);
    strato_controller_u(c, s.v[6]);
    return s;
}

static strato_controller *make_controller(int reference_source) {
    strato_controller_config cfg;
    strato_controller *c = NULL;
    strato_controller_config_default(&cfg, sizeof cfg);
    cfg.reference_source = reference_source;
    if (strato_controller_new(&cfg, &c, NULL) != STRATO_STATUS_OK) return NULL;
    return c;
}

static void null_arguments(void) {
    strato_controller_config cfg;
    strato_airship_config acfg;
    strato_controller *c = make_controller(STRATO_REFERENCE_HELIX);
    strato_controller *c_ext = make_controller(STRATO_REFERENCE_EXTERNAL);
    strato_airship *a = NULL;
    strato_metrics_accumulator *m = NULL;
    strato_metrics metrics;
    strato_model_params params;
    double v[6] = {0}, x;
    char buf[64];

    strato_controller_config_default(&cfg, sizeof cfg);
    strato_airship_config_default(&acfg, sizeof acfg);
    CHECK(c != NULL && c_ext != NULL, "controllers built");
    CHECK(strato_airship_new(&acfg, &a, NULL) == STRATO_STATUS_OK, "airship built");
    CHECK(strato_metrics_new(1e-3, &m) == STRATO_STATUS_OK, "accumulator built");

    EXPECT(strato_controller_config_default(NULL, sizeof cfg), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_controller_new(NULL, &c, NULL), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_controller_new(&cfg, NULL, NULL), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_controller_reset(NULL), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT_NULL_EACH(strato_controller_step, c, Y0, v, 0.0);
    EXPECT_NULL_EACH(strato_controller_step_at, c, Y0, v, 0.0, 1e-2);
    EXPECT_NULL_EACH(strato_controller_tracking_error, c, Y0, v, 0.0);
    EXPECT(strato_controller_set_reference(NULL, v, v, v), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_controller_set_reference(c_ext, NULL, v, v), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_controller_set_reference(c_ext, v, NULL, v), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_controller_set_reference(c_ext, v, v, NULL), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT_NULLS(strato_controller_x1_hat, c, v);
    EXPECT_NULLS(strato_controller_x2_hat, c, v);
    EXPECT_NULLS(strato_controller_d_hat, c, v);
    EXPECT_NULLS(strato_controller_e1, c, v);
    EXPECT_NULLS(strato_controller_s, c, v);
    EXPECT_NULLS(strato_controller_u_raw, c, v);
    EXPECT_NULLS(strato_controller_u, c, v);
    EXPECT_NULLS(strato_controller_max_sample_time, c, &x);
    EXPECT(strato_controller_last_error(NULL, buf, sizeof buf), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_controller_last_error(c, NULL, sizeof buf), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_controller_sampling_advice(NULL, 1e-2, buf, sizeof buf), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_controller_sampling_advice(c, 1e-2, NULL, sizeof buf), STRATO_STATUS_NULL_ARGUMENT);

    EXPECT(strato_airship_config_default(NULL, sizeof acfg), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_airship_new(NULL, &a, NULL), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_airship_new(&acfg, NULL, NULL), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_airship_reset(NULL), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_airship_step(NULL, 0.0, v, 1e-3), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_airship_step(a, 0.0, NULL, 1e-3), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT_NULLS(strato_airship_set_extra_disturbance, a, v);
    EXPECT_NULLS(strato_airship_x1, a, v);
    EXPECT_NULLS(strato_airship_nu, a, v);
    EXPECT_NULLS(strato_airship_x2, a, v);
    EXPECT(strato_airship_last_error(NULL, buf, sizeof buf), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_airship_last_error(a, NULL, sizeof buf), STRATO_STATUS_NULL_ARGUMENT);

    EXPECT(strato_metrics_new(1e-3, NULL), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT_NULL_EACH(strato_metrics_record, m, v, v, 0.0);
    EXPECT_NULL_EACH(strato_metrics_record_over, m, v, v, 0.0, 1e-2);
    EXPECT_NULL_EACH(strato_metrics_finish, m, v, &metrics, 1.0);
    EXPECT(strato_model_preset(NULL, &params), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_model_preset("strato80", NULL), STRATO_STATUS_NULL_ARGUMENT);

    /* Releasing NULL is allowed and does nothing. */
    strato_controller_free(NULL);
    strato_airship_free(NULL);
    strato_metrics_free(NULL);
    CHECK(1, "free(NULL) returned");

    strato_metrics_free(m);
    strato_airship_free(a);
    strato_controller_free(c_ext);
    strato_controller_free(c);
}

static void invalid_configs(void) {
    strato_controller_config cfg;
    strato_airship_config acfg;
    strato_config_error err;
    strato_controller *untouched = (strato_controller *)&err; /* any non-NULL sentinel */
    strato_controller *c = untouched;
    strato_airship *a = (strato_airship *)&err;
    strato_metrics_accumulator *m = NULL;
    strato_model_params params, before;

    strato_controller_config_default(&cfg, sizeof cfg);
    cfg.k2 = 2.5;
    memset(&err, 0, sizeof err);
    EXPECT(strato_controller_new(&cfg, &c, &err), STRATO_STATUS_INVALID_CONFIG);
    CHECK(c == untouched, "k2 = 2.5: *out not written");
    CHECK(strcmp(err.field, "k2") == 0, "k2 = 2.5: field is k2");
    CHECK(strcmp(err.allowed, "1 < k2 < 2") == 0, "k2 = 2.5: allowed range 1 < k2 < 2");
    CHECK(err.value == 2.5 && err.index == -1, "k2 = 2.5: value 2.5, scalar");
    CHECK(strcmp(err.message, "invalid k2 = 2.5: allowed 1 < k2 < 2") == 0, "k2 = 2.5: message");
    printf("k2 = 2.5 -> %s\n", err.message);
    /* The error out-param is optional. */
    EXPECT(strato_controller_new(&cfg, &c, NULL), STRATO_STATUS_INVALID_CONFIG);

    strato_controller_config_default(&cfg, sizeof cfg);
    cfg.r1[3] = 0.0;
    EXPECT(strato_controller_new(&cfg, &c, &err), STRATO_STATUS_INVALID_CONFIG);
    CHECK(strcmp(err.field, "r1") == 0 && err.index == 3 && err.value == 0.0, "r1[3] = 0 names r1, channel 3");

    strato_controller_config_default(&cfg, sizeof cfg);
    cfg.law = 7;
    EXPECT(strato_controller_new(&cfg, &c, &err), STRATO_STATUS_INVALID_CONFIG);
    CHECK(strcmp(err.field, "law") == 0 && err.value == 7.0, "law = 7 names law");

    strato_controller_config_default(&cfg, sizeof cfg);
    cfg.sample_time = -1e-3;
    EXPECT(strato_controller_new(&cfg, &c, &err), STRATO_STATUS_INVALID_CONFIG);
    CHECK(strcmp(err.field, "sample_time") == 0, "negative sample_time names sample_time");

    strato_controller_config_default(&cfg, sizeof cfg);
    cfg.nominal.m = NAN;
    EXPECT(strato_controller_new(&cfg, &c, &err), STRATO_STATUS_INVALID_CONFIG);
    CHECK(strcmp(err.field, "m") == 0 && isnan(err.value), "nominal m = NaN names m");
    CHECK(c == untouched, "no handle written by any refused constructor");

    strato_airship_config_default(&acfg, sizeof acfg);
    acfg.initial_x1[4] = 1.5707963267948966;
    EXPECT(strato_airship_new(&acfg, &a, &err), STRATO_STATUS_INVALID_CONFIG);
    CHECK(strcmp(err.field, "initial_x1") == 0 && err.index == 4, "singular initial attitude names initial_x1[4]");
    CHECK(a == (strato_airship *)&err, "airship *out not written");
    strato_airship_config_default(&acfg, sizeof acfg);
    acfg.params.Jx = -1.0;
    EXPECT(strato_airship_new(&acfg, &a, &err), STRATO_STATUS_INVALID_CONFIG);
    CHECK(strcmp(err.field, "Jx") == 0, "Jx < 0 names Jx");
    strato_airship_config_default(&acfg, sizeof acfg);
    acfg.disturbance = 5;
    EXPECT(strato_airship_new(&acfg, &a, &err), STRATO_STATUS_INVALID_CONFIG);
    CHECK(strcmp(err.field, "disturbance") == 0, "disturbance = 5 names disturbance");

    EXPECT(strato_metrics_new(0.0, &m), STRATO_STATUS_INVALID_STEP);
    EXPECT(strato_metrics_new(NAN, &m), STRATO_STATUS_INVALID_STEP);
    CHECK(m == NULL, "accumulator *out not written");

    strato_model_preset("strato80", &params);
    before = params;
    EXPECT(strato_model_preset("zeppelin", &params), STRATO_STATUS_UNKNOWN_NAME);
    CHECK(memcmp(&before, &params, sizeof params) == 0, "unknown preset writes nothing");
    EXPECT(strato_model_preset("haa230", &params), STRATO_STATUS_OK);
    CHECK(params.m == 23145.0, "haa230 mass");
}

static void refused_steps_change_nothing(void) {
    strato_controller *c = make_controller(STRATO_REFERENCE_HELIX);
    strato_controller *twin = make_controller(STRATO_REFERENCE_HELIX);
    double y[6], u[6], u_twin[6], bad[6], t = 0.0;
    const double sentinel = 12345.0;
    snapshot before, after;
    char msg[256];
    int k, i;

    CHECK(c != NULL && twin != NULL, "controllers built");
    /* Before the first step there is no sample to report. */
    EXPECT(strato_controller_e1(c, u), STRATO_STATUS_NO_SAMPLE);
    EXPECT(strato_controller_u_raw(c, u), STRATO_STATUS_NO_SAMPLE);
    memcpy(y, Y0, sizeof y);
    for (k = 0; k < 50; k++) {
        y[0] += 0.01;
        strato_controller_step(c, t, y, u);
        strato_controller_step(twin, t, y, u_twin);
        t += 1e-3;
    }
    before = take(c);

    for (i = 0; i < 6; i++) u[i] = sentinel;
    memcpy(bad, y, sizeof bad);
    bad[1] = NAN;
    EXPECT(strato_controller_step(c, t, bad, u), STRATO_STATUS_NON_FINITE_INPUT);
    strato_controller_last_error(c, msg, sizeof msg);
    printf("NaN y -> %s\n", msg);
    CHECK(strstr(msg, "non-finite") != NULL, "NaN y: last_error says non-finite");
    bad[1] = INFINITY;
    EXPECT(strato_controller_step(c, t, bad, u), STRATO_STATUS_NON_FINITE_INPUT);
    EXPECT(strato_controller_step(c, NAN, y, u), STRATO_STATUS_NON_FINITE_INPUT);
    EXPECT(strato_controller_tracking_error(c, t, bad, u), STRATO_STATUS_NON_FINITE_INPUT);
    memcpy(bad, y, sizeof bad);
    bad[4] = 1.5707963267948966;
    EXPECT(strato_controller_step(c, t, bad, u), STRATO_STATUS_SINGULAR_ATTITUDE);
    strato_controller_last_error(c, msg, sizeof msg);
    printf("theta = pi/2 -> %s\n", msg);
    CHECK(strstr(msg, "singular attitude") != NULL, "singular: last_error says singular attitude");
    bad[4] = -1.5707963267948966;
    EXPECT(strato_controller_step(c, t, bad, u), STRATO_STATUS_SINGULAR_ATTITUDE);
    /* A measurement 999 m off (core restarts only beyond 1 km) needs, with the 1 kHz gain
     * L2 = 1.16 /s, a velocity estimate of about 1.2e3 m/s: beyond the physical bound. */
    memcpy(bad, y, sizeof bad);
    bad[2] += 999.0;
    EXPECT(strato_controller_step(c, t, bad, u), STRATO_STATUS_DIVERGED);
    strato_controller_last_error(c, msg, sizeof msg);
    printf("z jumps 999 m -> %s\n", msg);
    CHECK(strncmp(msg, "diverged: ", 10) == 0 && strstr(msg, "[3] (z) = ") != NULL, "diverged: last_error names channel z");
    EXPECT(strato_controller_step_at(c, t, 2e-3, bad, u), STRATO_STATUS_DIVERGED);
    EXPECT(strato_controller_set_reference(c, y, y, y), STRATO_STATUS_REFERENCE_NOT_EXTERNAL);
    EXPECT(strato_controller_step(c, t, NULL, u), STRATO_STATUS_NULL_ARGUMENT);

    for (i = 0; i < 6; i++) CHECK(u[i] == sentinel, "u_out not written by a refused step");
    after = take(c);
    CHECK(memcmp(&before, &after, sizeof before) == 0, "accessors unchanged after refused steps");

    /* The hidden state too (auxiliary system, initialisation): the next step matches a twin
     * that never saw the refused calls, bit for bit. */
    EXPECT(strato_controller_step(c, t, y, u), STRATO_STATUS_OK);
    EXPECT(strato_controller_step(twin, t, y, u_twin), STRATO_STATUS_OK);
    CHECK(memcmp(u, u_twin, sizeof u) == 0, "next step equals the twin's");
    strato_controller_last_error(c, msg, sizeof msg);
    CHECK(msg[0] == '\0', "a good step clears last_error");
    /* A truncated message is still terminated. */
    strato_controller_step(c, t, bad, u);
    strato_controller_last_error(c, msg, 8);
    CHECK(strlen(msg) == 7, "last_error truncates to the buffer");

    EXPECT(strato_controller_reset(c), STRATO_STATUS_OK);
    EXPECT(strato_controller_e1(c, u), STRATO_STATUS_NO_SAMPLE);
    strato_controller_free(twin);
    strato_controller_free(c);
}

static void external_reference(void) {
    strato_controller *c = make_controller(STRATO_REFERENCE_EXTERNAL);
    double pos[6], zero[6] = {0}, u[6], e[6];
    memcpy(pos, Y0, sizeof pos);
    pos[0] += 2.0;
    CHECK(c != NULL, "external controller built");
    zero[2] = NAN;
    EXPECT(strato_controller_set_reference(c, pos, zero, zero), STRATO_STATUS_NON_FINITE_INPUT);
    zero[2] = 0.0;
    EXPECT(strato_controller_set_reference(c, pos, zero, zero), STRATO_STATUS_OK);
    EXPECT(strato_controller_step(c, 0.0, Y0, u), STRATO_STATUS_OK);
    EXPECT(strato_controller_e1(c, e), STRATO_STATUS_OK);
    CHECK(e[0] == -2.0 && e[1] == 0.0, "e1 = y - external reference");
    strato_controller_free(c);
}

static void airship_refusals(void) {
    strato_airship_config acfg;
    strato_airship *a = NULL;
    double x_before[6], x_after[6], nu_before[6], nu_after[6], u[6] = {0};
    char msg[256];
    strato_airship_config_default(&acfg, sizeof acfg);
    CHECK(strato_airship_new(&acfg, &a, NULL) == STRATO_STATUS_OK, "airship built");
    EXPECT(strato_airship_step(a, 0.0, u, 1e-3), STRATO_STATUS_OK);
    strato_airship_x1(a, x_before);
    strato_airship_nu(a, nu_before);
    EXPECT(strato_airship_step(a, 0.0, u, 0.0), STRATO_STATUS_INVALID_STEP);
    EXPECT(strato_airship_step(a, 0.0, u, -1e-3), STRATO_STATUS_INVALID_STEP);
    EXPECT(strato_airship_step(a, 0.0, u, INFINITY), STRATO_STATUS_INVALID_STEP);
    u[2] = NAN;
    EXPECT(strato_airship_step(a, 0.0, u, 1e-3), STRATO_STATUS_NON_FINITE_INPUT);
    strato_airship_last_error(a, msg, sizeof msg);
    CHECK(strstr(msg, "non-finite") != NULL, "airship last_error says non-finite");
    EXPECT(strato_airship_set_extra_disturbance(a, u), STRATO_STATUS_NON_FINITE_INPUT);
    /* A finite but absurd input blows the state up within the step (core reports the NaN
     * attitude it reaches as singular): refused, and the state is kept. */
    u[0] = u[1] = u[2] = 1e300;
    CHECK(strato_airship_step(a, 0.0, u, 1e-3) != STRATO_STATUS_OK, "absurd input refused");
    strato_airship_last_error(a, msg, sizeof msg);
    CHECK(msg[0] != '\0', "absurd input: last_error explains");
    strato_airship_x1(a, x_after);
    strato_airship_nu(a, nu_after);
    CHECK(memcmp(x_before, x_after, sizeof x_after) == 0 && memcmp(nu_before, nu_after, sizeof nu_after) == 0,
          "airship state unchanged after refused steps");
    strato_airship_free(a);
}

/* omega_o = 0, -1, NaN on one channel and observer codes other than 1 and 2: refused by name,
 * channel, value and range, with no handle written. */
static void observer_settings(void) {
    strato_controller_config cfg;
    strato_config_error err;
    strato_controller *untouched = (strato_controller *)&err;
    strato_controller *c = untouched;
    const double bad_omega[3] = {0.0, -1.0, NAN};
    const int bad_codes[3] = {3, 0, -1};
    char expected[192];
    int i;

    for (i = 0; i < 3; i++) {
        strato_controller_config_default(&cfg, sizeof cfg);
        cfg.omega_o[2] = bad_omega[i];
        memset(&err, 0, sizeof err);
        EXPECT(strato_controller_new(&cfg, &c, &err), STRATO_STATUS_INVALID_CONFIG);
        CHECK(strcmp(err.field, "omega_o") == 0 && err.index == 2, "bad omega_o names omega_o, channel 2");
        CHECK(isnan(bad_omega[i]) ? isnan(err.value) : err.value == bad_omega[i], "bad omega_o: the value");
        CHECK(strcmp(err.allowed, "omega_o > 0 rad/s (and finite)") == 0, "bad omega_o: the allowed range");
        if (!isnan(bad_omega[i])) {
            sprintf(expected, "invalid omega_o[3] = %g: allowed omega_o > 0 rad/s (and finite)", bad_omega[i]);
            CHECK(strcmp(err.message, expected) == 0, "bad omega_o: the message (channels 1-based)");
        } else {
            CHECK(strcmp(err.message, "invalid omega_o[3] = NaN: allowed omega_o > 0 rad/s (and finite)") == 0,
                  "omega_o = NaN: the message");
        }
        printf("omega_o[2] = %g -> %s\n", bad_omega[i], err.message);
    }
    /* omega_o is validated whichever observer is chosen: a config is valid or not as a whole. */
    strato_controller_config_default(&cfg, sizeof cfg);
    cfg.observer = STRATO_OBSERVER_ESO;
    cfg.omega_o[0] = -1.0;
    EXPECT(strato_controller_new(&cfg, &c, &err), STRATO_STATUS_INVALID_CONFIG);
    CHECK(strcmp(err.field, "omega_o") == 0 && err.index == 0, "omega_o checked with observer = eso too");

    for (i = 0; i < 3; i++) {
        strato_controller_config_default(&cfg, sizeof cfg);
        cfg.observer = bad_codes[i];
        memset(&err, 0, sizeof err);
        EXPECT(strato_controller_new(&cfg, &c, &err), STRATO_STATUS_INVALID_CONFIG);
        CHECK(strcmp(err.field, "observer") == 0 && err.index == -1 && err.value == (double)bad_codes[i],
              "bad observer code names observer and its value");
        CHECK(strcmp(err.allowed, "1 (eso) or 2 (discrete)") == 0, "bad observer code: core's allowed codes");
        printf("observer = %d -> %s\n", bad_codes[i], err.message);
    }
    CHECK(c == untouched, "no handle written by a refused observer setting");

    /* Both valid codes build, and the sampling limits follow the observer. */
    for (i = 0; i < 2; i++) {
        double max_t = 0.0;
        char advice[512];
        strato_controller_config_default(&cfg, sizeof cfg);
        cfg.observer = i == 0 ? STRATO_OBSERVER_ESO : STRATO_OBSERVER_DISCRETE;
        c = NULL;
        EXPECT(strato_controller_new(&cfg, &c, &err), STRATO_STATUS_OK);
        EXPECT(strato_controller_max_sample_time(c, &max_t), STRATO_STATUS_OK);
        EXPECT(strato_controller_sampling_advice(c, 1e-2, advice, sizeof advice), STRATO_STATUS_OK);
        if (i == 0) {
            /* The paper's gains: h l = 500 rad/s, so 0.1 / 500 = 0.2 ms (docs/control.md). */
            CHECK(fabs(max_t - 2e-4) < 1e-18, "eso: max sample time 0.2 ms");
            CHECK(strstr(advice, "observer = discrete") != NULL, "eso at 100 Hz: advice names the fix");
            printf("eso at 10 ms -> %s\n", advice);
        } else {
            CHECK(max_t == 0.1, "discrete: max sample time 0.1 s");
            CHECK(advice[0] == '\0', "discrete at 100 Hz: no advice");
            EXPECT(strato_controller_sampling_advice(c, 0.2, advice, sizeof advice), STRATO_STATUS_OK);
            CHECK(strstr(advice, "0.2") != NULL, "discrete at 5 Hz: advice");
        }
        EXPECT(strato_controller_sampling_advice(c, 0.0, advice, sizeof advice), STRATO_STATUS_INVALID_STEP);
        EXPECT(strato_controller_sampling_advice(c, NAN, advice, sizeof advice), STRATO_STATUS_INVALID_STEP);
        strato_controller_free(c);
    }
}

/* A loop that feeds zeros before its sensor is ready: the airship 20 km away is a new start, as
 * after strato_controller_reset (docs/control.md, "Restart on an impossible jump"), so its
 * output equals that of a fresh controller's first sample at the same (t, y). */
static void restart_on_a_jump(void) {
    strato_controller *c = make_controller(STRATO_REFERENCE_HELIX);
    strato_controller *fresh = make_controller(STRATO_REFERENCE_HELIX);
    const double zeros[6] = {0};
    double u[6], u_fresh[6];
    int32_t restarted = 7;

    CHECK(c != NULL && fresh != NULL, "controllers built");
    EXPECT(strato_controller_restarted(c, &restarted), STRATO_STATUS_NO_SAMPLE);
    CHECK(restarted == 7, "restarted not written before the first step");
    EXPECT_NULLS(strato_controller_restarted, c, &restarted);
    EXPECT(strato_controller_step(c, 0.0, zeros, u), STRATO_STATUS_OK);
    EXPECT(strato_controller_restarted(c, &restarted), STRATO_STATUS_OK);
    CHECK(restarted == 0, "the first sample is a start, not a restart");
    EXPECT(strato_controller_step(c, 1e-3, Y0, u), STRATO_STATUS_OK);
    EXPECT(strato_controller_restarted(c, &restarted), STRATO_STATUS_OK);
    CHECK(restarted == 1, "a 20 km jump restarts");
    EXPECT(strato_controller_step(fresh, 1e-3, Y0, u_fresh), STRATO_STATUS_OK);
    CHECK(memcmp(u, u_fresh, sizeof u) == 0, "the restarted output is a fresh controller's");
    EXPECT(strato_controller_step(c, 2e-3, Y0, u), STRATO_STATUS_OK);
    EXPECT(strato_controller_restarted(c, &restarted), STRATO_STATUS_OK);
    CHECK(restarted == 0, "the next sample does not restart");
    strato_controller_free(fresh);
    strato_controller_free(c);
}

/* The ABI rule of strato.h: a config whose size is not the library's is refused with
 * STRATO_STATUS_VERSION_MISMATCH, and nothing is written. A struct of a newer header (a field
 * appended) and a zeroed struct stand for programs built against other versions; old_header.c
 * tests a real older header. */
typedef struct {
    strato_controller_config cfg;
    double added_later[3];
} newer_controller_config;

typedef struct {
    strato_airship_config cfg;
    int32_t added_later;
} newer_airship_config;

static void config_versions(void) {
    strato_controller_config cfg, before;
    strato_airship_config acfg, abefore;
    newer_controller_config newer;
    newer_airship_config anewer;
    strato_config_error err, err_before;
    strato_controller *untouched = (strato_controller *)&err;
    strato_controller *c = untouched;
    strato_airship *a = (strato_airship *)&err;
    const char *msg;

    CHECK(strato_controller_config_size() == sizeof(strato_controller_config), "library and header agree (controller)");
    CHECK(strato_airship_config_size() == sizeof(strato_airship_config), "library and header agree (airship)");
    EXPECT(strato_controller_config_default(&cfg, sizeof cfg), STRATO_STATUS_OK);
    CHECK(cfg.size == sizeof cfg, "default fills size");
    EXPECT(strato_airship_config_default(&acfg, sizeof acfg), STRATO_STATUS_OK);
    CHECK(acfg.size == sizeof acfg, "airship default fills size");

    /* Defaults refuse another size and write nothing. */
    memset(&before, 0xAB, sizeof before);
    cfg = before;
    EXPECT(strato_controller_config_default(&cfg, sizeof cfg - 8), STRATO_STATUS_VERSION_MISMATCH);
    EXPECT(strato_controller_config_default(&cfg, 0), STRATO_STATUS_VERSION_MISMATCH);
    CHECK(memcmp(&cfg, &before, sizeof cfg) == 0, "a refused default writes nothing");
    memset(&newer, 0xAB, sizeof newer);
    EXPECT(strato_controller_config_default(&newer.cfg, sizeof newer), STRATO_STATUS_VERSION_MISMATCH);
    CHECK(newer.cfg.law != STRATO_LAW_BNFTSMC, "newer struct not written");
    memset(&abefore, 0xAB, sizeof abefore);
    acfg = abefore;
    EXPECT(strato_airship_config_default(&acfg, sizeof acfg + 4), STRATO_STATUS_VERSION_MISMATCH);
    CHECK(memcmp(&acfg, &abefore, sizeof acfg) == 0, "a refused airship default writes nothing");

    /* Constructors refuse a config whose size field is not the library's. */
    memset(&err, 0x5A, sizeof err);
    err_before = err;
    strato_controller_config_default(&newer.cfg, sizeof newer.cfg);
    newer.cfg.size = (uint32_t)sizeof newer;
    EXPECT(strato_controller_new(&newer.cfg, &c, &err), STRATO_STATUS_VERSION_MISMATCH);
    memset(&cfg, 0, sizeof cfg);
    EXPECT(strato_controller_new(&cfg, &c, &err), STRATO_STATUS_VERSION_MISMATCH);
    strato_controller_config_default(&cfg, sizeof cfg);
    cfg.size -= 8;
    EXPECT(strato_controller_new(&cfg, &c, &err), STRATO_STATUS_VERSION_MISMATCH);
    CHECK(c == untouched, "no controller written on a version mismatch");
    CHECK(memcmp(&err, &err_before, sizeof err) == 0, "no config error written on a version mismatch");
    strato_airship_config_default(&anewer.cfg, sizeof anewer.cfg);
    anewer.cfg.size = (uint32_t)sizeof anewer;
    EXPECT(strato_airship_new(&anewer.cfg, &a, &err), STRATO_STATUS_VERSION_MISMATCH);
    memset(&acfg, 0, sizeof acfg);
    EXPECT(strato_airship_new(&acfg, &a, &err), STRATO_STATUS_VERSION_MISMATCH);
    CHECK(a == (strato_airship *)&err, "no airship written on a version mismatch");

    msg = strato_status_message(STRATO_STATUS_VERSION_MISMATCH);
    CHECK(strstr(msg, "version mismatch") != NULL && strstr(msg, "strato.h") != NULL, "the mismatch message");
    printf("size %u instead of %u -> %s\n", (unsigned)sizeof newer, (unsigned)strato_controller_config_size(), msg);
}

/* The variable-interval step refuses an interval that is not > 0 and finite, changing nothing. */
static void bad_intervals(void) {
    strato_controller *c = make_controller(STRATO_REFERENCE_HELIX);
    strato_metrics_accumulator *m = NULL;
    const double bad_dt[4] = {0.0, -1e-2, NAN, INFINITY};
    double u[6], e[6] = {0}, y[6];
    snapshot before, after;
    char msg[256];
    int i, k;

    CHECK(c != NULL && strato_metrics_new(1e-2, &m) == STRATO_STATUS_OK, "handles built");
    memcpy(y, Y0, sizeof y);
    EXPECT(strato_controller_step_at(c, 0.0, 1e-2, y, u), STRATO_STATUS_OK);
    before = take(c);
    for (i = 0; i < 4; i++) {
        for (k = 0; k < 6; k++) u[k] = 777.0;
        EXPECT(strato_controller_step_at(c, 1e-2, bad_dt[i], y, u), STRATO_STATUS_INVALID_STEP);
        for (k = 0; k < 6; k++) CHECK(u[k] == 777.0, "u not written for a bad interval");
        EXPECT(strato_metrics_record_over(m, 0.0, bad_dt[i], e, u), STRATO_STATUS_INVALID_STEP);
    }
    strato_controller_last_error(c, msg, sizeof msg);
    printf("dt = inf -> %s\n", msg);
    CHECK(strstr(msg, "invalid step") != NULL, "bad interval: last_error says invalid step");
    after = take(c);
    CHECK(memcmp(&before, &after, sizeof before) == 0, "controller unchanged by bad intervals");
    EXPECT(strato_metrics_record_over(m, NAN, 1e-2, e, u), STRATO_STATUS_NON_FINITE_INPUT);
    strato_metrics_free(m);
    strato_controller_free(c);
}

/* Handles in caller storage: too small, misaligned or NULL storage is refused before anything is
 * built, and a handle made in storage works, is freed, and its storage can be used again. */
static void caller_storage(void) {
    static strato_controller_storage mem;
    static strato_airship_storage amem;
    static strato_metrics_storage mmem;
    strato_controller_config cfg;
    strato_airship_config acfg;
    strato_config_error err;
    strato_controller *untouched = (strato_controller *)&err, *c = untouched, *heap = NULL;
    strato_airship *a = NULL;
    strato_metrics_accumulator *m = NULL;
    double u[6], u_heap[6];
    int round;

    strato_controller_config_default(&cfg, sizeof cfg);
    strato_airship_config_default(&acfg, sizeof acfg);
    CHECK(strato_controller_storage_size() <= sizeof mem && sizeof mem == STRATO_CONTROLLER_STORAGE_SIZE,
          "the storage type holds a controller");
    CHECK(strato_airship_storage_size() <= sizeof amem && strato_metrics_storage_size() <= sizeof mmem,
          "the storage types hold an airship and an accumulator");
    {
        /* The storage types are aligned as the library requires (C99 has no _Alignof). */
        struct probe {
            char c;
            strato_controller_storage s;
        };
        CHECK(offsetof(struct probe, s) >= STRATO_STORAGE_ALIGN, "strato_controller_storage is aligned to STRATO_STORAGE_ALIGN");
    }
    EXPECT(strato_controller_init(NULL, sizeof mem, &cfg, &c, &err), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_controller_init(&mem, strato_controller_storage_size() - 1, &cfg, &c, &err), STRATO_STATUS_BAD_STORAGE);
    EXPECT(strato_controller_init((char *)&mem + 4, sizeof mem - 8, &cfg, &c, &err), STRATO_STATUS_BAD_STORAGE);
    EXPECT(strato_controller_init(&mem, sizeof mem, &cfg, NULL, &err), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_controller_init(&mem, sizeof mem, NULL, &c, &err), STRATO_STATUS_NULL_ARGUMENT);
    cfg.k2 = 2.5;
    EXPECT(strato_controller_init(&mem, sizeof mem, &cfg, &c, &err), STRATO_STATUS_INVALID_CONFIG);
    CHECK(strcmp(err.message, "invalid k2 = 2.5: allowed 1 < k2 < 2") == 0, "init reports the config error");
    cfg.k2 = 1.0885;
    CHECK(c == untouched, "no handle written by a refused init");
    EXPECT(strato_airship_init(&amem, 8, &acfg, &a, NULL), STRATO_STATUS_BAD_STORAGE);
    EXPECT(strato_metrics_init(&mmem, sizeof mmem, 0.0, &m), STRATO_STATUS_INVALID_STEP);
    EXPECT(strato_metrics_init(&mmem, 4, 1e-3, &m), STRATO_STATUS_BAD_STORAGE);
    CHECK(a == NULL && m == NULL, "no airship or accumulator written by a refused init");

    /* Twice in the same storage: the second controller is a fresh one. */
    for (round = 0; round < 2; round++) {
        EXPECT(strato_controller_init(&mem, sizeof mem, &cfg, &c, &err), STRATO_STATUS_OK);
        CHECK((void *)c == (void *)&mem, "the handle is the storage");
        EXPECT(strato_controller_new(&cfg, &heap, NULL), STRATO_STATUS_OK);
        EXPECT(strato_controller_step(c, 0.0, Y0, u), STRATO_STATUS_OK);
        EXPECT(strato_controller_step(heap, 0.0, Y0, u_heap), STRATO_STATUS_OK);
        CHECK(memcmp(u, u_heap, sizeof u) == 0, "a controller in storage steps as one on the heap");
        strato_controller_free(heap);
        strato_controller_free(c);
    }
    EXPECT(strato_airship_init(&amem, sizeof amem, &acfg, &a, NULL), STRATO_STATUS_OK);
    EXPECT(strato_metrics_init(&mmem, sizeof mmem, 1e-3, &m), STRATO_STATUS_OK);
    EXPECT(strato_airship_step(a, 0.0, u, 1e-3), STRATO_STATUS_OK);
    strato_metrics_free(m);
    strato_airship_free(a);
}

/* The declared-noise fields, the freshness mask, the observer-gains report and the RMS start of
 * the metrics (issue 17): each bad value refused with its status, the field or argument named,
 * nothing written, the controller unchanged. */
static void sensor_settings(void) {
    strato_controller_config cfg;
    strato_config_error err;
    strato_controller *untouched = (strato_controller *)&err, *c = untouched, *twin = NULL;
    strato_metrics_accumulator *m_untouched = (strato_metrics_accumulator *)&err, *m = m_untouched;
    static strato_metrics_storage mmem;
    strato_observer_gains g, g_before;
    const double bad_noise[3] = {-0.1, NAN, INFINITY};
    const double bad_rate[4] = {0.0, -0.04, NAN, INFINITY};
    const uint32_t bad_masks[4] = {4u, 7u, 0x80000000u, 0xffffffffu};
    double y[6], u[6], u_twin[6];
    snapshot before, after;
    char msg[256], expected[256];
    int i, k;

    for (i = 0; i < 3; i++) {
        strato_controller_config_default(&cfg, sizeof cfg);
        cfg.measurement_noise[1] = bad_noise[i];
        memset(&err, 0, sizeof err);
        EXPECT(strato_controller_new(&cfg, &c, &err), STRATO_STATUS_INVALID_CONFIG);
        CHECK(strcmp(err.field, "measurement_noise") == 0 && err.index == 1, "bad measurement_noise names its field, channel 1");
        CHECK(strcmp(err.allowed, ">= 0 and finite") == 0, "bad measurement_noise: the allowed range");
        CHECK(strncmp(err.message, "invalid measurement_noise[2] = ", 31) == 0, "bad measurement_noise: the message");
        printf("measurement_noise[1] = %g -> %s\n", bad_noise[i], err.message);
    }
    for (i = 0; i < 4; i++) {
        strato_controller_config_default(&cfg, sizeof cfg);
        cfg.disturbance_rate[5] = bad_rate[i];
        memset(&err, 0, sizeof err);
        EXPECT(strato_controller_new(&cfg, &c, &err), STRATO_STATUS_INVALID_CONFIG);
        CHECK(strcmp(err.field, "disturbance_rate") == 0 && err.index == 5, "bad disturbance_rate names its field, channel 5");
        CHECK(isnan(bad_rate[i]) ? isnan(err.value) : err.value == bad_rate[i], "bad disturbance_rate: the value");
        CHECK(strcmp(err.allowed, "disturbance_rate > 0 (and finite)") == 0, "bad disturbance_rate: the allowed range");
        printf("disturbance_rate[5] = %g -> %s\n", bad_rate[i], err.message);
    }
    strato_controller_config_default(&cfg, sizeof cfg);
    cfg.error_source = 3;
    EXPECT(strato_controller_new(&cfg, &c, &err), STRATO_STATUS_INVALID_CONFIG);
    CHECK(strcmp(err.field, "error_source") == 0 && err.value == 3.0, "error_source = 3 names error_source");
    CHECK(c == untouched, "no handle written by a refused sensor setting");

    /* A declared noise (0 = not declared on the other channels) builds, and the report says
     * where the Kalman gains are. */
    strato_controller_config_default(&cfg, sizeof cfg);
    cfg.sample_time = 0.01;
    cfg.measurement_noise[0] = cfg.measurement_noise[1] = cfg.measurement_noise[2] = 0.4;
    c = NULL;
    EXPECT(strato_controller_new(&cfg, &c, &err), STRATO_STATUS_OK);
    EXPECT(strato_controller_new(&cfg, &twin, &err), STRATO_STATUS_OK);
    EXPECT(strato_controller_observer_gains(c, 0.1, &g, sizeof g), STRATO_STATUS_OK);
    CHECK(g.sample_time == 0.1 && g.observer == STRATO_OBSERVER_DISCRETE, "observer gains: T and observer");
    CHECK(g.declared[0] == 1 && g.declared[2] == 1 && g.declared[3] == 0, "observer gains: the declared channels");
    for (i = 0; i < 6; i++)
        for (k = 0; k < 3; k++)
            CHECK(sqrt(g.pole_re[i][k] * g.pole_re[i][k] + g.pole_im[i][k] * g.pole_im[i][k]) < 1.0 && g.pole_rate[i][k] > 0.0,
                  "observer gains: every pole stable");
    CHECK(fabs(g.pole_rate[4][1] - 20.0) < 0.1, "observer gains: omega_o's triple pole on an undeclared channel");
    printf("0.4 m declared, T = 0.1 s: x: L = %.4g %.4g %.4g, pole rates %.3g %.3g %.3g rad/s\n", g.l1[0], g.l2[0], g.l3[0],
           g.pole_rate[0][0], g.pole_rate[0][1], g.pole_rate[0][2]);
    /* A known pattern, not the written struct: its padding bytes are indeterminate. */
    memset(&g, 0x5A, sizeof g);
    memcpy(&g_before, &g, sizeof g);
    EXPECT(strato_controller_observer_gains(NULL, 0.1, &g, sizeof g), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_controller_observer_gains(c, 0.1, NULL, sizeof g), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_controller_observer_gains(c, 0.1, &g, sizeof g - 8), STRATO_STATUS_VERSION_MISMATCH);
    EXPECT(strato_controller_observer_gains(c, 0.1, &g, sizeof g + 8), STRATO_STATUS_VERSION_MISMATCH);
    EXPECT(strato_controller_observer_gains(c, 0.0, &g, sizeof g), STRATO_STATUS_INVALID_STEP);
    EXPECT(strato_controller_observer_gains(c, -0.01, &g, sizeof g), STRATO_STATUS_INVALID_STEP);
    EXPECT(strato_controller_observer_gains(c, NAN, &g, sizeof g), STRATO_STATUS_INVALID_STEP);
    EXPECT(strato_controller_observer_gains(c, INFINITY, &g, sizeof g), STRATO_STATUS_INVALID_STEP);
    CHECK(memcmp(&g, &g_before, sizeof g) == 0, "refused observer-gains requests write nothing");

    /* The freshness mask: NULL first, then bits other than the two groups refused by name. */
    memcpy(y, Y0, sizeof y);
    EXPECT(strato_controller_step_fresh(NULL, 0.0, y, STRATO_FRESH_ALL, u), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_controller_step_fresh(c, 0.0, NULL, STRATO_FRESH_ALL, u), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_controller_step_fresh(c, 0.0, y, STRATO_FRESH_ALL, NULL), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_controller_step_fresh(c, 0.0, NULL, 4u, u), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_controller_step_fresh_at(NULL, 0.0, 0.01, y, STRATO_FRESH_ALL, u), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_controller_step_fresh_at(c, 0.0, 0.01, NULL, STRATO_FRESH_ALL, u), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_controller_step_fresh_at(c, 0.0, 0.01, y, STRATO_FRESH_ALL, NULL), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_controller_step_fresh(c, 0.0, y, STRATO_FRESH_ALL, u), STRATO_STATUS_OK);
    EXPECT(strato_controller_step(twin, 0.0, y, u_twin), STRATO_STATUS_OK);
    CHECK(memcmp(u, u_twin, sizeof u) == 0, "STRATO_FRESH_ALL is strato_controller_step");
    before = take(c);
    for (i = 0; i < 4; i++) {
        for (k = 0; k < 6; k++) u[k] = 555.0;
        EXPECT(strato_controller_step_fresh(c, 0.01, y, bad_masks[i], u), STRATO_STATUS_INVALID_ARGUMENT);
        EXPECT(strato_controller_step_fresh_at(c, 0.01, 0.01, y, bad_masks[i], u), STRATO_STATUS_INVALID_ARGUMENT);
        for (k = 0; k < 6; k++) CHECK(u[k] == 555.0, "u not written for a bad mask");
        strato_controller_last_error(c, msg, sizeof msg);
        sprintf(expected, "invalid fresh_mask = %#x: allowed a combination of STRATO_FRESH_POSITION (0x1) and STRATO_FRESH_ATTITUDE (0x2)",
                (unsigned)bad_masks[i]);
        CHECK(strcmp(msg, expected) == 0, "bad mask: last_error names fresh_mask and its value");
    }
    printf("fresh_mask = 0xffffffff -> %s: %s\n", strato_status_message(STRATO_STATUS_INVALID_ARGUMENT), msg);
    /* A stale group's values must still be finite; a bad interval is refused as by step_at. */
    y[4] = NAN;
    EXPECT(strato_controller_step_fresh(c, 0.01, y, STRATO_FRESH_POSITION, u), STRATO_STATUS_NON_FINITE_INPUT);
    y[4] = 0.0;
    EXPECT(strato_controller_step_fresh_at(c, 0.01, 0.0, y, STRATO_FRESH_POSITION, u), STRATO_STATUS_INVALID_STEP);
    after = take(c);
    CHECK(memcmp(&before, &after, sizeof before) == 0, "controller unchanged by refused fresh steps");
    EXPECT(strato_controller_step_fresh(c, 0.01, y, STRATO_FRESH_ATTITUDE, u), STRATO_STATUS_OK);
    EXPECT(strato_controller_step_fresh(twin, 0.01, y, STRATO_FRESH_ATTITUDE, u_twin), STRATO_STATUS_OK);
    CHECK(memcmp(u, u_twin, sizeof u) == 0, "after the refusals the next fresh step equals the twin's");
    EXPECT(strato_controller_step_fresh(c, 0.02, y, 0u, u), STRATO_STATUS_OK);
    strato_controller_free(twin);
    strato_controller_free(c);

    /* The RMS start of the metrics. */
    EXPECT(strato_metrics_new_rms_from(0.01, NAN, &m), STRATO_STATUS_NON_FINITE_INPUT);
    EXPECT(strato_metrics_new_rms_from(0.01, -INFINITY, &m), STRATO_STATUS_NON_FINITE_INPUT);
    EXPECT(strato_metrics_new_rms_from(0.0, 100.0, &m), STRATO_STATUS_INVALID_STEP);
    EXPECT(strato_metrics_new_rms_from(0.01, 100.0, NULL), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_metrics_init_rms_from(&mmem, sizeof mmem, 0.01, INFINITY, &m), STRATO_STATUS_NON_FINITE_INPUT);
    EXPECT(strato_metrics_init_rms_from(&mmem, 4, 0.01, 100.0, &m), STRATO_STATUS_BAD_STORAGE);
    EXPECT(strato_metrics_init_rms_from(NULL, sizeof mmem, 0.01, 100.0, &m), STRATO_STATUS_NULL_ARGUMENT);
    CHECK(m == m_untouched, "no accumulator written by a refused RMS start");
    EXPECT(strato_metrics_init_rms_from(&mmem, sizeof mmem, 0.01, -5.0, &m), STRATO_STATUS_OK);
    strato_metrics_free(m);
}

/* The wind: the held wind of strato_airship_set_wind (NULL, NaN and infinity in each component),
 * the air data and the wind at the airship (NULL, a non-finite time), and the config's wind
 * table and atmosphere (each refused value names its section, key, channel, value and range).
 * A refusal writes nothing and changes nothing: the next step equals a twin's that never saw it. */
static void wind_settings(void) {
    static const double W[3] = {3.0, -8.0, 0.25};
    const double u[6] = {150.0, -20.0, 30.0, 0.0, 50.0, -80.0};
    double bad[3], out[3], canary[3] = {7.0, 7.0, 7.0}, x_a[6], x_b[6], nu_a[6], nu_b[6];
    strato_airship_config acfg;
    strato_config_error err;
    strato_airship *a = NULL, *twin = NULL, *untouched = (strato_airship *)&err, *made = untouched;
    int i;
    const double nonfinite[2] = {NAN, INFINITY};

    strato_airship_config_default(&acfg, sizeof acfg);
    CHECK(acfg.atmosphere == STRATO_ATMOSPHERE_CONSTANT && acfg.wind.mean[0] == 0.0 && acfg.wind.profile_points == 0 &&
              acfg.wind.turbulence_step == 0.05,
          "the default airship flies in still air of constant density");
    CHECK(strato_airship_new(&acfg, &a, NULL) == STRATO_STATUS_OK && strato_airship_new(&acfg, &twin, NULL) == STRATO_STATUS_OK,
          "airships built");
    EXPECT(strato_airship_set_wind(a, W), STRATO_STATUS_OK);
    EXPECT(strato_airship_set_wind(twin, W), STRATO_STATUS_OK);
    EXPECT_NULLS(strato_airship_set_wind, a, W);
    for (i = 0; i < 6; i++) {
        memcpy(bad, W, sizeof bad);
        bad[i % 3] = i < 3 ? NAN : -INFINITY;
        EXPECT(strato_airship_set_wind(a, bad), STRATO_STATUS_NON_FINITE_INPUT);
    }
    EXPECT(strato_airship_wind(a, 0.0, out), STRATO_STATUS_OK);
    CHECK(memcmp(out, W, sizeof out) == 0, "the held wind is kept through the refusals");
    for (i = 0; i < 2; i++) {
        memcpy(out, canary, sizeof out);
        EXPECT(strato_airship_air_data(a, nonfinite[i], out), STRATO_STATUS_NON_FINITE_INPUT);
        EXPECT(strato_airship_wind(a, nonfinite[i], out), STRATO_STATUS_NON_FINITE_INPUT);
        CHECK(memcmp(out, canary, sizeof out) == 0, "a refused air-data or wind query writes nothing");
    }
    EXPECT(strato_airship_air_data(NULL, 0.0, out), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_airship_air_data(a, 0.0, NULL), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_airship_wind(NULL, 0.0, out), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_airship_wind(a, 0.0, NULL), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_airship_step(a, 0.0, u, 0.01), STRATO_STATUS_OK);
    EXPECT(strato_airship_step(twin, 0.0, u, 0.01), STRATO_STATUS_OK);
    strato_airship_x1(a, x_a);
    strato_airship_x1(twin, x_b);
    strato_airship_nu(a, nu_a);
    strato_airship_nu(twin, nu_b);
    CHECK(memcmp(x_a, x_b, sizeof x_a) == 0 && memcmp(nu_a, nu_b, sizeof nu_a) == 0,
          "after refused wind calls the airship steps as its twin");
    EXPECT(strato_airship_air_data(a, 0.01, out), STRATO_STATUS_OK);
    CHECK(out[0] > 0.0 && isfinite(out[1]) && isfinite(out[2]), "air data of a moving airship");
    strato_airship_free(a);
    strato_airship_free(twin);

    strato_airship_config_default(&acfg, sizeof acfg);
    acfg.wind.mean[1] = NAN;
    EXPECT(strato_airship_new(&acfg, &made, &err), STRATO_STATUS_INVALID_CONFIG);
    CHECK(strcmp(err.section, "wind") == 0 && strcmp(err.field, "mean") == 0 && err.index == 1 && isnan(err.value),
          "wind.mean[1] = NaN names wind.mean, channel 1");
    CHECK(strcmp(err.message, "invalid wind.mean[2] = NaN: allowed a finite number") == 0, "wind.mean[1] = NaN: message");
    printf("wind.mean[1] = NaN -> %s\n", err.message);
    strato_airship_config_default(&acfg, sizeof acfg);
    acfg.wind.turbulence_probability = 0.5;
    EXPECT(strato_airship_new(&acfg, &made, &err), STRATO_STATUS_INVALID_CONFIG);
    CHECK(strcmp(err.field, "turbulence_probability") == 0 && err.value == 0.5 &&
              strcmp(err.allowed, "0 or one of 2e-1, 1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6") == 0,
          "turbulence_probability = 0.5 names the key and the allowed figures");
    strato_airship_config_default(&acfg, sizeof acfg);
    acfg.wind.seed = (uint64_t)1 << 53;
    EXPECT(strato_airship_new(&acfg, &made, &err), STRATO_STATUS_INVALID_CONFIG);
    CHECK(strcmp(err.field, "seed") == 0 && err.value == 9007199254740992.0, "seed = 2^53 is refused, not rounded");
    strato_airship_config_default(&acfg, sizeof acfg);
    acfg.wind.profile_points = STRATO_WIND_MAX_PROFILE + 1;
    EXPECT(strato_airship_new(&acfg, &made, &err), STRATO_STATUS_INVALID_CONFIG);
    CHECK(strcmp(err.field, "profile_points") == 0 && err.value == 17.0, "profile_points = 17 names profile_points");
    strato_airship_config_default(&acfg, sizeof acfg);
    acfg.wind.profile_points = 2;
    acfg.wind.profile[0][0] = 20000.0;
    acfg.wind.profile[1][0] = 19000.0;
    EXPECT(strato_airship_new(&acfg, &made, &err), STRATO_STATUS_INVALID_CONFIG);
    CHECK(strcmp(err.field, "profile") == 0 && err.index == 1 && err.value == 19000.0,
          "a decreasing profile names profile[1]");
    strato_airship_config_default(&acfg, sizeof acfg);
    acfg.wind.turbulence_sigma = 1.0; /* no mean wind and no airspeed: the field is never crossed */
    EXPECT(strato_airship_new(&acfg, &made, &err), STRATO_STATUS_INVALID_CONFIG);
    CHECK(strcmp(err.field, "turbulence_airspeed") == 0, "turbulence without an airspeed names turbulence_airspeed");
    for (i = 0; i < 3; i++) {
        static const int32_t codes[3] = {0, 3, -1};
        strato_airship_config_default(&acfg, sizeof acfg);
        acfg.atmosphere = codes[i];
        EXPECT(strato_airship_new(&acfg, &made, &err), STRATO_STATUS_INVALID_CONFIG);
        CHECK(strcmp(err.field, "atmosphere") == 0 && err.value == (double)codes[i] &&
                  strcmp(err.allowed, "1 (constant) or 2 (isa)") == 0,
              "a bad atmosphere code names atmosphere and its codes");
    }
    CHECK(made == untouched, "no airship written by a refused wind config");
}

static void status_messages(void) {
    int s;
    for (s = -3; s < 120; s++) {
        const char *m = strato_status_message(s);
        CHECK(m != NULL && m[0] != '\0', "every integer has a message");
    }
    CHECK(strcmp(strato_status_message(12345), "unknown status") == 0, "unknown status");
    CHECK(strcmp(strato_status_message(STRATO_STATUS_OK), "ok") == 0, "ok");
}

int main(void) {
    null_arguments();
    invalid_configs();
    refused_steps_change_nothing();
    external_reference();
    airship_refusals();
    observer_settings();
    restart_on_a_jump();
    config_versions();
    bad_intervals();
    caller_storage();
    sensor_settings();
    wind_settings();
    status_messages();
    printf("bad_arguments: %d passed, %d failed\n", passed, failed);
    return failed == 0 ? 0 : 1;
}
