// The cascade, designed: an outer PI on the axle's ground speed R (wheel rate + tilt rate),
// low-passed with the time constant CK_OUTER_SPEED_FILTER, sets the tilt reference of the
// inner PID (the integral and the reference clamped to the tilt limit).
static real_t ck_outer_i, ck_outer_v;
static real_t ck_outer_kp = CK_OUTER_KP, ck_outer_ki = CK_OUTER_KI;   // a host may set them

static void ck_law_reset() {
    ck_outer_i = 0;
    ck_outer_v = 0;
    ck_pid.reset();
}

static void ck_law_setup() {
    ck_pid.reference = CK_PID_REFERENCE;
    ck_law_reset();
}

static real_t ck_law_update(real_t) {
    const real_t speed = CK_OUTER_RADIUS * (ck_wheel_rate() + ck_tilt_rate());
    const real_t alpha = ck_pid.sample_time / (CK_OUTER_SPEED_FILTER + ck_pid.sample_time);
    ck_outer_v += alpha * (speed - ck_outer_v);
    const real_t error = CK_OUTER_SPEED_REFERENCE - ck_outer_v;
    ck_outer_i += ck_outer_ki * error * ck_pid.sample_time;
    ck_outer_i = ck_clamp(ck_outer_i, -CK_OUTER_TILT_LIMIT, CK_OUTER_TILT_LIMIT);
    ck_pid.reference = ck_clamp(ck_outer_kp * error + ck_outer_i, -CK_OUTER_TILT_LIMIT, CK_OUTER_TILT_LIMIT);
    return ck_pid_update();
}

#define CK_LAW_PARAMS {"kp", &ck_pid.kp}, {"ki", &ck_pid.ki}, {"kd", &ck_pid.kd}, {"tau", &ck_pid.tau}, \
    {"outer_kp", &ck_outer_kp}, {"outer_ki", &ck_outer_ki}
void ck_params_changed() {}
