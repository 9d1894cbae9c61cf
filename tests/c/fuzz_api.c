/*
 * fuzz_api.c: a random driver of the whole C ABI. Each sequence calls exported functions in
 * random order with random arguments: NULL for any pointer, NaN, infinities, zeros, huge and
 * subnormal doubles, absurd configs (random fields, wrong size fields), too small or misaligned
 * storage, out-of-range codes and names. Handles are tracked and never used after their free
 * (passing a freed handle is the caller's contract, see strato.h). Every call must
 *   - return a status its documentation lists for it (STRATO_STATUS_PANIC is never one: it
 *     would be a bug caught at the boundary),
 *   - leave every out-parameter untouched when it fails (canaries), and write nothing past what
 *     it documents when it succeeds (texts within len, NUL-terminated; six doubles),
 *   - on a refused step, leave the handle's state as it was (its estimates or state compare
 *     equal), and never write a non-finite u on success.
 * Fixed seed: the same sequences on every run and machine. run.sh runs it natively (>= 10 000
 * sequences) and under valgrind memcheck (fewer).
 * Usage: fuzz_api [sequences] [seed]
 */
#define _POSIX_C_SOURCE 200809L
#include "strato.h"

#include <float.h>
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_HANDLES 3
#define CANARY 0xCD

static uint64_t rng_state;
static long failures = 0, calls = 0;

static uint64_t next_u64(void) {
    uint64_t z = (rng_state += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}
static unsigned below(unsigned n) { return (unsigned)(next_u64() % n); }
static double unit(void) { return (double)(next_u64() >> 11) / 9007199254740992.0; }
static int chance(unsigned percent) { return below(100) < percent; }

/* Any double, special values often. Magnitudes that are times or intervals stay below 1e3
 * s: an interval of 1e300 s is valid and takes up to 1e9 substeps (see run.sh's report). */
static double any_double(void) {
    switch (below(16)) {
    case 0: return NAN;
    case 1: return INFINITY;
    case 2: return -INFINITY;
    case 3: return 0.0;
    case 4: return -0.0;
    case 5: return DBL_MAX;
    case 6: return -DBL_MAX;
    case 7: return 4.9e-324;
    case 8: return DBL_MIN;
    case 9: return 1e300 * (chance(50) ? 1 : -1);
    case 10: return 1.5707963267948966;
    default: return (unit() * 2.0 - 1.0) * pow(10.0, (double)below(12) - 4.0);
    }
}
static double any_interval(void) {
    switch (below(10)) {
    case 0: return NAN;
    case 1: return INFINITY;
    case 2: return 0.0;
    case 3: return -1e-2;
    case 4: return 4.9e-324;
    default: return 1e-4 + unit() * (chance(10) ? 1.0 : 0.05);
    }
}
/* A max_step: invalid, or valid and not tiny (the number of substeps of a sample is
 * interval / max_step, capped only at 1e9). */
static double any_max_step(void) {
    switch (below(10)) {
    case 0: return NAN;
    case 1: return INFINITY;
    case 2: return 0.0;
    case 3: return -1e-3;
    case 4: return DBL_MAX;
    default: return 1e-4 + unit() * 1e-2;
    }
}
static const double Y0[6] = {-40.0, 460.0, -19960.0, 0.0, 0.0, 0.0};
static void any_vec6(double v[6], int near_trajectory) {
    int i;
    for (i = 0; i < 6; i++) v[i] = near_trajectory && !chance(3) ? Y0[i] + (unit() - 0.5) * 2.0 : any_double();
    if (near_trajectory && chance(5)) v[2] += chance(50) ? 999.0 : 2.0e4; /* divergence, restart */
}

/* ---- status sets ---- */
#define BIT(s) (1ULL << ((s) == STRATO_STATUS_PANIC ? 63 : (s)))
#define S_OK BIT(STRATO_STATUS_OK)
#define S_NULL BIT(STRATO_STATUS_NULL_ARGUMENT)
/* What a constructor from a config may return (init also BAD_STORAGE). */
#define S_MAKE (S_OK | S_NULL | BIT(STRATO_STATUS_VERSION_MISMATCH) | BIT(STRATO_STATUS_INVALID_CONFIG))

static void check(int cond, const char *fn, const char *what) {
    if (!cond) {
        failures++;
        if (failures <= 30) fprintf(stderr, "FAILED %s: %s (call %ld)\n", fn, what, calls);
    }
}

/* Per function: how often called and which statuses came back. */
typedef struct {
    const char *name;
    long count;
    uint64_t seen;
} tally;
static tally tallies[64];
static int tally_count = 0;

static strato_status expect(strato_status s, uint64_t allowed, const char *fn) {
    int i;
    calls++;
    for (i = 0; i < tally_count && strcmp(tallies[i].name, fn) != 0; i++) {
    }
    if (i == tally_count && tally_count < 64) tallies[tally_count++].name = fn;
    tallies[i].count++;
    if ((int)s >= 0 && (int)s < 63) tallies[i].seen |= 1ULL << (int)s;
    check(((int)s >= 0 && (int)s < 63 && (allowed & (1ULL << (int)s)) != 0), fn, strato_status_message((int32_t)s));
    check(s != STRATO_STATUS_PANIC, fn, "a panic was caught");
    return s;
}
static void count_void(const char *fn) { (void)expect(STRATO_STATUS_OK, S_OK, fn); }

/* ---- canaries ---- */
typedef struct {
    unsigned char bytes[4096]; /* larger than any struct written (checked below) */
} canary_buf;
/* A struct that outgrew the buffer would be written past its end: fail the build instead. */
typedef char canary_holds_controller_config[sizeof(strato_controller_config) + 64 <= 4096 ? 1 : -1];
typedef char canary_holds_airship_config[sizeof(strato_airship_config) + 64 <= 4096 ? 1 : -1];
typedef char canary_holds_observer_gains[sizeof(strato_observer_gains) + 64 <= 4096 ? 1 : -1];
static void paint(canary_buf *b) { memset(b->bytes, CANARY, sizeof b->bytes); }
static int untouched(const canary_buf *b, size_t from) {
    size_t i;
    for (i = from; i < sizeof b->bytes; i++)
        if (b->bytes[i] != CANARY) return 0;
    return 1;
}
/* A call that writes a text into b (len bytes): its status, and the text on success
 * NUL-terminated within len with nothing written past it; with len 0 or on failure untouched. */
static void expect_text(strato_status call, uint64_t allowed, const char *fn, const canary_buf *b, size_t len) {
    strato_status s = expect(call, allowed, fn);
    if (s == STRATO_STATUS_OK && len > 0) {
        size_t n = strnlen((const char *)b->bytes, len);
        check(n < len, fn, "NUL within len");
        check(untouched(b, n + 1), fn, "wrote past the text");
    } else {
        check(untouched(b, 0), fn, "written with len 0 or on failure");
    }
}
/* The pointer to pass: NULL sometimes. */
static void *maybe(void *p) { return chance(8) ? NULL : p; }

/* ---- the handles ---- */
static strato_controller *ctrls[MAX_HANDLES];
static strato_airship *ships[MAX_HANDLES];
static strato_metrics_accumulator *accs[MAX_HANDLES];
static strato_controller_storage ctrl_mem[MAX_HANDLES];
static strato_airship_storage ship_mem[MAX_HANDLES];
static strato_metrics_storage acc_mem[MAX_HANDLES];
static double ctrl_t[MAX_HANDLES];

static int free_slot(void **pool) {
    int i;
    for (i = 0; i < MAX_HANDLES; i++)
        if (pool[i] == NULL) return i;
    return -1;
}
static int live_slot(void **pool) {
    int i, start = (int)below(MAX_HANDLES);
    for (i = 0; i < MAX_HANDLES; i++)
        if (pool[(start + i) % MAX_HANDLES] != NULL) return (start + i) % MAX_HANDLES;
    return -1;
}
/* The handle a call gets: a live one of the pool (its slot in *slot, -1 if none), NULL sometimes. */
static void *pick(void **pool, int *slot) {
    *slot = live_slot(pool);
    return *slot >= 0 && !chance(5) ? pool[*slot] : NULL;
}
/* Frees the handle (NULL is fine too) and forgets it in its pool. */
#define RELEASE(free_fn, h, pool, slot) \
    do {                                \
        free_fn(h);                     \
        count_void(#free_fn);           \
        if ((h) != NULL) pool[slot] = NULL; \
    } while (0)

/* ---- configs ---- */
#define DOUBLE_FIELD(s, f) {offsetof(s, f), sizeof(((s *)0)->f) / sizeof(double)}
typedef struct {
    size_t offset, count;
} field;
static const field controller_doubles[] = {
    DOUBLE_FIELD(strato_controller_config, omega_o), DOUBLE_FIELD(strato_controller_config, measurement_noise),
    DOUBLE_FIELD(strato_controller_config, disturbance_rate), DOUBLE_FIELD(strato_controller_config, l),
    DOUBLE_FIELD(strato_controller_config, h), DOUBLE_FIELD(strato_controller_config, a1),
    DOUBLE_FIELD(strato_controller_config, a2), DOUBLE_FIELD(strato_controller_config, a3),
    DOUBLE_FIELD(strato_controller_config, k1), DOUBLE_FIELD(strato_controller_config, k2),
    DOUBLE_FIELD(strato_controller_config, r1), DOUBLE_FIELD(strato_controller_config, r2),
    DOUBLE_FIELD(strato_controller_config, c1), DOUBLE_FIELD(strato_controller_config, c2),
    DOUBLE_FIELD(strato_controller_config, rho_s), DOUBLE_FIELD(strato_controller_config, eta),
    DOUBLE_FIELD(strato_controller_config, boundary_layer), DOUBLE_FIELD(strato_controller_config, u_max),
    DOUBLE_FIELD(strato_controller_config, u_min), DOUBLE_FIELD(strato_controller_config, helix),
    DOUBLE_FIELD(strato_controller_config, nominal), DOUBLE_FIELD(strato_controller_config, x2_hat0),
    DOUBLE_FIELD(strato_controller_config, d_hat0)};
static const size_t controller_ints[] = {offsetof(strato_controller_config, law), offsetof(strato_controller_config, observer),
                                         offsetof(strato_controller_config, switching),
                                         offsetof(strato_controller_config, error_source),
                                         offsetof(strato_controller_config, reference_source)};
#define CONTROLLER_INTS (sizeof controller_ints / sizeof controller_ints[0])
static const field airship_doubles[] = {
    DOUBLE_FIELD(strato_airship_config, params), DOUBLE_FIELD(strato_airship_config, initial_x1),
    DOUBLE_FIELD(strato_airship_config, initial_nu), DOUBLE_FIELD(strato_airship_config, disturbance_scale),
    DOUBLE_FIELD(strato_airship_config, disturbance_frequency_scale), DOUBLE_FIELD(strato_airship_config, wind.mean),
    DOUBLE_FIELD(strato_airship_config, wind.turbulence_probability), DOUBLE_FIELD(strato_airship_config, wind.turbulence_sigma),
    DOUBLE_FIELD(strato_airship_config, wind.turbulence_length), DOUBLE_FIELD(strato_airship_config, wind.turbulence_step),
    DOUBLE_FIELD(strato_airship_config, wind.gust_start), DOUBLE_FIELD(strato_airship_config, wind.gust_duration),
    DOUBLE_FIELD(strato_airship_config, wind.gust_amplitude), DOUBLE_FIELD(strato_airship_config, wind.profile)};

static void mutate_doubles(void *cfg, const field *fields, size_t n) {
    const field *f = &fields[below((unsigned)n)];
    double v = any_double();
    memcpy((char *)cfg + f->offset + sizeof(double) * below((unsigned)f->count), &v, sizeof v);
}
static int32_t any_code(void) { return chance(70) ? (int32_t)below(4) : (int32_t)(next_u64() & 0xffffffff); }

/* A config: usually the default with a few changes, sometimes another size field. */
static void make_controller_config(strato_controller_config *cfg) {
    unsigned k, changes = below(4);
    strato_controller_config_default(cfg, sizeof *cfg);
    /* The step's cost grows with sample_time / max_step: keep valid ratios below 1e4. */
    cfg->sample_time = chance(90) ? (chance(50) ? 1e-2 : 1e-3) : any_double();
    cfg->max_step = chance(90) ? 1e-3 : any_max_step();
    if (chance(20)) cfg->reference_source = STRATO_REFERENCE_EXTERNAL;
    if (cfg->sample_time > 0.0 && cfg->max_step > 0.0 && cfg->sample_time / cfg->max_step > 1e4) cfg->sample_time = 1e4 * cfg->max_step;
    for (k = 0; k < changes; k++) {
        if (chance(75)) {
            mutate_doubles(cfg, controller_doubles, sizeof controller_doubles / sizeof controller_doubles[0]);
        } else {
            int32_t code = any_code();
            memcpy((char *)cfg + controller_ints[below(CONTROLLER_INTS)], &code, sizeof code);
        }
    }
    if (chance(5)) cfg->size = chance(50) ? 0 : cfg->size + (uint32_t)(1 + below(64)) * 8;
}
static void make_airship_config(strato_airship_config *cfg) {
    unsigned k, changes = below(3);
    strato_airship_config_default(cfg, sizeof *cfg);
    if (chance(30)) {
        /* A valid wind field: a mean, a profile and a gust. (Not turbulence: its generator's
         * work grows with the time it is asked at, and this driver passes any time.) */
        cfg->wind.mean[0] = 4.0;
        cfg->wind.mean[1] = -7.0;
        cfg->wind.gust_start = 5.0;
        cfg->wind.gust_duration = 10.0;
        cfg->wind.gust_amplitude[1] = 3.0;
        cfg->wind.profile_points = 2;
        cfg->wind.profile[0][0] = 19000.0;
        cfg->wind.profile[1][0] = 21000.0;
        cfg->wind.profile[1][1] = 2.0;
        if (chance(50)) cfg->atmosphere = STRATO_ATMOSPHERE_ISA;
    }
    for (k = 0; k < changes; k++) {
        if (chance(80)) {
            mutate_doubles(cfg, airship_doubles, sizeof airship_doubles / sizeof airship_doubles[0]);
        } else if (chance(50)) {
            cfg->disturbance = any_code();
        } else if (chance(50)) {
            cfg->atmosphere = any_code();
        } else {
            cfg->wind.profile_points = chance(70) ? below(STRATO_WIND_MAX_PROFILE + 2) : (uint32_t)next_u64();
        }
    }
    /* Turbulence only with a sensible profile of times (see above): never from the fuzzed doubles. */
    if (cfg->wind.turbulence_probability != 0.0 || cfg->wind.turbulence_sigma != 0.0) {
        cfg->wind.turbulence_probability = 0.0;
        cfg->wind.turbulence_sigma = 0.0;
    }
    if (chance(10)) cfg->max_step = any_max_step();
    if (chance(5)) cfg->size = chance(50) ? 1 : cfg->size - 8;
}

/* ---- one call of each kind ---- */

static void call_config_default(void) {
    canary_buf b;
    int controller = chance(50);
    size_t size = chance(80) ? (controller ? sizeof(strato_controller_config) : sizeof(strato_airship_config)) : (size_t)below(1000);
    strato_status s;
    paint(&b);
    if (controller) {
        s = expect(strato_controller_config_default((strato_controller_config *)maybe(b.bytes), size),
                   S_OK | S_NULL | BIT(STRATO_STATUS_VERSION_MISMATCH), "strato_controller_config_default");
        check(s == STRATO_STATUS_OK ? untouched(&b, sizeof(strato_controller_config)) : untouched(&b, 0), "strato_controller_config_default", "out");
    } else {
        s = expect(strato_airship_config_default((strato_airship_config *)maybe(b.bytes), size),
                   S_OK | S_NULL | BIT(STRATO_STATUS_VERSION_MISMATCH), "strato_airship_config_default");
        check(s == STRATO_STATUS_OK ? untouched(&b, sizeof(strato_airship_config)) : untouched(&b, 0),
              "strato_airship_config_default", "out");
    }
}

static void call_sizes(void) {
    const char *v;
    count_void("strato_controller_config_size");
    count_void("strato_airship_config_size");
    count_void("strato_controller_storage_size");
    count_void("strato_airship_storage_size");
    count_void("strato_metrics_storage_size");
    count_void("strato_version");
    count_void("strato_status_message");
    check(strato_controller_config_size() == sizeof(strato_controller_config), "strato_controller_config_size", "value");
    check(strato_airship_config_size() == sizeof(strato_airship_config), "strato_airship_config_size", "value");
    check(strato_controller_storage_size() <= STRATO_CONTROLLER_STORAGE_SIZE, "strato_controller_storage_size", "bound");
    check(strato_airship_storage_size() <= STRATO_AIRSHIP_STORAGE_SIZE, "strato_airship_storage_size", "bound");
    check(strato_metrics_storage_size() <= STRATO_METRICS_STORAGE_SIZE, "strato_metrics_storage_size", "bound");
    v = strato_version();
    check(v != NULL && strlen(v) >= 5, "strato_version", "text");
    v = strato_status_message((int32_t)(chance(50) ? below(120) : next_u64()));
    check(v != NULL && v[0] != '\0', "strato_status_message", "text");
}

/* The memory for an init call: the slot, or too small, or misaligned, or NULL. */
static void *storage_for(void *slot, size_t exact, size_t *size) {
    switch (below(12)) {
    case 0: *size = exact - 1 - below(16); return slot;
    case 1: *size = exact + 8; return (char *)slot + 4; /* misaligned */
    case 2: *size = exact; return NULL;
    default: *size = exact + (chance(50) ? below(64) : 0); return slot;
    }
}

/* A constructor's handle: written on success (then kept in pool[slot]), untouched on failure. */
static void keep(strato_status s, void *out, const void *sentinel, void **pool, int slot, const char *what) {
    if (s == STRATO_STATUS_OK) {
        check(out != sentinel && out != NULL, what, "handle written");
        pool[slot] = out;
    } else {
        check(out == sentinel, what, "*out written on failure");
    }
}
/* A constructor's config error: written only with INVALID_CONFIG, and then it says which field. */
static void check_config_error(strato_status s, const strato_config_error *err, const strato_config_error *before,
                               const char *what) {
    if (s == STRATO_STATUS_INVALID_CONFIG && memcmp(err, before, sizeof *err) != 0) {
        check(strncmp(err->message, "invalid ", 8) == 0 && err->field[0] != '\0', what, "config error text");
    } else {
        check(memcmp(err, before, sizeof *err) == 0, what, "error written without INVALID_CONFIG");
    }
}

static void call_controller_make(void) {
    strato_controller_config cfg;
    strato_config_error err, err_before;
    strato_controller *out = (strato_controller *)&err_before, *sentinel = out;
    int slot = free_slot((void **)ctrls);
    strato_status s;
    int use_init = chance(50) || slot < 0;
    if (slot < 0) return;
    make_controller_config(&cfg);
    memset(&err, CANARY, sizeof err);
    err_before = err;
    if (use_init) {
        size_t size;
        void *mem = storage_for(&ctrl_mem[slot], strato_controller_storage_size(), &size);
        s = expect(strato_controller_init(mem, size, (const strato_controller_config *)maybe(&cfg),
                                          (strato_controller **)maybe(&out), (strato_config_error *)maybe(&err)),
                   S_MAKE | BIT(STRATO_STATUS_BAD_STORAGE), "strato_controller_init");
        if (s == STRATO_STATUS_OK) check((void *)out == (void *)&ctrl_mem[slot], "strato_controller_init", "the handle is the storage");
    } else {
        s = expect(strato_controller_new((const strato_controller_config *)maybe(&cfg), (strato_controller **)maybe(&out),
                                         (strato_config_error *)maybe(&err)),
                   S_MAKE, "strato_controller_new");
    }
    keep(s, out, sentinel, (void **)ctrls, slot, "controller constructor");
    if (s == STRATO_STATUS_OK) ctrl_t[slot] = 0.0;
    check_config_error(s, &err, &err_before, "controller constructor");
}

static void call_airship_make(void) {
    strato_airship_config cfg;
    strato_config_error err, err_before;
    strato_airship *out = (strato_airship *)&err_before, *sentinel = out;
    int slot = free_slot((void **)ships);
    strato_status s;
    if (slot < 0) return;
    make_airship_config(&cfg);
    memset(&err, CANARY, sizeof err);
    err_before = err;
    if (chance(50)) {
        size_t size;
        void *mem = storage_for(&ship_mem[slot], strato_airship_storage_size(), &size);
        s = expect(strato_airship_init(mem, size, (const strato_airship_config *)maybe(&cfg), (strato_airship **)maybe(&out),
                                       (strato_config_error *)maybe(&err)),
                   S_MAKE | BIT(STRATO_STATUS_BAD_STORAGE), "strato_airship_init");
    } else {
        s = expect(strato_airship_new((const strato_airship_config *)maybe(&cfg), (strato_airship **)maybe(&out),
                                      (strato_config_error *)maybe(&err)),
                   S_MAKE, "strato_airship_new");
    }
    keep(s, out, sentinel, (void **)ships, slot, "airship constructor");
    check_config_error(s, &err, &err_before, "airship constructor");
}

static void call_metrics_make(void) {
    strato_metrics_accumulator *out = (strato_metrics_accumulator *)&rng_state, *sentinel = out;
    int slot = free_slot((void **)accs);
    double dt = any_interval();
    strato_status s;
    if (slot < 0) return;
    unsigned which = below(4);
    double rms_from = chance(70) ? unit() * 200.0 : any_double();
    if (which == 0 || which == 1) {
        size_t size;
        void *mem = storage_for(&acc_mem[slot], strato_metrics_storage_size(), &size);
        if (which == 0) {
            s = expect(strato_metrics_init(mem, size, dt, (strato_metrics_accumulator **)maybe(&out)),
                       S_OK | S_NULL | BIT(STRATO_STATUS_INVALID_STEP) | BIT(STRATO_STATUS_BAD_STORAGE), "strato_metrics_init");
        } else {
            s = expect(strato_metrics_init_rms_from(mem, size, dt, rms_from, (strato_metrics_accumulator **)maybe(&out)),
                       S_OK | S_NULL | BIT(STRATO_STATUS_INVALID_STEP) | BIT(STRATO_STATUS_BAD_STORAGE) |
                           BIT(STRATO_STATUS_NON_FINITE_INPUT),
                       "strato_metrics_init_rms_from");
        }
    } else if (which == 2) {
        s = expect(strato_metrics_new(dt, (strato_metrics_accumulator **)maybe(&out)),
                   S_OK | S_NULL | BIT(STRATO_STATUS_INVALID_STEP), "strato_metrics_new");
    } else {
        s = expect(strato_metrics_new_rms_from(dt, rms_from, (strato_metrics_accumulator **)maybe(&out)),
                   S_OK | S_NULL | BIT(STRATO_STATUS_INVALID_STEP) | BIT(STRATO_STATUS_NON_FINITE_INPUT),
                   "strato_metrics_new_rms_from");
    }
    keep(s, out, sentinel, (void **)accs, slot, "metrics constructor");
}

/* The controller's observable state, to compare around a refused call. */
typedef struct {
    double v[3][6];
} estimates;
static estimates estimates_of(const strato_controller *c) {
    estimates e;
    strato_controller_x1_hat(c, e.v[0]);
    strato_controller_x2_hat(c, e.v[1]);
    strato_controller_d_hat(c, e.v[2]);
    return e;
}

static void call_controller(void) {
    int slot;
    strato_controller *c = (strato_controller *)pick((void **)ctrls, &slot);
    canary_buf b;
    double y[6], v[6], w[6], dt = any_interval();
    estimates before, after;
    strato_status s;
    size_t len;
    unsigned which = below(20);
    /* A freshness mask: usually one of the four valid ones, sometimes any bits. */
    uint32_t mask = chance(80) ? (uint32_t)below(4) : (uint32_t)next_u64();
    memset(&before, 0, sizeof before);
    paint(&b);
    any_vec6(y, 1);
    if (c != NULL) before = estimates_of(c);
    switch (which) {
    case 0:
    case 1:
    case 2:
    case 3:
    case 15:
    case 16: {
        double t = slot >= 0 && chance(90) ? ctrl_t[slot] : any_double();
        const uint64_t stepping = S_OK | S_NULL | BIT(STRATO_STATUS_NON_FINITE_INPUT) | BIT(STRATO_STATUS_SINGULAR_ATTITUDE) |
                                  BIT(STRATO_STATUS_DIVERGED);
        if (which < 2) {
            s = expect(strato_controller_step(c, t, (const double *)maybe(y), (double *)maybe(b.bytes)), stepping,
                       "strato_controller_step");
        } else if (which < 4) {
            s = expect(strato_controller_step_at(c, t, dt, (const double *)maybe(y), (double *)maybe(b.bytes)),
                       stepping | BIT(STRATO_STATUS_INVALID_STEP), "strato_controller_step_at");
        } else if (which == 15) {
            s = expect(strato_controller_step_fresh(c, t, (const double *)maybe(y), mask, (double *)maybe(b.bytes)),
                       stepping | BIT(STRATO_STATUS_INVALID_ARGUMENT), "strato_controller_step_fresh");
        } else {
            s = expect(strato_controller_step_fresh_at(c, t, dt, (const double *)maybe(y), mask, (double *)maybe(b.bytes)),
                       stepping | BIT(STRATO_STATUS_INVALID_STEP) | BIT(STRATO_STATUS_INVALID_ARGUMENT),
                       "strato_controller_step_fresh_at");
        }
        check(s != STRATO_STATUS_INVALID_ARGUMENT || mask > STRATO_FRESH_ALL, "strato_controller_step_fresh", "a valid mask refused");
        if (s == STRATO_STATUS_OK) {
            double u[6];
            int i, finite = 1;
            memcpy(u, b.bytes, sizeof u);
            for (i = 0; i < 6; i++) finite = finite && isfinite(u[i]);
            check(finite, "strato_controller_step", "u is finite");
            check(untouched(&b, sizeof u), "strato_controller_step", "wrote past u");
            if (slot >= 0) ctrl_t[slot] = t + (which < 2 || which == 15 ? 1e-2 : dt);
        } else {
            check(untouched(&b, 0), "strato_controller_step", "u written on failure");
            if (c != NULL) {
                after = estimates_of(c);
                check(memcmp(&before, &after, sizeof before) == 0, "strato_controller_step", "state changed by a refusal");
            }
        }
        return;
    }
    case 4:
        s = expect(strato_controller_reset(c), S_OK | S_NULL, "strato_controller_reset");
        return;
    case 5:
        s = expect(strato_controller_tracking_error(c, any_double(), (const double *)maybe(y), (double *)maybe(b.bytes)),
                   S_OK | S_NULL | BIT(STRATO_STATUS_NON_FINITE_INPUT), "strato_controller_tracking_error");
        check(untouched(&b, s == STRATO_STATUS_OK ? 6 * sizeof(double) : 0), "strato_controller_tracking_error", "out");
        return;
    case 6:
        any_vec6(v, chance(50));
        any_vec6(w, 0);
        s = expect(strato_controller_set_reference(c, (const double *)maybe(y), (const double *)maybe(v), (const double *)maybe(w)),
                   S_OK | S_NULL | BIT(STRATO_STATUS_NON_FINITE_INPUT) | BIT(STRATO_STATUS_REFERENCE_NOT_EXTERNAL),
                   "strato_controller_set_reference");
        if (s != STRATO_STATUS_OK && c != NULL) {
            after = estimates_of(c);
            check(memcmp(&before, &after, sizeof before) == 0, "strato_controller_set_reference", "state changed by a refusal");
        }
        return;
    case 7:
    case 8:
    case 9:
    case 10: {
        static strato_status (*const read[7])(const strato_controller *, double *) = {
            strato_controller_x1_hat, strato_controller_x2_hat, strato_controller_d_hat, strato_controller_e1,
            strato_controller_s,      strato_controller_u_raw,  strato_controller_u};
        static const char *const names[7] = {"strato_controller_x1_hat", "strato_controller_x2_hat", "strato_controller_d_hat",
                                             "strato_controller_e1",     "strato_controller_s",      "strato_controller_u_raw",
                                             "strato_controller_u"};
        unsigned k = below(7);
        s = expect(read[k](c, (double *)maybe(b.bytes)), S_OK | S_NULL | (k >= 3 ? BIT(STRATO_STATUS_NO_SAMPLE) : 0), names[k]);
        check(untouched(&b, s == STRATO_STATUS_OK ? 6 * sizeof(double) : 0), names[k], "out");
        return;
    }
    case 11:
        s = expect(strato_controller_restarted(c, (int32_t *)maybe(b.bytes)), S_OK | S_NULL | BIT(STRATO_STATUS_NO_SAMPLE),
                   "strato_controller_restarted");
        if (s == STRATO_STATUS_OK) {
            int32_t r;
            memcpy(&r, b.bytes, sizeof r);
            check(r == 0 || r == 1, "strato_controller_restarted", "0 or 1");
        }
        check(untouched(&b, s == STRATO_STATUS_OK ? sizeof(int32_t) : 0), "strato_controller_restarted", "out");
        return;
    case 12:
        s = expect(strato_controller_max_sample_time(c, (double *)maybe(b.bytes)), S_OK | S_NULL, "strato_controller_max_sample_time");
        check(untouched(&b, s == STRATO_STATUS_OK ? sizeof(double) : 0), "strato_controller_max_sample_time", "out");
        return;
    case 13:
    case 14:
        len = chance(10) ? 0 : below(600);
        if (which == 13) {
            expect_text(strato_controller_sampling_advice(c, chance(50) ? dt : any_double(), (char *)maybe(b.bytes), len),
                        S_OK | S_NULL | BIT(STRATO_STATUS_INVALID_STEP), "strato_controller_sampling_advice", &b, len);
        } else {
            expect_text(strato_controller_last_error(c, (char *)maybe(b.bytes), len), S_OK | S_NULL, "strato_controller_last_error",
                        &b, len);
        }
        return;
    case 17: {
        /* The observer-gains report: a size of another version, a bad sample time. */
        size_t size = chance(85) ? sizeof(strato_observer_gains) : (size_t)below(1000);
        double h = chance(70) ? (chance(50) ? 1e-2 : 0.1) : any_double();
        s = expect(strato_controller_observer_gains(c, h, (strato_observer_gains *)maybe(b.bytes), size),
                   S_OK | S_NULL | BIT(STRATO_STATUS_VERSION_MISMATCH) | BIT(STRATO_STATUS_INVALID_STEP),
                   "strato_controller_observer_gains");
        check(untouched(&b, s == STRATO_STATUS_OK ? sizeof(strato_observer_gains) : 0), "strato_controller_observer_gains", "out");
        if (s == STRATO_STATUS_OK) {
            strato_observer_gains g;
            int i, finite = 1;
            memcpy(&g, b.bytes, sizeof g);
            for (i = 0; i < 6; i++) finite = finite && isfinite(g.l1[i]) && isfinite(g.l2[i]) && isfinite(g.l3[i]);
            check(finite && g.sample_time == h, "strato_controller_observer_gains", "finite gains at the asked T");
        }
        return;
    }
    default:
        RELEASE(strato_controller_free, c, ctrls, slot);
        return;
    }
}

static void call_airship(void) {
    int slot;
    strato_airship *a = (strato_airship *)pick((void **)ships, &slot);
    canary_buf b;
    double u[6], x_before[6], nu_before[6], x_after[6], nu_after[6];
    strato_status s;
    size_t len;
    unsigned which = below(11);
    paint(&b);
    if (a != NULL) {
        strato_airship_x1(a, x_before);
        strato_airship_nu(a, nu_before);
    }
    switch (which) {
    case 0:
    case 1:
    case 2: {
        int i;
        for (i = 0; i < 6; i++) u[i] = chance(90) ? (unit() - 0.5) * 1e4 : any_double();
        s = expect(strato_airship_step(a, chance(90) ? unit() * 200.0 : any_double(), (const double *)maybe(u), any_interval()),
                   S_OK | S_NULL | BIT(STRATO_STATUS_NON_FINITE_INPUT) | BIT(STRATO_STATUS_INVALID_STEP) |
                       BIT(STRATO_STATUS_SINGULAR_ATTITUDE) | BIT(STRATO_STATUS_DIVERGED),
                   "strato_airship_step");
        if (s != STRATO_STATUS_OK && a != NULL) {
            strato_airship_x1(a, x_after);
            strato_airship_nu(a, nu_after);
            check(memcmp(x_before, x_after, sizeof x_after) == 0 && memcmp(nu_before, nu_after, sizeof nu_after) == 0,
                  "strato_airship_step", "state changed by a refusal");
        }
        return;
    }
    case 3:
        s = expect(strato_airship_reset(a), S_OK | S_NULL, "strato_airship_reset");
        return;
    case 4:
        any_vec6(u, 0);
        s = expect(strato_airship_set_extra_disturbance(a, (const double *)maybe(u)), S_OK | S_NULL | BIT(STRATO_STATUS_NON_FINITE_INPUT),
                   "strato_airship_set_extra_disturbance");
        return;
    case 5: {
        static strato_status (*const read[3])(const strato_airship *, double *) = {strato_airship_x1, strato_airship_nu, strato_airship_x2};
        static const char *const names[3] = {"strato_airship_x1", "strato_airship_nu", "strato_airship_x2"};
        unsigned k = below(3);
        s = expect(read[k](a, (double *)maybe(b.bytes)), S_OK | S_NULL | (k == 2 ? BIT(STRATO_STATUS_SINGULAR_ATTITUDE) : 0), names[k]);
        check(untouched(&b, s == STRATO_STATUS_OK ? 6 * sizeof(double) : 0), names[k], "out");
        return;
    }
    case 6:
        len = chance(10) ? 0 : below(600);
        expect_text(strato_airship_last_error(a, (char *)maybe(b.bytes), len), S_OK | S_NULL, "strato_airship_last_error", &b, len);
        return;
    case 7: {
        unsigned k;
        for (k = 0; k < 3; k++) u[k] = chance(80) ? (unit() - 0.5) * 40.0 : any_double();
        if (chance(20)) u[below(3)] = chance(50) ? NAN : -INFINITY;
        s = expect(strato_airship_set_wind(a, (const double *)maybe(u)), S_OK | S_NULL | BIT(STRATO_STATUS_NON_FINITE_INPUT),
                   "strato_airship_set_wind");
        return;
    }
    case 8: {
        static strato_status (*const read[2])(const strato_airship *, double, double *) = {strato_airship_air_data,
                                                                                            strato_airship_wind};
        static const char *const names[2] = {"strato_airship_air_data", "strato_airship_wind"};
        unsigned k = below(2);
        s = expect(read[k](a, chance(80) ? unit() * 200.0 : any_double(), (double *)maybe(b.bytes)),
                   S_OK | S_NULL | BIT(STRATO_STATUS_NON_FINITE_INPUT) | BIT(STRATO_STATUS_SINGULAR_ATTITUDE), names[k]);
        check(untouched(&b, s == STRATO_STATUS_OK ? 3 * sizeof(double) : 0), names[k], "out");
        return;
    }
    default:
        RELEASE(strato_airship_free, a, ships, slot);
        return;
    }
}

static void call_metrics(void) {
    int slot;
    strato_metrics_accumulator *m = (strato_metrics_accumulator *)pick((void **)accs, &slot);
    canary_buf b;
    double e[6], u[6];
    strato_status s;
    unsigned which = below(6);
    paint(&b);
    any_vec6(e, chance(70));
    any_vec6(u, chance(70));
    if (chance(70)) memset(e, 0, sizeof e);
    switch (which) {
    case 0:
        s = expect(strato_metrics_record(m, chance(80) ? unit() * 200 : any_double(), (const double *)maybe(e), (const double *)maybe(u)),
                   S_OK | S_NULL | BIT(STRATO_STATUS_NON_FINITE_INPUT), "strato_metrics_record");
        return;
    case 1:
        s = expect(strato_metrics_record_over(m, chance(80) ? unit() * 200 : any_double(), any_interval(), (const double *)maybe(e),
                                              (const double *)maybe(u)),
                   S_OK | S_NULL | BIT(STRATO_STATUS_NON_FINITE_INPUT) | BIT(STRATO_STATUS_INVALID_STEP), "strato_metrics_record_over");
        return;
    case 2:
    case 3:
        s = expect(strato_metrics_finish(m, chance(80) ? unit() * 200 : any_double(), (const double *)maybe(e),
                                         (strato_metrics *)maybe(b.bytes)),
                   S_OK | S_NULL | BIT(STRATO_STATUS_NON_FINITE_INPUT), "strato_metrics_finish");
        check(untouched(&b, s == STRATO_STATUS_OK ? sizeof(strato_metrics) : 0), "strato_metrics_finish", "out");
        return;
    default:
        RELEASE(strato_metrics_free, m, accs, slot);
        return;
    }
}

static void call_preset(void) {
    static const char *const names[6] = {"strato80", "haa230", "", "zeppelin", "STRATO80", "strato80 "};
    canary_buf b;
    strato_status s;
    paint(&b);
    s = expect(strato_model_preset(chance(10) ? NULL : names[below(6)], (strato_model_params *)maybe(b.bytes)),
               S_OK | S_NULL | BIT(STRATO_STATUS_UNKNOWN_NAME), "strato_model_preset");
    check(untouched(&b, s == STRATO_STATUS_OK ? sizeof(strato_model_params) : 0), "strato_model_preset", "out");
}

static void release_all(void) {
    int i;
    for (i = 0; i < MAX_HANDLES; i++) {
        strato_controller_free(ctrls[i]);
        strato_airship_free(ships[i]);
        strato_metrics_free(accs[i]);
        ctrls[i] = NULL;
        ships[i] = NULL;
        accs[i] = NULL;
    }
}

int main(int argc, char **argv) {
    long sequences = argc > 1 ? atol(argv[1]) : 10000, n;
    int i;
    rng_state = argc > 2 ? strtoull(argv[2], NULL, 10) : 20261216;
    for (n = 0; n < sequences; n++) {
        unsigned k, length = 1 + below(60);
        for (k = 0; k < length; k++) {
            switch (below(12)) {
            case 0: call_config_default(); break;
            case 1: call_sizes(); break;
            case 2: call_controller_make(); break;
            case 3: call_airship_make(); break;
            case 4: call_metrics_make(); break;
            case 5: call_preset(); break;
            case 6:
            case 7:
            case 8: call_controller(); break;
            case 9:
            case 10: call_airship(); break;
            default: call_metrics(); break;
            }
        }
        release_all();
    }
    printf("fuzz_api: %ld sequences, %ld calls, %d functions:", sequences, calls, tally_count);
    for (i = 0; i < tally_count; i++) {
        int bit, first = 1;
        printf("%s %s %ld [", i ? "," : "", tallies[i].name, tallies[i].count);
        for (bit = 0; bit < 63; bit++)
            if (tallies[i].seen & (1ULL << bit)) printf(first ? "%d" : " %d", bit), first = 0;
        printf("]");
    }
    printf("\n");
    /* Every exported function was called, and each returned OK at least once: the sequences
     * reach past the argument checks. */
    check(tally_count == 53, "fuzz_api", "not every one of the 53 exported functions was called");
    for (i = 0; i < tally_count; i++) check((tallies[i].seen & 1) != 0, tallies[i].name, "never succeeded");
    printf("fuzz_api: %ld failed checks\n", failures);
    return failures == 0 ? 0 : 1;
}
