// closed_loop.cpp: the paper's closed loop at 100 Hz for 200 s through the C++ wrapper
// (ffi/include/strato.hpp): RAII handles, std::array in and out, statuses (or exceptions, built
// with -DSTRATO_HPP_EXCEPTIONS=1). Prints the same "bits" JSON as closed_loop.c, which run.sh
// compares bit for bit: the wrapper only forwards. It also counts every operator new of the
// program: the loop must make none (the wrapper adds no allocation to the step).
// Usage: closed_loop_cpp [duration_s] [bnftsmc|bsmc] [sample_time_s] [discrete|eso]
#include "strato.hpp"
#include "trace.h"

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>
#include <utility>

namespace {

std::size_t allocations = 0;

void print_bits(const char *key, const double *v, int n, bool last) {
    std::printf("\"%s\": [", key);
    for (int i = 0; i < n; i++) {
        std::uint64_t b;
        std::memcpy(&b, &v[i], sizeof b);
        std::printf("\"%016" PRIx64 "\"%s", b, i + 1 < n ? ", " : "]");
    }
    std::printf(last ? "" : ", ");
}

int fail(const char *what, strato::Status s) {
    std::fprintf(stderr, "closed_loop_cpp: %s: %s\n", what, s.message());
    return 1;
}

// Handles move and free themselves; an empty (moved-from) one refuses every call.
int check_handles(const strato::ControllerConfig &cfg) {
    strato::Controller a;
    strato::Status s = strato::Controller::create(cfg, a);
    if (!s) return fail("create", s);
    strato::Controller b = std::move(a);
    const strato::Vec6 y{-40.0, 460.0, -19960.0, 0.0, 0.0, 0.0};
    strato::Vec6 u{};
    if (a || !b) return fail("move", strato::Status());
#if STRATO_HPP_EXCEPTIONS
    try {
        (void)a.step(0.0, y, u);
        return fail("a moved-from handle did not throw", strato::Status());
    } catch (const strato::Error &e) {
        if (e.status() != STRATO_STATUS_NULL_ARGUMENT) return fail("moved-from handle", e.status());
    }
#else
    if (a.step(0.0, y, u) != STRATO_STATUS_NULL_ARGUMENT) return fail("moved-from handle", strato::Status());
#endif
    s = b.step(0.0, y, u);
    if (!s) return fail("step after move", s);
    b = strato::Controller();  // frees the controller
    return b ? 1 : 0;
}

// A bad gain: refused with core's words, as a status or as an exception.
int check_refusal(strato::ControllerConfig cfg) {
    cfg.k2 = 2.5;
    strato::Controller c;
    const char *expected = "invalid k2 = 2.5: allowed 1 < k2 < 2";
#if STRATO_HPP_EXCEPTIONS
    try {
        strato::Controller thrown(cfg);
        return fail("k2 = 2.5 did not throw", strato::Status());
    } catch (const strato::Error &e) {
        if (e.status() != STRATO_STATUS_INVALID_CONFIG || std::strcmp(e.what(), expected) != 0)
            return fail(e.what(), e.status());
    }
#else
    strato::ConfigError err{};
    const strato::Status s = strato::Controller::create(cfg, c, &err);
    if (s != STRATO_STATUS_INVALID_CONFIG || std::strcmp(err.message, expected) != 0 || c) return fail(err.message, s);
#endif
    return 0;
}

// The sensor calls: a fresh step with every group new is step(); a mask with other bits is
// refused (as a status or an exception) naming fresh_mask; the observer report of a declared
// noise marks its channels.
int check_sensors(strato::ControllerConfig cfg) {
    cfg.measurement_noise[0] = cfg.measurement_noise[1] = cfg.measurement_noise[2] = 0.02;
    strato::Controller a, b;
    strato::Status s = strato::Controller::create(cfg, a);
    if (!s || !(s = strato::Controller::create(cfg, b))) return fail("create with declared noise", s);
    const strato::Vec6 y{-40.0, 460.0, -19960.0, 0.0, 0.0, 0.0};
    strato::Vec6 u{}, v{};
    if (!(s = a.step_fresh(0.0, y, STRATO_FRESH_ALL, u)) || !(s = b.step(0.0, y, v)) || u != v)
        return fail("step_fresh(STRATO_FRESH_ALL) is step", s);
    if (!(s = a.step_fresh_at(cfg.sample_time, cfg.sample_time, y, STRATO_FRESH_ATTITUDE, u))) return fail("step_fresh_at", s);
#if STRATO_HPP_EXCEPTIONS
    try {
        (void)a.step_fresh(0.0, y, 4u, u);
        return fail("a bad mask did not throw", strato::Status());
    } catch (const strato::Error &e) {
        if (e.status() != STRATO_STATUS_INVALID_ARGUMENT || std::strstr(e.what(), "fresh_mask = 0x4") == nullptr)
            return fail(e.what(), e.status());
    }
#else
    if (a.step_fresh(0.0, y, 4u, u) != STRATO_STATUS_INVALID_ARGUMENT
        || std::strstr(a.last_error().data(), "fresh_mask = 0x4") == nullptr)
        return fail("a bad mask", strato::Status());
#endif
    strato::ObserverGains g{};
    if (!(s = a.observer_gains(0.1, g)) || g.declared[0] != 1 || g.declared[3] != 0) return fail("observer_gains", s);
    return 0;
}

// The wind calls: a held wind is the wind at the airship and changes its air data; a NaN
// component is refused (as a status or an exception) and keeps the held wind.
int check_wind(const strato::AirshipConfig &cfg) {
    strato::Airship ship;
    strato::Status s = strato::Airship::create(cfg, ship);
    const strato::Vec3 w{3.0, -8.0, 0.25}, bad{0.0, NAN, 0.0};
    strato::Vec3 still{}, air{}, at{};
    if (!s || !(s = ship.air_data(0.0, still)) || !(s = ship.set_wind(w))) return fail("set_wind", s);
#if STRATO_HPP_EXCEPTIONS
    try {
        (void)ship.set_wind(bad);
        return fail("a NaN wind did not throw", strato::Status());
    } catch (const strato::Error &e) {
        if (e.status() != STRATO_STATUS_NON_FINITE_INPUT) return fail(e.what(), e.status());
    }
#else
    if (ship.set_wind(bad) != STRATO_STATUS_NON_FINITE_INPUT) return fail("a NaN wind", strato::Status());
#endif
    if (!(s = ship.wind(0.0, at)) || at != w) return fail("the held wind is the wind at the airship", s);
    if (!(s = ship.air_data(0.0, air)) || air[0] == still[0]) return fail("the wind changes the airspeed", s);
    return 0;
}

}  // namespace

// Counting replacements of the global allocation functions (the nothrow and array forms call
// these).
void *operator new(std::size_t n) {
    allocations++;
    if (void *p = std::malloc(n != 0 ? n : 1)) return p;
    throw std::bad_alloc();
}
void operator delete(void *p) noexcept { std::free(p); }
void operator delete(void *p, std::size_t) noexcept { std::free(p); }

int main(int argc, char **argv) {
    const double duration = argc > 1 ? std::atof(argv[1]) : 200.0;
    const bool bsmc = argc > 2 && std::strcmp(argv[2], "bsmc") == 0;
    const double dt = argc > 3 ? std::atof(argv[3]) : 0.01;
    const bool eso = argc > 4 && std::strcmp(argv[4], "eso") == 0;

    strato::ControllerConfig cfg{};
    strato::AirshipConfig plant_cfg{};
    strato::Status s = strato::default_config(cfg);
    if (!s) return fail("controller config", s);
    cfg.law = bsmc ? STRATO_LAW_BSMC : STRATO_LAW_BNFTSMC;
    cfg.observer = eso ? STRATO_OBSERVER_ESO : STRATO_OBSERVER_DISCRETE;
    cfg.sample_time = dt;
    if (check_handles(cfg) != 0 || check_refusal(cfg) != 0 || check_sensors(cfg) != 0) return 1;
    if (!(s = strato::default_config(plant_cfg))) return fail("airship config", s);
    if (check_wind(plant_cfg) != 0) return 1;

    strato::Controller ctrl;
    strato::Airship ship;
    strato::Metrics metrics;
    if (!(s = strato::Controller::create(cfg, ctrl))) return fail("controller", s);
    if (!(s = strato::Airship::create(plant_cfg, ship))) return fail("airship", s);
    if (!(s = strato::Metrics::create(dt, metrics))) return fail("metrics", s);

    strato::Vec6 y{}, u{}, e{};
    double t = 0.0;
    std::uint64_t trace = TRACE_START;
    const long steps = static_cast<long>(std::floor(duration / dt + 0.5));
    const std::size_t before = allocations;
    for (long k = 0; k < steps; k++) {
        (void)ship.x1(y);
        if (!(s = ctrl.step(t, y, u))) {
            std::fprintf(stderr, "closed_loop_cpp: t = %g s: %s: %s\n", t, s.message(), ctrl.last_error().data());
            return 1;
        }
        (void)ctrl.e1(e);
        (void)metrics.record(t, e, u);
        if (!(s = ship.step(t, u, dt))) return fail(ship.last_error().data(), s);
        trace = digest(digest(trace, y.data()), u.data());
        t += dt;
    }
    const std::size_t in_loop = allocations - before;

    strato::Vec6 x2_hat{};
    strato::MetricsResult m{};
    (void)ship.x1(y);
    if (!(s = ctrl.tracking_error(t, y, e)) || !(s = metrics.finish(t, e, m)) || !(s = ctrl.x2_hat(x2_hat)))
        return fail("final values", s);
    const double scalars[8] = {m.iae_pos, m.iae_att, m.itae_pos, m.itae_att, m.ise_force, m.ise_torque, m.settle_1m, m.settle_0p1m};
    std::printf("{\"final_position_error\": %.17g, \"allocations_in_loop\": %zu, \"bits\": {",
                std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]), in_loop);
    print_bits("scalars", scalars, 8, false);
    print_bits("final_error", m.final_error, 6, false);
    print_bits("peak_u", m.peak_u, 6, false);
    print_bits("tv_u", m.tv_u, 6, false);
    print_bits("x1", y.data(), 6, false);
    print_bits("x2_hat", x2_hat.data(), 6, false);
    print_bits("u", u.data(), 6, false);
    std::printf("\"trace\": \"%016" PRIx64 "\"}}\n", trace);
    if (in_loop != 0) {
        std::fprintf(stderr, "closed_loop_cpp: the loop allocated %zu times\n", in_loop);
        return 1;
    }
    return 0;
}
