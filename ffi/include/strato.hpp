// strato.hpp: a header-only C++17 wrapper over strato.h (the C ABI of Strato).
//
// - RAII handles: strato::Controller, strato::Airship and strato::Metrics own their C handle,
//   release it in their destructor, move, and do not copy.
// - Six-vectors are std::array<double, 6> (strato::Vec6), in and out; winds and air data are
//   std::array<double, 3> (strato::Vec3).
// - Errors: every fallible call returns a strato::Status (the C status with its message). Define
//   STRATO_HPP_EXCEPTIONS to 1 before including this header to have a failed call throw
//   strato::Error (with the handle's explanation) instead; the constructors that take a config
//   exist only then.
// - Nothing here allocates: the wrapper forwards to the C functions, which do not allocate in
//   the step (handles come from the library's heap with create(), or from the caller's storage
//   with create_in(), the only kind with STRATO_NO_STD).
// The C header's rules hold unchanged: configs start from their defaults (their size field is
// checked), handles are not thread-safe, and a moved-from handle is empty (its calls return
// STRATO_STATUS_NULL_ARGUMENT).
#ifndef STRATO_HPP
#define STRATO_HPP

#include "strato.h"

#include <array>
#include <cstddef>
#include <utility>

#ifndef STRATO_HPP_EXCEPTIONS
#define STRATO_HPP_EXCEPTIONS 0
#endif

#if STRATO_HPP_EXCEPTIONS
#if !defined(__cpp_exceptions) && !defined(__EXCEPTIONS)
#error "STRATO_HPP_EXCEPTIONS needs exceptions enabled"
#endif
#include <exception>
#define STRATO_HPP_NOEXCEPT
#else
#define STRATO_HPP_NOEXCEPT noexcept
#endif

namespace strato {

/// Six doubles: x, y, z, phi, theta, psi (or forces then torques).
using Vec6 = std::array<double, 6>;
/// Three doubles: a wind (north, east, down) or the air data (airspeed, alpha, beta).
using Vec3 = std::array<double, 3>;
using ControllerConfig = strato_controller_config;
using AirshipConfig = strato_airship_config;
using ConfigError = strato_config_error;
using MetricsResult = strato_metrics;
using ObserverGains = strato_observer_gains;
/// Room for any message of last_error (256 bytes always suffice) and sampling_advice (512).
using ErrorText = std::array<char, 256>;
using AdviceText = std::array<char, 512>;

/// The outcome of a call (check it: a refused call changed nothing and wrote no output).
class [[nodiscard]] Status {
public:
    constexpr Status() noexcept = default;
    constexpr explicit Status(strato_status code) noexcept : code_(code) {}
    constexpr strato_status code() const noexcept { return code_; }
    constexpr bool ok() const noexcept { return code_ == STRATO_STATUS_OK; }
    constexpr explicit operator bool() const noexcept { return ok(); }
    /// The library's static description of the status.
    const char *message() const noexcept { return strato_status_message(static_cast<int32_t>(code_)); }
    friend constexpr bool operator==(Status a, Status b) noexcept { return a.code_ == b.code_; }
    friend constexpr bool operator!=(Status a, Status b) noexcept { return a.code_ != b.code_; }
    friend constexpr bool operator==(Status a, strato_status b) noexcept { return a.code_ == b; }
    friend constexpr bool operator!=(Status a, strato_status b) noexcept { return a.code_ != b; }

private:
    strato_status code_ = STRATO_STATUS_OK;
};

#if STRATO_HPP_EXCEPTIONS
/// A failed call, thrown when STRATO_HPP_EXCEPTIONS is 1: the status and the library's words for
/// it (the config error's message or the handle's last_error), copied into a fixed buffer.
class Error : public std::exception {
public:
    Error(Status status, const char *detail) noexcept : status_(status) {
        std::size_t i = 0;
        for (; detail != nullptr && detail[i] != '\0' && i + 1 < detail_.size(); i++) detail_[i] = detail[i];
        detail_[i] = '\0';
    }
    Status status() const noexcept { return status_; }
    const char *what() const noexcept override { return detail_[0] != '\0' ? detail_.data() : status_.message(); }

private:
    Status status_;
    std::array<char, 256> detail_{};
};
#endif

namespace detail {

/// Returns `status`, or throws it (with `detail`) when exceptions are on and it failed.
inline Status check(strato_status status, const char *detail = nullptr) STRATO_HPP_NOEXCEPT {
#if STRATO_HPP_EXCEPTIONS
    if (status != STRATO_STATUS_OK) throw Error(Status(status), detail);
#else
    (void)detail;
#endif
    return Status(status);
}

/// Owns one C handle: released by `Free` (NULL is fine), moved, never copied.
template <class T, void (*Free)(T *)>
class Handle {
public:
    Handle() noexcept = default;
    explicit Handle(T *raw) noexcept : raw_(raw) {}
    Handle(Handle &&other) noexcept : raw_(std::exchange(other.raw_, nullptr)) {}
    Handle &operator=(Handle &&other) noexcept {
        if (this != &other) {
            reset();
            raw_ = std::exchange(other.raw_, nullptr);
        }
        return *this;
    }
    Handle(const Handle &) = delete;
    Handle &operator=(const Handle &) = delete;
    ~Handle() { reset(); }

    /// The C handle (still owned here), for calls this wrapper does not cover.
    T *get() const noexcept { return raw_; }
    /// Gives the C handle up: the caller must strato_*_free it.
    T *release() noexcept { return std::exchange(raw_, nullptr); }
    /// Frees the handle now; this object is then empty.
    void reset() noexcept {
        if (raw_ != nullptr) Free(raw_);
        raw_ = nullptr;
    }
    explicit operator bool() const noexcept { return raw_ != nullptr; }

protected:
    /// Runs a C constructor, `make(&raw)`; on success `out` owns the new handle (and has freed
    /// the one it held), on failure it is left as it was.
    template <class Make>
    static strato_status adopt(Handle &out, Make make) noexcept {
        T *raw = nullptr;
        const strato_status s = make(&raw);
        if (s == STRATO_STATUS_OK) {
            out.reset();
            out.raw_ = raw;
        }
        return s;
    }
    /// `adopt` for a C constructor that reports a refused config, `make(&raw, why)`: `*error` (if
    /// given) is filled, and its message goes with the status.
    template <class Make>
    static Status adopt_configured(Handle &out, ConfigError *error, Make make) STRATO_HPP_NOEXCEPT {
        ConfigError local{};
        ConfigError *why = error != nullptr ? error : &local;
        const strato_status s = adopt(out, [&](T **raw) noexcept { return make(raw, why); });
        return check(s, s == STRATO_STATUS_INVALID_CONFIG ? why->message : nullptr);
    }
    /// Returns `status`, or throws it with the handle's last_error (`last_error(raw, buf, len)`)
    /// when exceptions are on and it failed.
    Status refused(strato_status status, strato_status (*last_error)(const T *, char *, std::size_t)) const
        STRATO_HPP_NOEXCEPT {
#if STRATO_HPP_EXCEPTIONS
        if (status != STRATO_STATUS_OK && raw_ != nullptr) return check(status, text(last_error).data());
#else
        (void)last_error;
#endif
        return check(status);
    }
    /// What a `strato_*_last_error` function writes for this handle.
    ErrorText text(strato_status (*last_error)(const T *, char *, std::size_t)) const noexcept {
        ErrorText out{};
        last_error(raw_, out.data(), out.size());
        return out;
    }

    T *raw_ = nullptr;
};

}  // namespace detail

/// Fills a config with the library's defaults (the only way to start one: it sets `size`).
inline Status default_config(ControllerConfig &out) STRATO_HPP_NOEXCEPT {
    return detail::check(strato_controller_config_default(&out, sizeof out));
}
inline Status default_config(AirshipConfig &out) STRATO_HPP_NOEXCEPT {
    return detail::check(strato_airship_config_default(&out, sizeof out));
}

/// The controller.
class Controller : public detail::Handle<strato_controller, strato_controller_free> {
public:
    Controller() noexcept = default;

#ifdef STRATO_STD
    /// Builds a controller on the library's heap. On failure `out` is left as it was and
    /// `*error` (if given) names the field, the value and the range.
    static Status create(const ControllerConfig &config, Controller &out, ConfigError *error = nullptr)
        STRATO_HPP_NOEXCEPT {
        return adopt_configured(out, error, [&](strato_controller **raw, ConfigError *why) noexcept {
            return strato_controller_new(&config, raw, why);
        });
    }
#if STRATO_HPP_EXCEPTIONS
    /// Builds a controller on the library's heap, or throws strato::Error.
    explicit Controller(const ControllerConfig &config) { (void)create(config, *this); }
#endif
#endif

    /// Builds a controller in `size` bytes of the caller's `storage` (e.g. a
    /// strato_controller_storage), allocating nothing. The storage must outlive this object.
    static Status create_in(void *storage, std::size_t size, const ControllerConfig &config, Controller &out,
                            ConfigError *error = nullptr) STRATO_HPP_NOEXCEPT {
        return adopt_configured(out, error, [&](strato_controller **raw, ConfigError *why) noexcept {
            return strato_controller_init(storage, size, &config, raw, why);
        });
    }

    /// One sample at the configured rate: u from the measurement y at time t.
    Status step(double t, const Vec6 &y, Vec6 &u) STRATO_HPP_NOEXCEPT {
        return refused(strato_controller_step(raw_, t, y.data(), u.data()));
    }
    /// One sample held for dt, the actual interval until the next (a jittering loop).
    Status step_at(double t, double dt, const Vec6 &y, Vec6 &u) STRATO_HPP_NOEXCEPT {
        return refused(strato_controller_step_at(raw_, t, dt, y.data(), u.data()));
    }
    /// One sample where only the groups of `fresh_mask` (STRATO_FRESH_POSITION,
    /// STRATO_FRESH_ATTITUDE) are new measurements: a GNSS slower than the loop, an outage.
    Status step_fresh(double t, const Vec6 &y, uint32_t fresh_mask, Vec6 &u) STRATO_HPP_NOEXCEPT {
        return refused(strato_controller_step_fresh(raw_, t, y.data(), fresh_mask, u.data()));
    }
    /// step_fresh held for dt.
    Status step_fresh_at(double t, double dt, const Vec6 &y, uint32_t fresh_mask, Vec6 &u) STRATO_HPP_NOEXCEPT {
        return refused(strato_controller_step_fresh_at(raw_, t, dt, y.data(), fresh_mask, u.data()));
    }
    /// The observer's gains and poles per channel at sample time T (call it at configuration).
    Status observer_gains(double sample_time, ObserverGains &out) const STRATO_HPP_NOEXCEPT {
        return detail::check(strato_controller_observer_gains(raw_, sample_time, &out, sizeof out));
    }
    Status reset() STRATO_HPP_NOEXCEPT { return detail::check(strato_controller_reset(raw_)); }
    Status tracking_error(double t, const Vec6 &y, Vec6 &e) const STRATO_HPP_NOEXCEPT {
        return detail::check(strato_controller_tracking_error(raw_, t, y.data(), e.data()));
    }
    Status set_reference(const Vec6 &pos, const Vec6 &vel, const Vec6 &acc) STRATO_HPP_NOEXCEPT {
        return refused(strato_controller_set_reference(raw_, pos.data(), vel.data(), acc.data()));
    }
    Status x1_hat(Vec6 &out) const STRATO_HPP_NOEXCEPT { return detail::check(strato_controller_x1_hat(raw_, out.data())); }
    Status x2_hat(Vec6 &out) const STRATO_HPP_NOEXCEPT { return detail::check(strato_controller_x2_hat(raw_, out.data())); }
    Status d_hat(Vec6 &out) const STRATO_HPP_NOEXCEPT { return detail::check(strato_controller_d_hat(raw_, out.data())); }
    Status e1(Vec6 &out) const STRATO_HPP_NOEXCEPT { return detail::check(strato_controller_e1(raw_, out.data())); }
    Status s(Vec6 &out) const STRATO_HPP_NOEXCEPT { return detail::check(strato_controller_s(raw_, out.data())); }
    Status u_raw(Vec6 &out) const STRATO_HPP_NOEXCEPT { return detail::check(strato_controller_u_raw(raw_, out.data())); }
    Status u(Vec6 &out) const STRATO_HPP_NOEXCEPT { return detail::check(strato_controller_u(raw_, out.data())); }
    Status restarted(bool &out) const STRATO_HPP_NOEXCEPT {
        int32_t r = 0;
        const Status status = detail::check(strato_controller_restarted(raw_, &r));
        if (status) out = r != 0;
        return status;
    }
    Status max_sample_time(double &out) const STRATO_HPP_NOEXCEPT {
        return detail::check(strato_controller_max_sample_time(raw_, &out));
    }
    Status sampling_advice(double h, AdviceText &out) const STRATO_HPP_NOEXCEPT {
        return detail::check(strato_controller_sampling_advice(raw_, h, out.data(), out.size()));
    }
    /// Why the last refused call was refused ("" after a good step).
    ErrorText last_error() const noexcept { return text(strato_controller_last_error); }

private:
    Status refused(strato_status status) const STRATO_HPP_NOEXCEPT {
        return Handle::refused(status, strato_controller_last_error);
    }
};

/// The simulated airship (the plant of a software-in-the-loop run).
class Airship : public detail::Handle<strato_airship, strato_airship_free> {
public:
    Airship() noexcept = default;

#ifdef STRATO_STD
    static Status create(const AirshipConfig &config, Airship &out, ConfigError *error = nullptr) STRATO_HPP_NOEXCEPT {
        return adopt_configured(out, error, [&](strato_airship **raw, ConfigError *why) noexcept {
            return strato_airship_new(&config, raw, why);
        });
    }
#if STRATO_HPP_EXCEPTIONS
    explicit Airship(const AirshipConfig &config) { (void)create(config, *this); }
#endif
#endif

    static Status create_in(void *storage, std::size_t size, const AirshipConfig &config, Airship &out,
                            ConfigError *error = nullptr) STRATO_HPP_NOEXCEPT {
        return adopt_configured(out, error, [&](strato_airship **raw, ConfigError *why) noexcept {
            return strato_airship_init(storage, size, &config, raw, why);
        });
    }

    /// Advances from t by h with u held.
    Status step(double t, const Vec6 &u, double h) STRATO_HPP_NOEXCEPT {
        return refused(strato_airship_step(raw_, t, u.data(), h), strato_airship_last_error);
    }
    Status reset() STRATO_HPP_NOEXCEPT { return detail::check(strato_airship_reset(raw_)); }
    Status set_extra_disturbance(const Vec6 &d) STRATO_HPP_NOEXCEPT {
        return detail::check(strato_airship_set_extra_disturbance(raw_, d.data()));
    }
    Status x1(Vec6 &out) const STRATO_HPP_NOEXCEPT { return detail::check(strato_airship_x1(raw_, out.data())); }
    Status nu(Vec6 &out) const STRATO_HPP_NOEXCEPT { return detail::check(strato_airship_nu(raw_, out.data())); }
    Status x2(Vec6 &out) const STRATO_HPP_NOEXCEPT { return detail::check(strato_airship_x2(raw_, out.data())); }
    /// Holds a uniform wind (north, east, down) [m/s], added to the config's wind field.
    Status set_wind(const Vec3 &w) STRATO_HPP_NOEXCEPT { return detail::check(strato_airship_set_wind(raw_, w.data())); }
    /// Airspeed [m/s], angle of attack and sideslip [rad] at time t.
    Status air_data(double t, Vec3 &out) const STRATO_HPP_NOEXCEPT {
        return detail::check(strato_airship_air_data(raw_, t, out.data()));
    }
    /// The total wind at the airship (north, east, down) [m/s] at time t.
    Status wind(double t, Vec3 &out) const STRATO_HPP_NOEXCEPT {
        return detail::check(strato_airship_wind(raw_, t, out.data()));
    }
    ErrorText last_error() const noexcept { return text(strato_airship_last_error); }
};

/// The metrics of a run, accumulated sample by sample.
class Metrics : public detail::Handle<strato_metrics_accumulator, strato_metrics_free> {
public:
    Metrics() noexcept = default;

#ifdef STRATO_STD
    /// Samples dt apart; rms_pos and rms_att count the samples at t >= rms_from (0: the whole
    /// run; duration / 2: the second half, as `strato simulate` reports them).
    static Status create(double dt, Metrics &out, double rms_from = 0.0) STRATO_HPP_NOEXCEPT {
        return detail::check(adopt(out, [&](strato_metrics_accumulator **raw) noexcept {
            return strato_metrics_new_rms_from(dt, rms_from, raw);
        }));
    }
#if STRATO_HPP_EXCEPTIONS
    explicit Metrics(double dt, double rms_from = 0.0) { (void)create(dt, *this, rms_from); }
#endif
#endif

    static Status create_in(void *storage, std::size_t size, double dt, Metrics &out, double rms_from = 0.0)
        STRATO_HPP_NOEXCEPT {
        return detail::check(adopt(out, [&](strato_metrics_accumulator **raw) noexcept {
            return strato_metrics_init_rms_from(storage, size, dt, rms_from, raw);
        }));
    }

    Status record(double t, const Vec6 &e1, const Vec6 &u) STRATO_HPP_NOEXCEPT {
        return detail::check(strato_metrics_record(raw_, t, e1.data(), u.data()));
    }
    Status record_over(double t, double dt, const Vec6 &e1, const Vec6 &u) STRATO_HPP_NOEXCEPT {
        return detail::check(strato_metrics_record_over(raw_, t, dt, e1.data(), u.data()));
    }
    Status finish(double t_end, const Vec6 &e_final, MetricsResult &out) const STRATO_HPP_NOEXCEPT {
        return detail::check(strato_metrics_finish(raw_, t_end, e_final.data(), &out));
    }
};

/// The version of the loaded library ("MAJOR.MINOR.PATCH").
inline const char *version() noexcept { return strato_version(); }

}  // namespace strato

#undef STRATO_HPP_NOEXCEPT

#endif  // STRATO_HPP
