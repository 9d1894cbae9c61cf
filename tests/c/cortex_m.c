/*
 * cortex_m.c: the bare-metal library on a Cortex-M4F, under QEMU's mps2-an386 machine. A
 * freestanding program (no C library, no heap: its own vector table, start-up and semihosting
 * output) that links the thumbv7em-none-eabihf libstrato.a and
 *   - runs the closed loop of closed_loop.c (100 Hz, 200 s) for both laws and both observers,
 *     with the controller, the airship and the metrics in static storage, and prints the same
 *     "bits" object (every final double and the digest of every y and u), which run.sh compares
 *     with the x86_64 run bit for bit;
 *   - measures the deepest stack of strato_controller_step on the target by painting: the
 *     measurements of the run are replayed into a second controller with the free stack filled
 *     with a pattern, and the depth is how much of it was overwritten, less the same replay
 *     around an empty function.
 * The exit status (semihosting) is 0 when every run completed. The command line (QEMU's
 * -append) gives the duration of each run in seconds (default 200) and whether to measure the
 * stack (1, the default, or 0): the emulated soft-float doubles make a 200 s run take minutes.
 */
#define STRATO_NO_STD
#include "strato.h"
#include "trace.h"

#include <stddef.h>
#include <stdint.h>

#define DT 0.01
#define SAMPLES 20000 /* at most: 200 s at 100 Hz */
#define PAINT 0xA5A5A5A5u

extern uint32_t __bss_start, __bss_end, __stack_top;
int main(void);

/* ---- start-up, faults, semihosting ---- */

static int semihost(int op, const void *arg) {
    register int r0 __asm__("r0") = op;
    register const void *r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}
static void put(const char *s) { semihost(0x04, s); } /* SYS_WRITE0 */
static void stop(int ok) {
    /* SYS_EXIT: ADP_Stopped_ApplicationExit is exit status 0, anything else 1. */
    semihost(0x18, (const void *)(uintptr_t)(ok ? 0x20026 : 0x20024));
    for (;;) {
    }
}

void reset_handler(void);
void cortex_m_fault(void);
void reset_handler(void) {
    uint32_t *p;
    /* Full access to the FPU (CP10, CP11) before any floating-point instruction runs. */
    *(volatile uint32_t *)0xE000ED88u |= 0xFu << 20;
    __asm__ volatile("dsb\n\tisb" ::: "memory");
    for (p = &__bss_start; p < &__bss_end; p++) *p = 0;
    stop(main() == 0);
}
void cortex_m_fault(void) {
    put("cortex_m: fault (a trap: a panic in the library, or a bad access)\n");
    stop(0);
}
/* The vector table: the initial stack pointer, then reset, NMI, HardFault, MemManage,
 * BusFault, UsageFault (the linker sets the Thumb bit of the handlers' addresses). */
__asm__(".section .vectors, \"a\", %progbits\n"
        ".word __stack_top, reset_handler, cortex_m_fault, cortex_m_fault, cortex_m_fault, cortex_m_fault, cortex_m_fault\n"
        ".text\n");

/* ---- output ---- */

static char line[1024];
static size_t at;
static void emit(const char *s) {
    while (*s && at + 1 < sizeof line) line[at++] = *s++;
}
static void flush(void) {
    line[at] = '\0';
    put(line);
    at = 0;
}
static void emit_hex64(uint64_t v) {
    static const char digits[] = "0123456789abcdef";
    char buf[17];
    int i;
    for (i = 15; i >= 0; i--, v >>= 4) buf[i] = digits[v & 15];
    buf[16] = '\0';
    emit(buf);
}
static void emit_uint(uint32_t v) {
    char buf[11];
    int i = 10;
    buf[i] = '\0';
    do buf[--i] = (char)('0' + v % 10), v /= 10;
    while (v != 0);
    emit(buf + i);
}
static uint64_t bits_of(double x) {
    uint64_t b;
    __builtin_memcpy(&b, &x, sizeof b);
    return b;
}
static void emit_bits(const char *key, const double *v, int n, int last) {
    int i;
    emit("\"");
    emit(key);
    emit("\": [");
    for (i = 0; i < n; i++) {
        emit("\"");
        emit_hex64(bits_of(v[i]));
        emit(i + 1 < n ? "\", " : "\"]");
    }
    if (!last) emit(", ");
}

/* ---- the closed loop ---- */

static strato_controller_storage ctrl_memory, replay_memory;
static strato_airship_storage ship_memory;
static strato_metrics_storage acc_memory;
static double ys[SAMPLES][6], ts[SAMPLES];
static int samples = SAMPLES;

static int make_controller(void *memory, int law, int observer, strato_controller **c) {
    strato_controller_config cfg;
    if (strato_controller_config_default(&cfg, sizeof cfg) != STRATO_STATUS_OK) return 0;
    cfg.law = law;
    cfg.observer = observer;
    cfg.sample_time = DT;
    return strato_controller_init(memory, sizeof ctrl_memory, &cfg, c, NULL) == STRATO_STATUS_OK;
}

/* The loop of closed_loop.c; prints `run LAW OBSERVER {"bits": {...}}`. */
static int closed_loop(int law, int observer) {
    strato_controller *c = NULL;
    strato_airship *a = NULL;
    strato_metrics_accumulator *m = NULL;
    strato_airship_config acfg;
    strato_metrics r;
    double y[6], u[6] = {0}, e[6], x2_hat[6], t = 0.0;
    uint64_t trace = TRACE_START;
    int k;
    if (!make_controller(&ctrl_memory, law, observer, &c) || strato_airship_config_default(&acfg, sizeof acfg) != STRATO_STATUS_OK ||
        strato_airship_init(&ship_memory, sizeof ship_memory, &acfg, &a, NULL) != STRATO_STATUS_OK ||
        strato_metrics_init(&acc_memory, sizeof acc_memory, DT, &m) != STRATO_STATUS_OK)
        return 0;
    for (k = 0; k < samples; k++) {
        if (strato_airship_x1(a, y) != STRATO_STATUS_OK || strato_controller_step(c, t, y, u) != STRATO_STATUS_OK ||
            strato_controller_e1(c, e) != STRATO_STATUS_OK || strato_metrics_record(m, t, e, u) != STRATO_STATUS_OK ||
            strato_airship_step(a, t, u, DT) != STRATO_STATUS_OK)
            return 0;
        __builtin_memcpy(ys[k], y, sizeof y);
        ts[k] = t;
        trace = digest(digest(trace, y), u);
        t += DT;
    }
    if (strato_airship_x1(a, y) != STRATO_STATUS_OK || strato_controller_tracking_error(c, t, y, e) != STRATO_STATUS_OK ||
        strato_metrics_finish(m, t, e, &r) != STRATO_STATUS_OK || strato_controller_x2_hat(c, x2_hat) != STRATO_STATUS_OK)
        return 0;
    {
        const double scalars[8] = {r.iae_pos, r.iae_att, r.itae_pos, r.itae_att, r.ise_force, r.ise_torque, r.settle_1m, r.settle_0p1m};
        emit("run ");
        emit(law == STRATO_LAW_BSMC ? "bsmc " : "bnftsmc ");
        emit(observer == STRATO_OBSERVER_ESO ? "eso " : "discrete ");
        emit("{\"bits\": {");
        emit_bits("scalars", scalars, 8, 0);
        emit_bits("final_error", r.final_error, 6, 0);
        emit_bits("peak_u", r.peak_u, 6, 0);
        emit_bits("tv_u", r.tv_u, 6, 0);
        emit_bits("x1", y, 6, 0);
        emit_bits("x2_hat", x2_hat, 6, 0);
        emit_bits("u", u, 6, 0);
        emit("\"trace\": \"");
        emit_hex64(trace);
        emit("\"}}\n");
        flush();
    }
    strato_metrics_free(m);
    strato_airship_free(a);
    strato_controller_free(c);
    return 1;
}

/* ---- stack painting ---- */

static uint32_t *const stack_limit = &__bss_end;

/* Fills the free stack below this function's frame (less a margin) with the pattern. */
__attribute__((noinline)) static void paint(void) {
    volatile uint32_t here = 0;
    uint32_t *p;
    for (p = stack_limit; p < (uint32_t *)&here - 64; p++) *p = PAINT;
}
/* Bytes between the top of the stack and the deepest word overwritten since paint(). */
static uint32_t used(void) {
    const uint32_t *p = stack_limit;
    while (*p == PAINT) p++;
    return (uint32_t)((const char *)&__stack_top - (const char *)p);
}

static strato_status no_step(strato_controller *c, double t, const double *y, double *u) {
    (void)c, (void)t, (void)y, (void)u;
    return STRATO_STATUS_OK;
}
static strato_status (*volatile step_fn)(strato_controller *, double, const double *, double *);

__attribute__((noinline)) static uint32_t replay_depth(strato_controller *c) {
    double u[6];
    int k;
    paint();
    for (k = 0; k < samples; k++) step_fn(c, ts[k], ys[k], u);
    return used();
}

static int stack_figure(int law, int observer) {
    strato_controller *c = NULL;
    uint32_t base, with_step;
    step_fn = no_step;
    if (!make_controller(&replay_memory, law, observer, &c)) return 0;
    base = replay_depth(c);
    step_fn = strato_controller_step;
    with_step = replay_depth(c);
    strato_controller_free(c);
    emit("stack ");
    emit(law == STRATO_LAW_BSMC ? "bsmc " : "bnftsmc ");
    emit(observer == STRATO_OBSERVER_ESO ? "eso" : "discrete");
    emit(": strato_controller_step ");
    emit_uint(with_step - base);
    emit(" B (");
    emit_uint((uint32_t)samples);
    emit(" samples replayed; strato_controller_storage_size() ");
    emit_uint((uint32_t)strato_controller_storage_size());
    emit(" B)\n");
    flush();
    return 1;
}

/* The command line: "IMAGE SECONDS [STACK]". */
static void arguments(int *seconds, int *stack) {
    static char cmdline[128];
    struct {
        char *buffer;
        int length;
    } block = {cmdline, (int)sizeof cmdline - 1};
    const char *p = cmdline;
    int n = 0;
    if (semihost(0x15, &block) != 0) return; /* SYS_GET_CMDLINE */
    cmdline[block.length] = '\0';
    /* QEMU puts the image's name first. */
    while (*p != '\0' && *p != ' ') p++;
    while (*p == ' ') p++;
    if (*p < '0' || *p > '9') return;
    while (*p >= '0' && *p <= '9') n = n * 10 + (*p++ - '0');
    *seconds = n;
    while (*p == ' ') p++;
    if (*p == '0') *stack = 0;
}

int main(void) {
    static const int laws[2] = {STRATO_LAW_BNFTSMC, STRATO_LAW_BSMC};
    static const int observers[2] = {STRATO_OBSERVER_DISCRETE, STRATO_OBSERVER_ESO};
    int l, o, seconds = 200, stack = 1;
    arguments(&seconds, &stack);
    if (seconds < 1 || seconds * 100 > SAMPLES) return 1;
    samples = seconds * 100;
    put("cortex_m: libstrato ");
    put(strato_version());
    put(" on a Cortex-M4F (mps2-an386)\n");
    for (l = 0; l < 2; l++)
        for (o = 0; o < 2; o++) {
            if (!closed_loop(laws[l], observers[o])) {
                put("cortex_m: the closed loop was refused\n");
                return 1;
            }
            /* The replay needs the measurements of the run just made. */
            if (stack && !stack_figure(laws[l], observers[o])) return 1;
        }
    return 0;
}
