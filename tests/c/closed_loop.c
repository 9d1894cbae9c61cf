/*
 * closed_loop.c: the paper's scenario closed in C through libstrato (controller, airship and
 * metrics handles), printing the metrics as one JSON object with the keys of
 * `strato simulate --json`, plus "final_position_error" (|zeta_e| at the end, m) and "bits": the
 * IEEE-754 bit patterns (hex) of every final double, and "trace", a 64-bit FNV-1a digest of the
 * bits of every measurement y and every output u of the whole run, to compare runs bit for bit
 * (two builds of libstrato on two machines agree on every sample, not only on the end). run.sh
 * compares them with the native sampled simulation and across targets.
 *
 * Usage: closed_loop [duration_s] [bnftsmc|bsmc] [sample_time_s] [discrete|eso] [position_every]
 *                    [wind_north wind_east wind_down]
 *        (defaults: 200 bnftsmc 0.01 discrete 1, still air: a flight computer's 100 Hz loop)
 * With a wind (m/s, NED) the airship holds it through strato_airship_set_wind, as the native
 * run does with `[wind] mean = [north, east, down]`; "air_data" (airspeed, alpha, beta) and
 * "wind" at the end are printed beside the metrics.
 * With position_every = n > 1 the position group is a new measurement only every n-th sample
 * (a 10 Hz GNSS under a 100 Hz loop for n = 10): the loop holds the last position fix in y and
 * says so with strato_controller_step_fresh, as `strato simulate` does with `[sensors]
 * position_rate = 1 / (n sample_time)`. rms_pos and rms_att are over the second half
 * (t >= duration / 2), as the CLI reports them.
 * Time is accumulated as t += dt from 0.0, exactly as the native loop does.
 * Built with -DSTRATO_NO_STD (against the library built without std, which has no heap) the
 * handles live in static storage (strato_*_init) instead of on the heap (strato_*_new); the
 * numbers must not change.
 */
#include "strato.h"
#include "trace.h"

#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int check(strato_status s, const char *what) {
    if (s != STRATO_STATUS_OK) {
        fprintf(stderr, "closed_loop: %s failed: %s\n", what, strato_status_message(s));
        return 0;
    }
    return 1;
}

static void print_number(double x) {
    /* NaN is libstrato's "never settled"; JSON has no NaN, and the CLI writes null. */
    if (isnan(x)) {
        printf("null");
    } else {
        printf("%.17g", x);
    }
}

/* `"key": x, ` */
static void print_scalar(const char *key, double x) {
    printf("\"%s\": ", key);
    print_number(x);
    printf(", ");
}

/* `"key": [v0, ..., v5], ` */
static void print_array(const char *key, const double v[6]) {
    int i;
    printf("\"%s\": [", key);
    for (i = 0; i < 6; i++) {
        print_number(v[i]);
        printf(i < 5 ? ", " : "], ");
    }
}

static void print_bits(const char *key, const double *v, int n, int last) {
    int i;
    printf("\"%s\": [", key);
    for (i = 0; i < n; i++) {
        uint64_t b;
        memcpy(&b, &v[i], sizeof b);
        printf("\"%016" PRIx64 "\"%s", b, i + 1 < n ? ", " : "]");
    }
    printf(last ? "" : ", ");
}

static void print_result(const strato_metrics *m, const double x1[6], const double x2_hat[6], const double u[6],
                         uint64_t trace, const double air_data[3], const double wind[3]) {
    static const char *const names[8] = {"iae_pos",   "iae_att",    "itae_pos",  "itae_att",
                                         "ise_force", "ise_torque", "settle_1m", "settle_0p1m"};
    const double *e = m->final_error;
    const double scalars[8] = {m->iae_pos, m->iae_att, m->itae_pos, m->itae_att,
                               m->ise_force, m->ise_torque, m->settle_1m, m->settle_0p1m};
    int i;
    /* The keys in the order of `strato simulate --json`. */
    printf("{");
    for (i = 0; i < 6; i++) print_scalar(names[i], scalars[i]);
    print_array("final_error", m->final_error);
    for (i = 6; i < 8; i++) print_scalar(names[i], scalars[i]);
    print_array("peak_u", m->peak_u);
    print_array("tv_u", m->tv_u);
    print_scalar("rms_pos", m->rms_pos);
    print_scalar("rms_att", m->rms_att);
    print_scalar("final_position_error", sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]));
    printf("\"air_data\": [%.17g, %.17g, %.17g], ", air_data[0], air_data[1], air_data[2]);
    printf("\"wind\": [%.17g, %.17g, %.17g], ", wind[0], wind[1], wind[2]);
    printf("\"bits\": {");
    print_bits("scalars", scalars, 8, 0);
    print_bits("final_error", m->final_error, 6, 0);
    print_bits("peak_u", m->peak_u, 6, 0);
    print_bits("tv_u", m->tv_u, 6, 0);
    print_bits("x1", x1, 6, 0);
    print_bits("x2_hat", x2_hat, 6, 0);
    print_bits("u", u, 6, 0);
    printf("\"trace\": \"%016" PRIx64 "\"}}\n", trace);
}

int main(int argc, char **argv) {
    double duration = argc > 1 ? atof(argv[1]) : 200.0;
    const char *law = argc > 2 ? argv[2] : "bnftsmc";
    double dt = argc > 3 ? atof(argv[3]) : 0.01;
    const char *observer = argc > 4 ? argv[4] : "discrete";
    long position_every = argc > 5 ? atol(argv[5]) : 1;
    const double held_wind[3] = {argc > 6 ? atof(argv[6]) : 0.0, argc > 7 ? atof(argv[7]) : 0.0,
                                 argc > 8 ? atof(argv[8]) : 0.0};
    double air_data[3], wind[3];
    strato_controller_config cfg;
    strato_airship_config plant_cfg;
    strato_config_error err;
    strato_controller *ctrl = NULL;
    strato_airship *ship = NULL;
    strato_metrics_accumulator *acc = NULL;
    strato_metrics metrics;
    double x1[6], y[6], u[6] = {0}, e[6], x2_hat[6], t = 0.0;
    long k, steps;
    int ok = 1;
    uint64_t trace = TRACE_START;

    if (!check(strato_controller_config_default(&cfg, sizeof cfg), "strato_controller_config_default")) return 1;
    if (strcmp(law, "bsmc") == 0) {
        cfg.law = STRATO_LAW_BSMC;
    } else if (strcmp(law, "bnftsmc") != 0) {
        fprintf(stderr, "closed_loop: unknown law %s\n", law);
        return 2;
    }
    if (strcmp(observer, "eso") == 0) {
        cfg.observer = STRATO_OBSERVER_ESO;
    } else if (strcmp(observer, "discrete") != 0) {
        fprintf(stderr, "closed_loop: unknown observer %s\n", observer);
        return 2;
    }
    if (position_every < 1) {
        fprintf(stderr, "closed_loop: position_every must be >= 1\n");
        return 2;
    }
    cfg.sample_time = dt;
#ifdef STRATO_NO_STD
    static strato_controller_storage ctrl_storage;
    static strato_airship_storage ship_storage;
    static strato_metrics_storage acc_storage;
#define NEW_CONTROLLER(cfg, out, err) strato_controller_init(&ctrl_storage, sizeof ctrl_storage, cfg, out, err)
#define NEW_AIRSHIP(cfg, out, err) strato_airship_init(&ship_storage, sizeof ship_storage, cfg, out, err)
#define NEW_METRICS(dt, rms_from, out) strato_metrics_init_rms_from(&acc_storage, sizeof acc_storage, dt, rms_from, out)
#else
#define NEW_CONTROLLER strato_controller_new
#define NEW_AIRSHIP strato_airship_new
#define NEW_METRICS strato_metrics_new_rms_from
#endif
    if (NEW_CONTROLLER(&cfg, &ctrl, &err) != STRATO_STATUS_OK) {
        fprintf(stderr, "closed_loop: %s\n", err.message);
        return 1;
    }
    if (!check(strato_airship_config_default(&plant_cfg, sizeof plant_cfg), "strato_airship_config_default")) return 1;
    if (NEW_AIRSHIP(&plant_cfg, &ship, &err) != STRATO_STATUS_OK) {
        fprintf(stderr, "closed_loop: %s\n", err.message);
        return 1;
    }
    if (!check(NEW_METRICS(dt, 0.5 * duration, &acc), "making the metrics accumulator")) return 1;
    if (argc > 6 && !check(strato_airship_set_wind(ship, held_wind), "strato_airship_set_wind")) return 1;

    steps = (long)floor(duration / dt + 0.5);
    for (k = 0; k < steps && ok; k++) {
        ok = check(strato_airship_x1(ship, x1), "strato_airship_x1");
        if (position_every == 1) {
            memcpy(y, x1, sizeof y);
            ok = ok && check(strato_controller_step(ctrl, t, y, u), "strato_controller_step")
                && check(strato_controller_e1(ctrl, e), "strato_controller_e1");
        } else {
            /* The GNSS: a new fix every position_every-th sample, else the last one held. The
             * AHRS is new every sample. The metrics take the true error: the law's e1 of a
             * stale sample is formed from the predicted position. */
            uint32_t fresh = k % position_every == 0 ? STRATO_FRESH_ALL : STRATO_FRESH_ATTITUDE;
            int i;
            for (i = 0; i < 6; i++)
                if (k == 0 || i >= 3 || (fresh & STRATO_FRESH_POSITION) != 0) y[i] = x1[i];
            ok = ok && check(strato_controller_step_fresh(ctrl, t, y, fresh, u), "strato_controller_step_fresh")
                && check(strato_controller_tracking_error(ctrl, t, x1, e), "strato_controller_tracking_error");
        }
        ok = ok && check(strato_metrics_record(acc, t, e, u), "strato_metrics_record")
            && check(strato_airship_step(ship, t, u, dt), "strato_airship_step");
        trace = digest(digest(trace, y), u);
        t += dt;
    }
    if (!ok) {
        char why[256];
        strato_controller_last_error(ctrl, why, sizeof why);
        fprintf(stderr, "closed_loop: stopped at t = %g s: %s\n", t - dt, why);
    }
    ok = ok && check(strato_airship_x1(ship, y), "strato_airship_x1")
        && check(strato_controller_tracking_error(ctrl, t, y, e), "strato_controller_tracking_error")
        && check(strato_metrics_finish(acc, t, e, &metrics), "strato_metrics_finish")
        && check(strato_controller_x2_hat(ctrl, x2_hat), "strato_controller_x2_hat")
        && check(strato_airship_air_data(ship, t, air_data), "strato_airship_air_data")
        && check(strato_airship_wind(ship, t, wind), "strato_airship_wind");
    if (ok) print_result(&metrics, y, x2_hat, u, trace, air_data, wind);

    strato_metrics_free(acc);
    strato_airship_free(ship);
    strato_controller_free(ctrl);
    return ok ? 0 : 1;
}
