/*
 * bad_arguments.c: every kind of bad call a C program can make (NULL everywhere, non-finite
 * measurements, an invalid gain, a singular attitude, bad step sizes and codes) must return its
 * own status with a message, never crash, write no output, and leave the handle exactly as it
 * was. Prints one line per failed check and "N passed, M failed" at the end.
 */
#include "strato.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static int passed = 0, failed = 0;

#define CHECK(cond, what)                                                   \
    do {                                                                    \
        if (cond) {                                                         \
            passed++;                                                       \
        } else {                                                            \
            failed++;                                                       \
            fprintf(stderr, "FAILED %s:%d: %s\n", __FILE__, __LINE__, what); \
        }                                                                   \
    } while (0)

/* The status, and a message that says something specific about it. */
#define EXPECT(call, status)                                                               \
    do {                                                                                   \
        strato_status got_ = (call);                                                       \
        const char *msg_ = strato_status_message(got_);                                    \
        CHECK(got_ == (status), #call " returns " #status);                                \
        CHECK(msg_ != NULL && strlen(msg_) >= 2 && strcmp(msg_, "unknown status") != 0,    \
              #call " has a message");                                                     \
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
    strato_controller_config_default(&cfg);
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

    strato_controller_config_default(&cfg);
    strato_airship_config_default(&acfg);
    CHECK(c != NULL && c_ext != NULL, "controllers built");
    CHECK(strato_airship_new(&acfg, &a, NULL) == STRATO_STATUS_OK, "airship built");
    CHECK(strato_metrics_new(1e-3, &m) == STRATO_STATUS_OK, "accumulator built");

    EXPECT(strato_controller_config_default(NULL), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_controller_new(NULL, &c, NULL), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_controller_new(&cfg, NULL, NULL), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_controller_reset(NULL), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_controller_step(NULL, 0.0, Y0, v), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_controller_step(c, 0.0, NULL, v), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_controller_step(c, 0.0, Y0, NULL), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_controller_tracking_error(NULL, 0.0, Y0, v), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_controller_tracking_error(c, 0.0, NULL, v), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_controller_tracking_error(c, 0.0, Y0, NULL), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_controller_set_reference(NULL, v, v, v), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_controller_set_reference(c_ext, NULL, v, v), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_controller_set_reference(c_ext, v, NULL, v), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_controller_set_reference(c_ext, v, v, NULL), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_controller_x1_hat(NULL, v), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_controller_x1_hat(c, NULL), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_controller_x2_hat(NULL, v), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_controller_x2_hat(c, NULL), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_controller_d_hat(NULL, v), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_controller_d_hat(c, NULL), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_controller_e1(NULL, v), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_controller_e1(c, NULL), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_controller_s(NULL, v), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_controller_s(c, NULL), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_controller_u_raw(NULL, v), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_controller_u_raw(c, NULL), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_controller_u(NULL, v), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_controller_u(c, NULL), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_controller_max_sample_time(NULL, &x), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_controller_max_sample_time(c, NULL), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_controller_last_error(NULL, buf, sizeof buf), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_controller_last_error(c, NULL, sizeof buf), STRATO_STATUS_NULL_ARGUMENT);

    EXPECT(strato_airship_config_default(NULL), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_airship_new(NULL, &a, NULL), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_airship_new(&acfg, NULL, NULL), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_airship_reset(NULL), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_airship_step(NULL, 0.0, v, 1e-3), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_airship_step(a, 0.0, NULL, 1e-3), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_airship_set_extra_disturbance(NULL, v), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_airship_set_extra_disturbance(a, NULL), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_airship_x1(NULL, v), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_airship_x1(a, NULL), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_airship_nu(NULL, v), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_airship_nu(a, NULL), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_airship_x2(NULL, v), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_airship_x2(a, NULL), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_airship_last_error(NULL, buf, sizeof buf), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_airship_last_error(a, NULL, sizeof buf), STRATO_STATUS_NULL_ARGUMENT);

    EXPECT(strato_metrics_new(1e-3, NULL), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_metrics_record(NULL, 0.0, v, v), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_metrics_record(m, 0.0, NULL, v), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_metrics_record(m, 0.0, v, NULL), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_metrics_finish(NULL, 1.0, v, &metrics), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_metrics_finish(m, 1.0, NULL, &metrics), STRATO_STATUS_NULL_ARGUMENT);
    EXPECT(strato_metrics_finish(m, 1.0, v, NULL), STRATO_STATUS_NULL_ARGUMENT);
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

    strato_controller_config_default(&cfg);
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

    strato_controller_config_default(&cfg);
    cfg.r1[3] = 0.0;
    EXPECT(strato_controller_new(&cfg, &c, &err), STRATO_STATUS_INVALID_CONFIG);
    CHECK(strcmp(err.field, "r1") == 0 && err.index == 3 && err.value == 0.0, "r1[3] = 0 names r1, channel 3");

    strato_controller_config_default(&cfg);
    cfg.law = 7;
    EXPECT(strato_controller_new(&cfg, &c, &err), STRATO_STATUS_INVALID_CONFIG);
    CHECK(strcmp(err.field, "law") == 0 && err.value == 7.0, "law = 7 names law");

    strato_controller_config_default(&cfg);
    cfg.sample_time = -1e-3;
    EXPECT(strato_controller_new(&cfg, &c, &err), STRATO_STATUS_INVALID_CONFIG);
    CHECK(strcmp(err.field, "sample_time") == 0, "negative sample_time names sample_time");

    strato_controller_config_default(&cfg);
    cfg.nominal.m = NAN;
    EXPECT(strato_controller_new(&cfg, &c, &err), STRATO_STATUS_INVALID_CONFIG);
    CHECK(strcmp(err.field, "m") == 0 && isnan(err.value), "nominal m = NaN names m");
    CHECK(c == untouched, "no handle written by any refused constructor");

    strato_airship_config_default(&acfg);
    acfg.initial_x1[4] = 1.5707963267948966;
    EXPECT(strato_airship_new(&acfg, &a, &err), STRATO_STATUS_INVALID_CONFIG);
    CHECK(strcmp(err.field, "initial_x1") == 0 && err.index == 4, "singular initial attitude names initial_x1[4]");
    CHECK(a == (strato_airship *)&err, "airship *out not written");
    strato_airship_config_default(&acfg);
    acfg.params.Jx = -1.0;
    EXPECT(strato_airship_new(&acfg, &a, &err), STRATO_STATUS_INVALID_CONFIG);
    CHECK(strcmp(err.field, "Jx") == 0, "Jx < 0 names Jx");
    strato_airship_config_default(&acfg);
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
    strato_airship_config_default(&acfg);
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
    status_messages();
    printf("bad_arguments: %d passed, %d failed\n", passed, failed);
    return failed == 0 ? 0 : 1;
}
